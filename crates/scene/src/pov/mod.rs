//! Importer for POV-Ray 3.7 scenes: the blob, CSG, camera, light and
//! texture subset that blob scenes use. Anything outside the subset is an
//! error naming the construct and where it is, never silently skipped.
//!
//! Conventions carried over: a blob's field is `S·(1 − (r/R)²)²` (our
//! `Quartic` potential) with the surface at its threshold, and cylinder
//! components are capsules (our segments). A left-handed camera (POV-Ray's
//! default, `right +x`) is honoured by mirroring the world in z, which is
//! also the usual conversion of POV-Ray coordinates to right-handed y-up.

//!
//! Modules, in import order (each uses only those before it): `lexer`,
//! `values` (what names bind), `cursor` and `expr` (tokens, expressions),
//! `transform`, `texture`, `camera`, `state` (the scene so far, object
//! modifiers), `blob`, `objects`, `parser` (statements and directives).

mod blob;
mod camera;
mod cursor;
mod expr;
mod lexer;
mod objects;
mod parser;
mod state;
mod texture;
mod transform;
mod values;

use crate::{Scene, SceneError};

/// POV-Ray's animation values, as `+KFI`, `+KFF`, `+KI` and `+KF` set
/// them for one frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PovClock {
    /// `clock`: the clock at this frame.
    pub clock: f64,
    /// `frame_number`.
    pub frame_number: i64,
    /// `initial_frame` (`+KFI`).
    pub initial_frame: i64,
    /// `final_frame` (`+KFF`).
    pub final_frame: i64,
    /// `initial_clock` (`+KI`).
    pub initial_clock: f64,
    /// `final_clock` (`+KF`).
    pub final_clock: f64,
}

impl Default for PovClock {
    /// A still render: POV-Ray's values without animation options.
    fn default() -> Self {
        PovClock {
            clock: 0.0,
            frame_number: 0,
            initial_frame: 1,
            final_frame: 1,
            initial_clock: 0.0,
            final_clock: 1.0,
        }
    }
}

impl PovClock {
    /// Frame `frame` of `initial_frame..=final_frame` with the clock running
    /// from `initial_clock` to `final_clock`, as POV-Ray computes it: the
    /// clock moves by (final − initial clock) / (final − initial frame) per
    /// frame, and stays at the initial clock for a single frame.
    pub fn frame(
        frame: i64,
        (initial_frame, final_frame): (i64, i64),
        (initial_clock, final_clock): (f64, f64),
    ) -> PovClock {
        let span = final_frame - initial_frame;
        let clock = if span == 0 {
            initial_clock
        } else {
            initial_clock
                + (final_clock - initial_clock) * (frame - initial_frame) as f64 / span as f64
        };
        PovClock {
            clock,
            frame_number: frame,
            initial_frame,
            final_frame,
            initial_clock,
            final_clock,
        }
    }

    /// The names and values a scene sees.
    fn names(&self) -> [(&'static str, f64); 8] {
        let span = (self.final_frame - self.initial_frame) as f64;
        let delta = if span == 0.0 {
            0.0
        } else {
            (self.final_clock - self.initial_clock) / span
        };
        [
            ("clock", self.clock),
            ("frame_number", self.frame_number as f64),
            ("initial_frame", self.initial_frame as f64),
            ("final_frame", self.final_frame as f64),
            ("initial_clock", self.initial_clock),
            ("final_clock", self.final_clock),
            ("clock_delta", delta),
            (
                "clock_on",
                f64::from(u8::from(self.initial_frame != self.final_frame)),
            ),
        ]
    }
}

/// Parses POV-Ray SDL text into a validated scene; `file` names it in
/// errors. The animation values are a still render's ([`PovClock::default`]).
pub fn parse_pov(text: &str, file: &str) -> Result<Scene, SceneError> {
    parse_pov_at(text, file, &PovClock::default())
}

/// Parses POV-Ray SDL text as POV-Ray would for one frame of an animation:
/// `clock`, `frame_number` and the rest have `clock`'s values.
pub fn parse_pov_at(text: &str, file: &str, clock: &PovClock) -> Result<Scene, SceneError> {
    let located = |pos: lexer::Pos, message: String| SceneError::Parse {
        file: file.to_string(),
        line: pos.line,
        column: pos.column,
        message,
    };
    let toks = lexer::tokenize(text).map_err(|e| located(e.pos, e.message))?;
    let (scene, camera_pos) =
        parser::parse(toks, &clock.names()).map_err(|e| located(e.pos, e.message))?;
    crate::validate::validate(&scene).map_err(|e| {
        let pos = if e.path.starts_with("camera") {
            camera_pos
        } else {
            lexer::Pos { line: 1, column: 1 }
        };
        located(pos, format!("{}: {}", e.path, e.message))
    })?;
    Ok(scene)
}

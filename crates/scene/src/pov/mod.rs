//! Importer for POV-Ray 3.7 scenes. Geometry, cameras and lights outside
//! the subset are errors naming the construct and where it is; what only
//! changes the look and is not done is left out with a located warning.
//!
//! Conventions carried over: a blob's field is `S·(1 − (r/R)²)²` (our
//! `Quartic` potential) with the surface at its threshold, and cylinder
//! components are capsules (our segments). A left-handed camera (POV-Ray's
//! default, `right +x`) is honoured by mirroring the world in z, which is
//! also the usual conversion of POV-Ray coordinates to right-handed y-up.
//!
//! The language is read as POV-Ray reads it: directives (`#declare`,
//! `#if`, `#while`, `#macro`, `#include`, ...) are handled as the tokens
//! are read, so the parsers of objects and textures see the expanded
//! stream.
//!
//! Modules: `lexer` (tokens), `source` (files, include search, frames),
//! `values` (what names bind), `cursor` (the token stream, scopes),
//! `directive` (the directives), `expr` (expressions), `functions` (the
//! built-in functions), `declare` (what a declaration holds),
//! `transform`, `texture`, `camera`, `state` (the scene so far, object
//! modifiers), `blob`, `objects`, `parser` (statements).

mod bicubic;
mod blob;
mod camera;
mod control;
mod cursor;
mod declare;
mod directive;
mod even_odd;
mod expr;
mod extent;
mod fog;
mod functions;
mod height_field;
mod isosurface;
mod julia;
mod lathe;
mod lexer;
mod mesh;
mod normal;
mod objects;
mod parametric;
mod parser;
mod pattern;
mod polygon;
mod prism;
mod runaway;
mod sor;
mod source;
mod sphere_sweep;
mod state;
mod text;
mod texture;
mod transform;
mod values;

use crate::{Scene, SceneError};
pub use source::{STANDARD_INCLUDES, SYSTEM_INCLUDE_DIRS};
use std::path::PathBuf;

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

/// How to read a .pov file: the frame's animation values, where include
/// files are searched, and the image size (`image_width`, `image_height`).
#[derive(Clone, Debug, PartialEq)]
pub struct PovOptions {
    /// `clock`, `frame_number`, ...
    pub clock: PovClock,
    /// Folders searched for `#include` files after the scene's own folder
    /// and before [`SYSTEM_INCLUDE_DIRS`] (POV-Ray's `+L`).
    pub include_paths: Vec<PathBuf>,
    /// The scene file's path, when the text came from one: its folder is
    /// searched first.
    pub path: Option<PathBuf>,
    /// `image_width` and `image_height`.
    pub image_size: (u32, u32),
    /// Set from another thread to stop the parse early, for example by a
    /// live preview when the file is saved again; the parse then fails
    /// with a located "cancelled" error at the loop or macro it was in.
    pub cancel: Option<PovCancel>,
}

impl Default for PovOptions {
    fn default() -> Self {
        PovOptions {
            clock: PovClock::default(),
            include_paths: Vec::new(),
            path: None,
            image_size: (800, 600),
            cancel: None,
        }
    }
}

/// A flag that stops a parse ([`PovOptions::cancel`]); clones share it.
#[derive(Clone, Debug, Default)]
pub struct PovCancel(std::sync::Arc<std::sync::atomic::AtomicBool>);

impl PovCancel {
    /// A flag not yet set.
    pub fn new() -> PovCancel {
        PovCancel::default()
    }

    /// Asks every parse holding this flag to stop.
    pub fn cancel(&self) {
        self.0.store(true, std::sync::atomic::Ordering::Relaxed);
    }

    /// Whether [`PovCancel::cancel`] was called.
    pub fn is_cancelled(&self) -> bool {
        self.0.load(std::sync::atomic::Ordering::Relaxed)
    }
}

impl PartialEq for PovCancel {
    /// The same flag.
    fn eq(&self, other: &PovCancel) -> bool {
        std::sync::Arc::ptr_eq(&self.0, &other.0)
    }
}

/// A message from reading a .pov file: `#debug` output, or a warning
/// (`#warning`, or a construct left out of the picture).
#[derive(Clone, Debug, PartialEq)]
pub struct PovMessage {
    /// The file it is in.
    pub file: String,
    /// 1-based line.
    pub line: usize,
    /// 1-based column.
    pub column: usize,
    /// The text.
    pub message: String,
    /// A warning, else `#debug` output.
    pub warning: bool,
}

impl std::fmt::Display for PovMessage {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let kind = if self.warning { "warning" } else { "debug" };
        write!(
            f,
            "{}:{}:{}: {kind}: {}",
            self.file, self.line, self.column, self.message
        )
    }
}

/// A scene read from a .pov file, with the messages reading it gave.
#[derive(Clone, Debug)]
pub struct PovImport {
    /// The scene.
    pub scene: Scene,
    /// `#debug` output and warnings, in order.
    pub messages: Vec<PovMessage>,
    /// The files `#include` read, each once, in the order first read: what
    /// a live preview watches beside the scene file.
    pub includes: Vec<PathBuf>,
}

/// Parses POV-Ray SDL text into a validated scene;/// Parses POV-Ray SDL text into a validated scene; `file` names it in
/// errors. The animation values are a still render's ([`PovClock::default`]).
pub fn parse_pov(text: &str, file: &str) -> Result<Scene, SceneError> {
    parse_pov_at(text, file, &PovClock::default())
}

/// Parses POV-Ray SDL text as POV-Ray would for one frame of an animation:
/// `clock`, `frame_number` and the rest have `clock`'s values. When `file`
/// names a file, its folder is searched for include files.
pub fn parse_pov_at(text: &str, file: &str, clock: &PovClock) -> Result<Scene, SceneError> {
    let path = std::path::Path::new(file);
    let options = PovOptions {
        clock: *clock,
        path: path.is_file().then(|| path.to_path_buf()),
        ..PovOptions::default()
    };
    parse_pov_with(text, file, &options).map(|i| i.scene)
}

/// Stack for the parse: the language nests (macros, includes, objects) and
/// its limits are counted, but a debug build's frames are large.
const PARSE_STACK: usize = 256 << 20;

/// Parses POV-Ray SDL text with `options`; `file` names it in errors.
pub fn parse_pov_with(
    text: &str,
    file: &str,
    options: &PovOptions,
) -> Result<PovImport, SceneError> {
    std::thread::scope(|s| {
        std::thread::Builder::new()
            .name("pov-parse".into())
            .stack_size(PARSE_STACK)
            .spawn_scoped(s, || parse_here(text, file, options))
            .map_err(|e| SceneError::Parse {
                file: file.to_string(),
                line: 1,
                column: 1,
                message: format!("cannot start the parser's thread: {e}"),
            })?
            .join()
            .unwrap_or_else(|p| std::panic::resume_unwind(p))
    })
}

fn parse_here(text: &str, file: &str, options: &PovOptions) -> Result<PovImport, SceneError> {
    let files = source::Files::new(file, options.path.as_deref(), &options.include_paths);
    let located = |files: &source::Files, pos: lexer::Pos, message: String| SceneError::Parse {
        file: files.names[pos.file].clone(),
        line: pos.line,
        column: pos.column,
        message,
    };
    let toks = lexer::tokenize(text, 0).map_err(|e| located(&files, e.pos, e.message))?;
    let mut c = cursor::Cursor::new(files, toks.into());
    c.cancel = options.cancel.clone();
    let (w, h) = options.image_size;
    let mut builtins: Vec<(&str, f64)> = options.clock.names().to_vec();
    builtins.push(("image_width", f64::from(w)));
    builtins.push(("image_height", f64::from(h)));
    let parsed = parser::parse(&mut c, &builtins);
    let (scene, camera_pos) = parsed.map_err(|e| located(&c.files, e.pos, e.message))?;
    crate::validate::validate(&scene).map_err(|e| {
        let pos = if e.path.starts_with("camera") {
            camera_pos
        } else {
            lexer::Pos {
                file: 0,
                line: 1,
                column: 1,
            }
        };
        located(&c.files, pos, format!("{}: {}", e.path, e.message))
    })?;
    let messages = c
        .notes
        .iter()
        .map(|n| PovMessage {
            file: c.files.names[n.pos.file].clone(),
            line: n.pos.line,
            column: n.pos.column,
            message: n.message.clone(),
            warning: n.warning,
        })
        .collect();
    let includes = c.files.paths.iter().skip(1).flatten().cloned().collect();
    Ok(PovImport {
        scene,
        messages,
        includes,
    })
}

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

/// Parses POV-Ray SDL text into a validated scene; `file` names it in
/// errors.
pub fn parse_pov(text: &str, file: &str) -> Result<Scene, SceneError> {
    let located = |pos: lexer::Pos, message: String| SceneError::Parse {
        file: file.to_string(),
        line: pos.line,
        column: pos.column,
        message,
    };
    let toks = lexer::tokenize(text).map_err(|e| located(e.pos, e.message))?;
    let (scene, camera_pos) = parser::parse(toks).map_err(|e| located(e.pos, e.message))?;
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

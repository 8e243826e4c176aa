//! Scenes embedded in the binary.

use crate::{parse, Format, Scene, SceneError};

/// Names accepted by [`builtin`].
pub const BUILTIN_NAMES: [&str; 1] = ["default"];

const DEFAULT: &str = include_str!("default.ron");

/// A built-in scene by name.
pub fn builtin(name: &str) -> Option<Result<Scene, SceneError>> {
    match name {
        "default" => Some(parse(DEFAULT, Format::Ron, "<builtin:default>")),
        _ => None,
    }
}

/// The default scene: a blobby figure of several skeleton kinds, a
/// carved (negative) smile and several colours.
pub fn default_scene() -> Scene {
    // Parsed from text compiled into the binary; a test checks it is valid.
    builtin("default")
        .expect("the default scene exists")
        .expect("the built-in default scene is valid")
}

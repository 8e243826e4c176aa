//! Scenes embedded in the binary.

use crate::{parse, Format, Scene, SceneError};

mod forest;
pub use forest::{forest, INSTANCES, PLANTS};

/// Names accepted by [`builtin`].
pub const BUILTIN_NAMES: [&str; 3] = ["default", "forest", "forest-flat"];

const DEFAULT: &str = include_str!("default.ron");

/// A built-in scene by name.
pub fn builtin(name: &str) -> Option<Result<Scene, SceneError>> {
    match name {
        "default" => Some(parse(DEFAULT, Format::Ron, "<builtin:default>")),
        "forest" | "forest-flat" => {
            let s = forest(INSTANCES, name == "forest-flat");
            Some(
                crate::validate::validate(&s)
                    .map(|_| s)
                    .map_err(|e| SceneError::Invalid {
                        file: format!("<builtin:{name}>"),
                        line: 1,
                        column: 1,
                        path: e.path,
                        message: e.message,
                    }),
            )
        }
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

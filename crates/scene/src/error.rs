//! Scene errors: every one names the file and where in it.

/// A scene that could not be read, parsed or accepted.
#[derive(Debug, thiserror::Error)]
pub enum SceneError {
    /// The file could not be read.
    #[error("{file}: cannot read: {source}")]
    Io {
        /// The file's name.
        file: String,
        /// The underlying error.
        source: std::io::Error,
    },
    /// The text is not a valid scene: syntax, type, unknown or missing field.
    #[error("{file}:{line}:{column}: {message}")]
    Parse {
        /// The file's name.
        file: String,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// What was found and what was expected.
        message: String,
    },
    /// The scene parsed but a value is unusable.
    #[error("{file}:{line}:{column}: {path}: {message}")]
    Invalid {
        /// The file's name.
        file: String,
        /// 1-based line of the bad value.
        line: usize,
        /// 1-based column of the bad value.
        column: usize,
        /// Path to the bad value, e.g. `tree.children[3].radius`.
        path: String,
        /// What is wrong and what was expected.
        message: String,
    },
}

//! Scene errors that name the file, the JSON path and the problem.

use std::fmt;

/// A problem at one place in a scene: a JSON path such as
/// `obstacles[3].box.half_extents[1]` and what is wrong there.
#[derive(Clone, Debug, PartialEq)]
pub struct FieldError {
    /// The JSON path; empty for the whole document.
    pub path: String,
    /// What is wrong.
    pub message: String,
}

impl FieldError {
    /// An error at `path`.
    pub fn new(path: impl Into<String>, message: impl Into<String>) -> Self {
        FieldError {
            path: path.into(),
            message: message.into(),
        }
    }
}

impl fmt::Display for FieldError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.path.is_empty() {
            write!(f, "{}", self.message)
        } else {
            write!(f, "{}: {}", self.path, self.message)
        }
    }
}

/// Why a scene could not be loaded or saved.
#[derive(Debug, thiserror::Error)]
pub enum SceneError {
    /// Reading or writing the file failed.
    #[error("{file}: {error}")]
    Io {
        /// The file.
        file: String,
        /// The I/O error.
        error: std::io::Error,
    },
    /// The file's content is malformed or describes an invalid problem.
    #[error("{file}: {error}")]
    Invalid {
        /// The file.
        file: String,
        /// Where and what.
        error: FieldError,
    },
}

impl SceneError {
    /// The JSON path of an `Invalid` error.
    pub fn json_path(&self) -> Option<&str> {
        match self {
            SceneError::Invalid { error, .. } => Some(&error.path),
            SceneError::Io { .. } => None,
        }
    }
}

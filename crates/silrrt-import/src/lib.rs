//! Scenes from the problems other tools ship: OMPL.app's planar problems
//! (a `.cfg` naming two COLLADA meshes) and ROS occupancy maps (a
//! `map.yaml` beside an image).
//!
//! An importer returns a validated [`Scene`] and the notes of what it
//! approximated, so a user knows how the problem silrrt plans differs from
//! the source. Every error names the file, and the field or element, at
//! fault.

pub mod grid;
pub mod omplapp;
pub mod ros_map;

use silrrt_core::Scene;
use silrrt_core::scene::FieldError;

/// Why an import failed.
#[derive(Debug, thiserror::Error)]
pub enum ImportError {
    /// A file could not be read.
    #[error("{file}: {error}")]
    Io {
        /// The file.
        file: String,
        /// The cause.
        error: std::io::Error,
    },
    /// A file is malformed: `field` names the key, element or pixel.
    #[error("{file}: {field}: {problem}")]
    Field {
        /// The file.
        file: String,
        /// Where in it.
        field: String,
        /// What is wrong.
        problem: String,
    },
    /// The imported scene is not a valid problem (for example, its start
    /// is in collision).
    #[error("{file}: the imported scene: {error}")]
    Scene {
        /// The source file.
        file: String,
        /// The scene loader's error.
        error: FieldError,
    },
}

impl ImportError {
    /// A malformed field of `file`.
    pub fn field(file: &str, field: impl Into<String>, problem: impl Into<String>) -> Self {
        ImportError::Field {
            file: file.to_string(),
            field: field.into(),
            problem: problem.into(),
        }
    }
}

/// What an importer made: the scene and what it approximated.
#[derive(Clone, Debug)]
pub struct Imported {
    /// The validated scene.
    pub scene: Scene,
    /// One line per approximation or choice the importer made.
    pub notes: Vec<String>,
}

/// Reads a whole text file, naming it in the error.
fn read_text(path: &std::path::Path) -> Result<String, ImportError> {
    let file = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|error| ImportError::Io {
        file: file.clone(),
        error,
    })?;
    String::from_utf8(bytes)
        .map_err(|e| ImportError::field(&file, "text", format!("is not UTF-8: {e}")))
}

//! The package's exceptions. Each subclasses `ValueError` (or `OSError` for
//! files that cannot be read) and carries the Rust error's message, which
//! names the file, the JSON path and the problem.

use pyo3::create_exception;
use pyo3::exceptions::{PyOSError, PyValueError};
use pyo3::prelude::*;

create_exception!(
    silrrt,
    SceneError,
    PyValueError,
    "A scene file or dict is malformed or invalid."
);
create_exception!(
    silrrt,
    SetError,
    PyValueError,
    "A problem set is missing, malformed or incomplete."
);
create_exception!(
    silrrt,
    ModelError,
    PyValueError,
    "A model folder is missing, corrupt or for another robot."
);
create_exception!(
    silrrt,
    PlanError,
    PyValueError,
    "A plan could not be run (unknown planner, missing model, bad setting)."
);
create_exception!(
    silrrt,
    ConfigError,
    PyValueError,
    "A configuration or path has the wrong shape or is not finite."
);

/// Adds the exceptions to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("SceneError", py.get_type::<SceneError>())?;
    m.add("SetError", py.get_type::<SetError>())?;
    m.add("ModelError", py.get_type::<ModelError>())?;
    m.add("PlanError", py.get_type::<PlanError>())?;
    m.add("ConfigError", py.get_type::<ConfigError>())?;
    Ok(())
}

/// A scene error as `SceneError`, or `OSError` when the file could not be read.
pub fn scene(e: silrrt_core::scene::SceneError) -> PyErr {
    match e {
        silrrt_core::scene::SceneError::Io { .. } => PyOSError::new_err(e.to_string()),
        other => SceneError::new_err(other.to_string()),
    }
}

/// A set error as `SetError`, or `OSError` when a file could not be read.
pub fn set(e: silrrt_core::generate::set::SetError) -> PyErr {
    match e {
        silrrt_core::generate::set::SetError::Io { .. } => PyOSError::new_err(e.to_string()),
        silrrt_core::generate::set::SetError::Scene(s) => scene(s),
        other => SetError::new_err(other.to_string()),
    }
}

/// A model error as `ModelError`.
pub fn model(e: silrrt_learn::model::ModelError) -> PyErr {
    ModelError::new_err(e.to_string())
}

/// A plan error as `PlanError`.
pub fn plan(e: impl std::fmt::Display) -> PyErr {
    PlanError::new_err(e.to_string())
}

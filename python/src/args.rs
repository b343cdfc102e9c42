//! Names from Python (planner, environment, set, backend) as the core's
//! enums, with the same lists of choices as the command line's errors.

use crate::errors;
use pyo3::prelude::*;
use silrrt_core::generate::{Env, SetKind};
use silrrt_core::named::Named;
use silrrt_learn::model::BackendKind;
use silrrt_learn::registry::PlannerKind;

/// `name` as a `T`, or the message listing `T`'s names (`what` names the
/// argument).
fn named<T: Named>(what: &str, name: &str) -> Result<T, String> {
    T::from_name(name).ok_or_else(|| {
        format!(
            "{what}: expected one of {}, got {name:?}",
            T::names().join(", ")
        )
    })
}

/// A backend name: "cpu", "wgpu" or "auto".
pub fn backend_arg(name: &str) -> PyResult<BackendKind> {
    named("backend", name).map_err(errors::PlanError::new_err)
}

/// A planner name, as on the command line.
pub fn planner_arg(name: &str) -> PyResult<PlannerKind> {
    named("planner", name).map_err(errors::PlanError::new_err)
}

/// An environment name: "2d", "rigid", "3d" or "snake".
pub fn env_arg(name: &str) -> PyResult<Env> {
    named("env", name).map_err(errors::SetError::new_err)
}

/// A problem set's name: "test", "validation-hard", ...
pub fn set_arg(name: &str) -> PyResult<SetKind> {
    named("set", name).map_err(errors::SetError::new_err)
}

//! Names from Python (planner, environment, set, backend) as the core's
//! enums, with the same lists of choices as the command line's errors.

use crate::errors;
use pyo3::prelude::*;
use silrrt_core::generate::{Env, SetKind};
use silrrt_core::named::Named;
use silrrt_learn::model::BackendKind;
use silrrt_learn::registry::PlannerKind;

/// A backend name: "cpu", "wgpu" or "auto".
pub fn backend_arg(name: &str) -> PyResult<BackendKind> {
    BackendKind::from_name(name).ok_or_else(|| {
        errors::PlanError::new_err(format!(
            "backend: expected one of {}, got {name:?}",
            BackendKind::names().join(", ")
        ))
    })
}

/// A planner name, as on the command line.
pub fn planner_arg(name: &str) -> PyResult<PlannerKind> {
    PlannerKind::from_name(name).ok_or_else(|| {
        errors::PlanError::new_err(format!(
            "planner: expected one of {}, got {name:?}",
            PlannerKind::names().join(", ")
        ))
    })
}

/// An environment name: "2d", "rigid", "3d" or "snake".
pub fn env_arg(name: &str) -> PyResult<Env> {
    Env::from_name(name).ok_or_else(|| {
        errors::SetError::new_err(format!(
            "env: expected one of {}, got {name:?}",
            Env::names().join(", ")
        ))
    })
}

/// A problem set's name: "test", "validation-hard", ...
pub fn set_arg(name: &str) -> PyResult<SetKind> {
    SetKind::from_name(name).ok_or_else(|| {
        errors::SetError::new_err(format!(
            "set: expected one of {}, got {name:?}",
            SetKind::names().join(", ")
        ))
    })
}

//! Configurations and paths between numpy (or any sequence of floats) and
//! the core's [`Config`], with the shape checked against the robot.

use crate::errors::ConfigError;
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::prelude::*;
use silrrt_core::config::Config;
use silrrt_core::generate::Env;
use silrrt_core::robot::Robot;

/// A configuration of `robot` from a sequence of floats named `what` in
/// errors; wrong lengths and non-finite values are `ConfigError`s.
pub fn config(robot: &Robot, what: &str, v: &[f64]) -> PyResult<Config> {
    let dims = robot.dims();
    if v.len() != dims {
        return Err(ConfigError::new_err(format!(
            "{what}: expected {dims} coordinates for the {} robot, got {}",
            Env::of_robot(robot).name(),
            v.len()
        )));
    }
    if let Some(i) = v.iter().position(|x| !x.is_finite()) {
        return Err(ConfigError::new_err(format!(
            "{what}[{i}]: expected a finite number, got {}",
            v[i]
        )));
    }
    Config::from_slice(v).ok_or_else(|| ConfigError::new_err(format!("{what}: empty")))
}

/// A path (rows of configurations) named `what` in errors.
pub fn path(robot: &Robot, what: &str, rows: &[Vec<f64>]) -> PyResult<Vec<Config>> {
    rows.iter()
        .enumerate()
        .map(|(i, r)| config(robot, &format!("{what}[{i}]"), r))
        .collect()
}

/// A configuration as a 1-D float64 array.
pub fn array1<'py>(py: Python<'py>, q: &Config) -> Bound<'py, PyArray1<f64>> {
    q.as_slice().to_vec().into_pyarray(py)
}

/// Configurations as an `(n, dims)` float64 array (`(0, dims)` when empty).
pub fn array2<'py>(py: Python<'py>, rows: &[Config], dims: usize) -> Bound<'py, PyArray2<f64>> {
    let flat: Vec<f64> = rows.iter().flat_map(|q| q.as_slice().to_vec()).collect();
    flat_array2(py, flat, dims)
}

/// A flat row-major buffer as an `(len / dims, dims)` float64 array.
pub fn flat_array2<'py>(py: Python<'py>, flat: Vec<f64>, dims: usize) -> Bound<'py, PyArray2<f64>> {
    let n = flat.len() / dims.max(1);
    Array2::from_shape_vec((n, dims), flat)
        .expect("n * dims elements")
        .into_pyarray(py)
}

/// A JSON text as Python objects (`json.loads`).
pub fn json_to_py<'py>(py: Python<'py>, text: &str) -> PyResult<Bound<'py, PyAny>> {
    py.import("json")?.call_method1("loads", (text,))
}

/// Python objects as JSON text (`json.dumps`).
pub fn py_to_json(obj: &Bound<'_, PyAny>) -> PyResult<String> {
    obj.py()
        .import("json")?
        .call_method1("dumps", (obj,))?
        .extract()
}

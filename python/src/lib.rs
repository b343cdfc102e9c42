//! `silrrt._silrrt`: the Rust half of the Python package. Every function
//! here converts arguments, calls the core, learning or benchmark crate, and
//! converts the answer back (numpy arrays for configurations and paths);
//! `python/silrrt/__init__.py` adds the pure-Python parts (the benchmark's
//! executors). Errors arrive as the exceptions of [`errors`], with the Rust
//! message unchanged.

mod args;
mod bench;
mod convert;
mod errors;
mod model;
mod plan;
mod scene;
mod sets;

use pyo3::prelude::*;

/// The extension module.
#[pymodule]
fn _silrrt(m: &Bound<'_, PyModule>) -> PyResult<()> {
    errors::register(m)?;
    m.add_class::<scene::PyScene>()?;
    m.add_class::<plan::PyPlanResult>()?;
    m.add_class::<sets::PyProblemSet>()?;
    m.add_class::<sets::PyWorkspace>()?;
    m.add_class::<model::PyModel>()?;
    m.add_function(wrap_pyfunction!(plan::plan, m)?)?;
    m.add_function(wrap_pyfunction!(plan::planners, m)?)?;
    m.add_function(wrap_pyfunction!(plan::plan_options, m)?)?;
    m.add_function(wrap_pyfunction!(plan::validate, m)?)?;
    m.add_function(wrap_pyfunction!(sets::generate, m)?)?;
    m.add_function(wrap_pyfunction!(sets::demos, m)?)?;
    m.add_function(wrap_pyfunction!(bench::open_or_generate, m)?)?;
    m.add_function(wrap_pyfunction!(bench::bench_workspaces, m)?)?;
    m.add(
        "MODELS_DIR",
        model::default_models_dir().display().to_string(),
    )?;
    Ok(())
}

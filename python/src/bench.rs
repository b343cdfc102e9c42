//! The benchmark's rows from Python: `silrrt.bench` (in
//! `python/silrrt/__init__.py`) runs shards of workspaces through
//! [`bench_workspaces`], in this process or on an executor's workers, and
//! merges them.

use crate::args::{backend_arg, env_arg, set_arg};
use crate::convert;
use crate::errors;
use crate::model::default_models_dir;
use crate::sets::PyProblemSet;
use pyo3::prelude::*;
use pyo3::types::PyTuple;
use silrrt_core::generate::ProblemSet;
use silrrt_core::generate::set::open_or_generate as open_or_generate_set;
use silrrt_core::named::Named;
use silrrt_core::planner::draws::{DrawChoice, DrawOverride, DrawPreset};
use silrrt_eval::lineup::Lineup;
use silrrt_eval::{PlanOverrides, jobs, run_jobs};
use silrrt_learn::model::inference_cache::InferenceCache;
use std::path::PathBuf;

/// Opens set `set` of `env` in `path`, generating it first when it is not
/// there (as `silrrt bench` does).
#[pyfunction]
pub fn open_or_generate(
    py: Python<'_>,
    env: &str,
    set: &str,
    path: PathBuf,
) -> PyResult<PyProblemSet> {
    let env = env_arg(env)?;
    let kind = set_arg(set)?;
    let dir = path.clone();
    py.detach(move || open_or_generate_set(&dir, env, kind))
        .map_err(errors::set)?;
    PyProblemSet::open(path)
}

/// Runs `planners` with `seeds` on every scenario of the given workspaces
/// of the set in `set_path` (all present ones when `None`), plans in
/// parallel over this machine's cores, and returns `(rows, absent)`: one
/// dict per plan with the columns of `silrrt bench`'s `records.csv`, in
/// the benchmark's job order (workspace, scenario, planner, seed), and
/// `(planner, why)` for each planner that could not run. The learned
/// draws take `draws` (`"default"` or `"paper"`) and `draw` (a list of
/// `"KEY=VALUE"` changes), as `plan`'s.
#[pyfunction]
#[pyo3(signature = (
    set_path, planners, seeds, workspaces = None, models = None, backend = "cpu",
    draws = "default", draw = Vec::new()
))]
#[allow(clippy::too_many_arguments)]
pub fn bench_workspaces<'py>(
    py: Python<'py>,
    set_path: PathBuf,
    planners: Vec<String>,
    seeds: Vec<u64>,
    workspaces: Option<Vec<usize>>,
    models: Option<PathBuf>,
    backend: &str,
    draws: &str,
    draw: Vec<String>,
) -> PyResult<Bound<'py, PyTuple>> {
    let preset = DrawPreset::from_name(draws).ok_or_else(|| {
        errors::PlanError::new_err(format!(
            "draws: expected one of {}, got {draws:?}",
            DrawPreset::names().join(", ")
        ))
    })?;
    let overrides = draw
        .iter()
        .map(|d| d.parse::<DrawOverride>())
        .collect::<Result<Vec<_>, _>>()
        .map_err(errors::plan)?;
    let draws = DrawChoice { preset, overrides }
        .options()
        .map_err(errors::plan)?;
    let backend = backend_arg(backend)?;
    let models = models.unwrap_or_else(default_models_dir);
    let (rows, absent) = py.detach(move || -> PyResult<(String, Vec<(String, String)>)> {
        let set = ProblemSet::open(&set_path).map_err(errors::set)?;
        let device = backend.device();
        let lineup = Lineup::load(&planners, set.manifest.env, &models, &device);
        let cache = InferenceCache::default();
        let learned = lineup.learned(&device, draws, Some(&cache));
        let mut todo = jobs(&set, &lineup.planners, &seeds, None);
        if let Some(w) = &workspaces {
            todo.retain(|j| w.contains(&j.workspace));
        }
        let records =
            run_jobs(&set, &todo, Some(&learned), PlanOverrides::default()).map_err(errors::set)?;
        let rows = serde_json::to_string(&records).map_err(errors::plan)?;
        let absent = lineup.absent.into_iter().map(|a| (a.name, a.why)).collect();
        Ok((rows, absent))
    })?;
    (convert::json_to_py(py, &rows)?, absent).into_pyobject(py)
}

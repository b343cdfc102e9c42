//! `silrrt.plan`, `silrrt.validate` and `silrrt.planners`: one plan of any
//! planner through the planner registry, with the GIL released while it
//! runs, and the independent audit of a path.

use crate::args::backend_arg;
use crate::convert;
use crate::errors;
use crate::model::{LoadedModel, PyModel, shipped_model_dir};
use crate::scene::scene_arg;
use numpy::PyArray2;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use silrrt_core::generate::Env;
use silrrt_core::named::Named;
use silrrt_core::planner::validate::{planner_resolution, validate_path};
use silrrt_core::planner::{PlanOutcome, PlanRequest, PlanSettings, ResolvedPlan};
use silrrt_learn::registry::{self, PlannerKind};
use std::sync::Arc;

/// What one plan returned.
#[pyclass(name = "PlanResult", module = "silrrt", frozen)]
pub struct PyPlanResult {
    out: PlanOutcome,
    dims: usize,
    events_json: Option<String>,
}

#[pymethods]
impl PyPlanResult {
    /// The planner's name.
    #[getter]
    fn planner(&self) -> String {
        self.out.planner.clone()
    }

    /// Whether a path was found.
    #[getter]
    fn solved(&self) -> bool {
        self.out.solved
    }

    /// The path as an `(n, dims)` array, start first (`(0, dims)` when unsolved).
    #[getter]
    fn path<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        convert::array2(py, &self.out.path, self.dims)
    }

    /// The path's cost in the metric (`None` when unsolved).
    #[getter]
    fn cost(&self) -> Option<f64> {
        self.out.cost
    }

    /// Samples drawn.
    #[getter]
    fn samples(&self) -> usize {
        self.out.samples
    }

    /// Collision checks made.
    #[getter]
    fn collision_checks(&self) -> u64 {
        self.out.collision_checks
    }

    /// Nodes in all trees.
    #[getter]
    fn nodes(&self) -> usize {
        self.out.nodes
    }

    /// Wall time of the plan in milliseconds, as the benchmark measures it.
    #[getter]
    fn time_ms(&self) -> f64 {
        self.out.time_ms
    }

    /// (ms, best cost) at each new best solution, as an `(n, 2)` array.
    #[getter]
    fn progress<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let flat = self
            .out
            .progress
            .iter()
            .flat_map(|&(t, c)| [t, c])
            .collect();
        convert::flat_array2(py, flat, 2)
    }

    /// The search's event log as a list of dicts (`events=True`), else `None`.
    #[getter]
    fn events<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyAny>>> {
        self.events_json
            .as_deref()
            .map(|t| convert::json_to_py(py, t))
            .transpose()
    }

    fn __repr__(&self) -> String {
        let cost = self.out.cost.map_or("None".into(), |c| format!("{c:.3}"));
        let solved = if self.out.solved { "True" } else { "False" };
        format!(
            "PlanResult({:?}, solved={solved}, cost={cost}, samples={}, time_ms={:.3})",
            self.out.planner, self.out.samples, self.out.time_ms
        )
    }
}

/// The planners' names, as `plan` and the command line take them (the
/// presets; `ALGORITHM+SAMPLER` names any other combination).
#[pyfunction]
pub fn planners() -> Vec<&'static str> {
    PlannerKind::names()
}

/// The plan request's options and their defaults, as `plan` takes them
/// (the command line's flags, with `_` for `-`).
#[pyfunction]
pub fn plan_options(py: Python<'_>) -> PyResult<Bound<'_, PyAny>> {
    let text = serde_json::to_string(&PlanRequest::default()).map_err(errors::plan)?;
    convert::json_to_py(py, &text)
}

/// Plans once on `scene` (a `Scene` or a scene file's path).
///
/// `planner` is a preset (`planners()`) or `ALGORITHM+SAMPLER`
/// (`"birrt-star+bridge"`). `model` is a `Model`, a model folder, or
/// `None` for the shipped model of the scene's robot. Every other option of
/// the plan request is a keyword (`plan_options()` lists them with their
/// defaults): `sampler`, `draws` (`"default"` or `"paper"`), `draw` (a list
/// of `"KEY=VALUE"` changes to the preset), `bridge_sigma`, `anytime`,
/// `step_size`, `goal_bias`, `extend_steps`, `straight_line_first`,
/// `step_limit`, `replan_limit`. `backend` runs the model and `events`
/// keeps the event log. The GIL is released while it plans.
#[pyfunction]
#[pyo3(signature = (
    scene, planner = "sil-rrt-star", seed = 0, max_samples = None, model = None, *,
    backend = "cpu", events = false, **options
))]
#[allow(clippy::too_many_arguments)]
pub fn plan(
    py: Python<'_>,
    scene: &Bound<'_, PyAny>,
    planner: &str,
    seed: u64,
    max_samples: Option<usize>,
    model: Option<&Bound<'_, PyAny>>,
    backend: &str,
    events: bool,
    options: Option<&Bound<'_, PyDict>>,
) -> PyResult<PyPlanResult> {
    let scene = scene_arg(scene)?;
    let given: Option<PyRef<'_, PyModel>> = model.and_then(|m| m.extract().ok());
    let fields = PyDict::new(py);
    if let Some(o) = options {
        fields.update(o.as_mapping())?;
    }
    fields.set_item("planner", planner)?;
    fields.set_item("seed", seed)?;
    fields.set_item("max_samples", max_samples)?;
    if let (Some(m), None) = (model, &given) {
        fields.set_item("model", m.str()?)?;
    }
    let json: serde_json::Value =
        serde_json::from_str(&convert::py_to_json(fields.as_any())?).map_err(errors::plan)?;
    let request = PlanRequest::from_json(json).map_err(errors::plan)?;
    let resolved = request.resolve(&scene.robot).map_err(errors::plan)?;
    let settings = PlanSettings {
        record_events: events,
        ..resolved.settings.clone()
    };
    let loaded = match resolved.combination.model {
        Some(_) if given.is_some() => given.map(|g| g.inner.clone()),
        Some(role) => {
            // The shipped folders are this package's, wherever it runs.
            let dir = match &request.model {
                Some(dir) => dir.clone(),
                None => shipped_model_dir(Env::of_robot(&scene.robot), role),
            };
            Some(LoadedModel::shared(&dir, role, backend_arg(backend)?)?)
        }
        None => None,
    };
    let dims = scene.robot.dims();
    let out = py.detach(move || run(&scene, &resolved, &settings, loaded))?;
    let events_json = events
        .then(|| serde_json::to_string(&out.events))
        .transpose()
        .map_err(errors::plan)?;
    Ok(PyPlanResult {
        out,
        dims,
        events_json,
    })
}

fn run(
    scene: &silrrt_core::scene::Scene,
    resolved: &ResolvedPlan,
    settings: &PlanSettings,
    loaded: Option<Arc<LoadedModel>>,
) -> PyResult<PlanOutcome> {
    let learned = loaded.as_ref().map(|m| m.learned(resolved));
    let env = Env::of_robot(&scene.robot);
    if let Some((m, trained)) = loaded.as_ref().and_then(|m| Some((m, m.env()?)))
        && trained != env
    {
        return Err(errors::ModelError::new_err(format!(
            "{}: a model for {} cannot plan for a {} scene",
            m.dir.display(),
            trained.name(),
            env.name()
        )));
    }
    let (out, _) =
        registry::plan_combination(scene, &resolved.combination, settings, learned.as_ref())
            .map_err(errors::plan)?;
    Ok(out)
}

/// The independent audit of `path` (rows of configurations) on `scene`:
/// `None` when it is a valid solution, else the audit's message (which
/// waypoint or edge, and what it touches).
#[pyfunction]
pub fn validate(scene: &Bound<'_, PyAny>, path: Vec<Vec<f64>>) -> PyResult<Option<String>> {
    let scene = scene_arg(scene)?;
    let path = convert::path(&scene.robot, "path", &path)?;
    Ok(validate_path(&scene, &path, planner_resolution(&scene))
        .err()
        .map(|e| e.to_string()))
}

//! `silrrt.plan`, `silrrt.validate` and `silrrt.planners`: one plan of any
//! planner through the planner registry, with the GIL released while it
//! runs, and the independent audit of a path.

use crate::args::{backend_arg, planner_arg};
use crate::convert;
use crate::errors;
use crate::model::{LoadedModel, PyModel, shipped_model_dir};
use crate::scene::scene_arg;
use numpy::PyArray2;
use pyo3::prelude::*;
use silrrt_core::generate::Env;
use silrrt_core::named::Named;
use silrrt_core::planner::sampler::DEFAULT_BRIDGE_SIGMA;
use silrrt_core::planner::validate::{planner_resolution, validate_path};
use silrrt_core::planner::{Fallback, PlanOutcome, PlanSettings};
use silrrt_learn::model::learned_sampler::{
    DEFAULT_FREE_DRAW_TRIES, DEFAULT_MAX_WIDENING, DEFAULT_MIXTURE_DRAWS, DEFAULT_STALL_GROWTH,
    DEFAULT_UNIFORM_MIX, DrawOptions,
};
use silrrt_learn::registry::{self, PlannerKind, draw_options};
use std::path::PathBuf;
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

/// The planners' names, as `plan` and the command line take them.
#[pyfunction]
pub fn planners() -> Vec<&'static str> {
    PlannerKind::names()
}

/// Plans once on `scene` (a `Scene` or a scene file's path).
///
/// `model` is a `Model`, a model folder, or `None` for the shipped model of
/// the scene's robot. Settings: `step_size`, `goal_bias`, `anytime`,
/// `extend_steps`, `straight_line_first`, `uniform_mix`, `stall_growth`,
/// `max_widening`, `free_draw_tries` (configurations a learned draw may try
/// for one that is free and reachable by a free first step; 1 = the
/// paper's), `mixture_draws` (learned draws a tree may take from one
/// decoded mixture while its branch goes on; 1 = decode whenever the input
/// changed) with `mixture_draws_anywhere`, `fallback` (`"uniform"`, or `"bridge"`: bridge-test
/// draws for every draw that is not a learned one) with `bridge_sigma`,
/// `backend` and `events` (keep the event log). The GIL is released while it plans.
#[pyfunction]
#[pyo3(signature = (
    scene, planner = "sil-rrt-star", seed = 0, max_samples = None, model = None, *,
    step_size = None, goal_bias = None, anytime = false, extend_steps = None,
    straight_line_first = false, uniform_mix = DEFAULT_UNIFORM_MIX,
    stall_growth = DEFAULT_STALL_GROWTH, max_widening = DEFAULT_MAX_WIDENING,
    free_draw_tries = DEFAULT_FREE_DRAW_TRIES, mixture_draws = DEFAULT_MIXTURE_DRAWS,
    mixture_draws_anywhere = false, fallback = "uniform",
    bridge_sigma = DEFAULT_BRIDGE_SIGMA, backend = "cpu", events = false
))]
#[allow(clippy::too_many_arguments)]
pub fn plan(
    py: Python<'_>,
    scene: &Bound<'_, PyAny>,
    planner: &str,
    seed: u64,
    max_samples: Option<usize>,
    model: Option<&Bound<'_, PyAny>>,
    step_size: Option<f64>,
    goal_bias: Option<f64>,
    anytime: bool,
    extend_steps: Option<usize>,
    straight_line_first: bool,
    uniform_mix: f64,
    stall_growth: f64,
    max_widening: f64,
    free_draw_tries: u32,
    mixture_draws: u32,
    mixture_draws_anywhere: bool,
    fallback: &str,
    bridge_sigma: f64,
    backend: &str,
    events: bool,
) -> PyResult<PyPlanResult> {
    let scene = scene_arg(scene)?;
    let kind = planner_arg(planner)?;
    let draws = draw_options(DrawOptions {
        uniform_mix,
        stall_growth,
        max_widening,
        free_draw_tries,
        mixture_draws,
        mixture_draws_anywhere,
    })
    .map_err(errors::plan)?;
    let fallback = Fallback::named(fallback, bridge_sigma)
        .map_err(|e| errors::PlanError::new_err(format!("fallback / bridge_sigma: {e}")))?;
    let defaults = PlanSettings::default();
    let step_size = step_size.unwrap_or(defaults.step_size);
    if !(step_size.is_finite() && step_size > 0.0) {
        return Err(errors::PlanError::new_err(format!(
            "step_size: expected a positive number, got {step_size}"
        )));
    }
    let goal_bias = goal_bias.unwrap_or(defaults.goal_bias);
    if !(0.0..=1.0).contains(&goal_bias) {
        return Err(errors::PlanError::new_err(format!(
            "goal_bias: expected a number in [0, 1], got {goal_bias}"
        )));
    }
    if extend_steps == Some(0) {
        return Err(errors::PlanError::new_err(
            "extend_steps: expected at least 1, got 0",
        ));
    }
    let settings = PlanSettings {
        step_size,
        goal_bias,
        max_samples: max_samples.unwrap_or_else(|| kind.protocol_cap(&scene.robot)),
        anytime,
        seed,
        record_events: events,
        extend_steps,
        straight_line_first,
        fallback,
    };
    let loaded = match (kind.model(), model) {
        (None, _) => None,
        (Some(role), Some(m)) => Some(match m.extract::<PyRef<'_, PyModel>>() {
            Ok(given) => given.inner.clone(),
            Err(_) => LoadedModel::shared(&m.extract::<PathBuf>()?, role, backend_arg(backend)?)?,
        }),
        (Some(role), None) => {
            let dir = shipped_model_dir(Env::of_robot(&scene.robot), role);
            Some(LoadedModel::shared(&dir, role, backend_arg(backend)?)?)
        }
    };
    let dims = scene.robot.dims();
    let out = py.detach(move || run(&scene, kind, &settings, loaded, draws))?;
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
    kind: PlannerKind,
    settings: &PlanSettings,
    loaded: Option<Arc<LoadedModel>>,
    draws: DrawOptions,
) -> PyResult<PlanOutcome> {
    let learned = loaded.as_ref().map(|m| m.learned(draws));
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
    let (out, _) = registry::plan(scene, kind, settings, learned.as_ref()).map_err(errors::plan)?;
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

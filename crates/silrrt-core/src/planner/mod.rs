//! Sampling-based planners behind one [`Planner`] trait, with samples drawn
//! through a [`Sampler`].
//!
//! - [`single`]: RRT (goal bias) and RRT* (k-nearest rewiring), one tree.
//! - [`bidir`]: BiRRT* and RRT-Connect, two trees with alternating expansion
//!   and a greedy connection attempt after each extension.
//! - [`registry`]: algorithms combined with samplers, and the presets users
//!   name; [`request`]: one plan request, as every front end builds it;
//!   [`draws`]: a learned sampler's options and their presets.
//!
//! A *sample* is one draw from the sampler (docs/protocol.md §3); the cap bounds draws.

pub mod bidir;
pub mod draws;
pub mod events;
pub mod nn;
pub mod registry;
pub mod replay;
pub mod request;
pub mod sampler;
mod search;
pub mod single;
pub mod tree;
pub mod validate;

use crate::config::Config;
use crate::scene::Scene;
pub use draws::{DrawOptions, DrawPreset};
pub use events::{EventLog, Gaussian, SearchEvent, TreeSide};
pub use registry::{Algorithm, Combination, ModelRole, PlannerKind, SamplerKind};
pub use request::{PlanRequest, RequestError, ResolvedPlan};
pub use sampler::{Fallback, PlanRng, Sample, SampleRequest, Sampler, UniformSampler};
use serde::Serialize;
use std::time::Duration;

/// Settings shared by every planner (defaults from docs/protocol.md §3).
#[derive(Clone, Debug, PartialEq)]
pub struct PlanSettings {
    /// Largest extension, in the metric `d`; `None` is the scene's own
    /// ([`Scene::step_size`](crate::scene::Scene::step_size), which follows
    /// the scene's size).
    pub step_size: Option<f64>,
    /// Probability of sampling the goal (RRT and RRT* only).
    pub goal_bias: f64,
    /// The sample cap.
    pub max_samples: usize,
    /// Keep refining until the cap instead of stopping at the first solution.
    pub anytime: bool,
    /// Seed of the plan's random generator.
    pub seed: u64,
    /// Whether to keep the event log.
    pub record_events: bool,
    /// How many steps a draw may extend a bidirectional tree towards it,
    /// each step checked and added as a node, stopping at the first blocked
    /// one; `None` is the planner's own default (1, the classic extension,
    /// for BiRRT\* and RRT-Connect; [`bidir::SIL_EXTEND_STEPS`] for
    /// SIL-RRT\*). Single-tree planners always take one step.
    pub extend_steps: Option<usize>,
    /// Bidirectional planners: try the straight motion from the start to
    /// the goal before growing any tree, and return it when it is valid (no
    /// sample drawn). VAMP's RRTC does this. Off by default, so that the
    /// benchmark's planners stay the classic ones (docs/benchmark.md,
    /// "Side by side with VAMP").
    pub straight_line_first: bool,
    /// How draws that are not learned ones are made: uniform (the default)
    /// or by a bridge test.
    pub fallback: Fallback,
    /// A wall-clock limit: the plan stops drawing once it has run this
    /// long, whatever its sample cap (OMPL's `time_limit`). `None`: only the
    /// cap stops it.
    pub time_limit: Option<Duration>,
    /// Bidirectional planners: how many draws are made by the plan's
    /// fallback before the first one from its sampler. The sampler is begun
    /// (a learned one encodes the scene) only when a plan makes that many
    /// draws without a solution, so a problem that uniform draws solve soon
    /// never pays for a network. `None` is the planner's own default:
    /// [`bidir::sil_connect_uniform_first`] for SIL-Connect, 0 for the others
    /// (any number is a no-op with uniform draws, whose draws are the
    /// fallback's).
    pub uniform_first: Option<usize>,
}

impl PlanSettings {
    /// The same settings with anytime refinement off, for planners that
    /// always stop at their first solution (RRT).
    pub fn first_solution_only(&self) -> PlanSettings {
        PlanSettings {
            anytime: false,
            ..self.clone()
        }
    }
}

impl Default for PlanSettings {
    fn default() -> Self {
        PlanSettings {
            step_size: None,
            goal_bias: 0.05,
            max_samples: 200,
            anytime: false,
            straight_line_first: false,
            seed: 0,
            record_events: false,
            extend_steps: None,
            fallback: Fallback::Uniform,
            time_limit: None,
            uniform_first: None,
        }
    }
}

/// What a plan returns.
#[derive(Clone, Debug, Default, Serialize)]
pub struct PlanOutcome {
    /// The planner's name.
    pub planner: String,
    /// Whether a path was found.
    pub solved: bool,
    /// From the start to a configuration within the goal radius; empty when unsolved.
    pub path: Vec<Config>,
    /// The path's cost (sum of `d`), when solved.
    pub cost: Option<f64>,
    /// Samples drawn.
    pub samples: usize,
    /// Collision checks made.
    pub collision_checks: u64,
    /// Nodes in all trees.
    pub nodes: usize,
    /// Wall time of the whole plan, sampler set-up included.
    pub time_ms: f64,
    /// The search, when recording was asked for.
    #[serde(skip)]
    pub events: Vec<SearchEvent>,
    /// (ms since the plan started, best cost) at each new best solution:
    /// one entry for a first-solution run, the cost-over-time curve of an
    /// anytime one.
    #[serde(skip)]
    pub progress: Vec<(f64, f64)>,
}

/// A planner. Implementations are stateless; all per-plan state lives in the call.
pub trait Planner: Send + Sync {
    /// The name used on the command line.
    fn name(&self) -> &'static str;

    /// Plans on `scene`, drawing samples from `sampler`.
    fn plan(
        &self,
        scene: &Scene,
        sampler: &mut dyn Sampler,
        settings: &PlanSettings,
    ) -> PlanOutcome;
}

/// Plans with a uniform sampler.
pub fn plan_uniform(scene: &Scene, planner: &dyn Planner, settings: &PlanSettings) -> PlanOutcome {
    planner.plan(scene, &mut UniformSampler, settings)
}

/// The cost of a path: the sum of `d` over consecutive waypoints.
pub fn path_cost(robot: &crate::robot::Robot, path: &[Config]) -> f64 {
    path.windows(2).map(|w| robot.distance(&w[0], &w[1])).sum()
}

/// OMPL's k-nearest rule: `ceil(e · (1 + 1/dims) · ln n)`, at least 1.
pub fn rewire_k(n: usize, dims: usize) -> usize {
    let k = std::f64::consts::E * (1.0 + 1.0 / dims as f64) * (n.max(1) as f64).ln();
    (k.ceil() as usize).max(1)
}

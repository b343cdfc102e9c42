//! WSIL's options and schedules: ε (the chance of a plain-RRT episode)
//! and K (the weight's tolerance), with their defaults from
//! `docs/protocol.md` §5.

use crate::model::BackendKind;
use serde::{Deserialize, Serialize};

/// The uniform mix of WSIL's collecting SIL-RRT\*: 0.3, with which the
/// shipped WSIL models were trained. The planner's own default
/// ([`DEFAULT_UNIFORM_MIX`](crate::model::learned_sampler::DEFAULT_UNIFORM_MIX))
/// was chosen for planning on the hard sets; the collection keeps the mix
/// its runs were measured with, so that their commands collect the same
/// episodes.
pub const WSIL_UNIFORM_MIX: f64 = 0.3;

/// WSIL's options; defaults from docs/protocol.md §5.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct WsilOptions {
    /// Iterations (one episode and one step on each network).
    pub iterations: usize,
    /// Seed of episodes and batches.
    pub seed: u64,
    /// Batch size.
    pub batch: usize,
    /// Distinct workspaces per batch.
    pub clouds_per_batch: usize,
    /// Adam learning rate.
    pub learning_rate: f64,
    /// Buffer capacity (paths).
    pub buffer: usize,
    /// ε at the start.
    pub epsilon_start: f64,
    /// ε after annealing.
    pub epsilon_end: f64,
    /// Fraction of the iterations over which ε falls linearly.
    pub epsilon_anneal_fraction: f64,
    /// K at the start.
    pub k_start: f64,
    /// K is divided by μ ...
    pub k_divisor: f64,
    /// ... every this many iterations.
    pub k_every: usize,
    /// Weight of the entropy bonus.
    pub entropy_weight: f64,
    /// Probability of a uniform draw in the collecting SIL-RRT*.
    pub uniform_mix: f64,
    /// Collect with anytime refinement up to the sample cap, instead of
    /// stopping at the first solution (which gives longer paths to imitate).
    pub collect_anytime: bool,
    /// Train the estimator on plain-RRT episodes too. Off by default: the
    /// estimator predicts what SIL-RRT* with the current sampler finds (the
    /// paper's definition), and fitting RRT's long, erratic paths as well
    /// leaves it too far off to tell good paths from bad (`docs/wsil.md`).
    #[serde(default)]
    pub estimator_on_rrt_paths: bool,
    /// Checkpoint every N iterations.
    pub checkpoint_every: usize,
    /// Draw every Nth episode in full in Rerun.
    pub log_episode_every: usize,
    /// The backend.
    pub backend: BackendKind,
    /// Subdivide every buffered path (demonstrations and episodes) so that
    /// its waypoints are at most this far apart before drawing transitions
    /// (`None`: as recorded, which runs saved before this option read as);
    /// see [`crate::train::data::subdivide_path`] and [`DEFAULT_WAYPOINT_SPACING`].
    #[serde(default)]
    pub waypoint_spacing: Option<f64>,
    /// Show each batch's clouds and paths under a random symmetry of the
    /// workspace (see [`crate::train::augment::Symmetry`]); runs saved before this
    /// option read as false.
    #[serde(default)]
    pub augment_symmetry: bool,
    /// Extension steps of the SIL-RRT\* that collects episodes (see
    /// [`silrrt_core::planner::PlanSettings::extend_steps`]). One, the classic
    /// extension, by default, and what runs saved before this option used;
    /// see [`DEFAULT_COLLECT_EXTEND_STEPS`].
    #[serde(default = "default_collect_extend_steps")]
    pub collect_extend_steps: usize,
    /// Free-draw tries of the SIL-RRT\* that collects episodes (see
    /// [`crate::model::learned_sampler::DrawOptions::free_draw_tries`]).
    /// One, the paper's draw, by default, and what runs saved before this
    /// option used; see [`DEFAULT_COLLECT_FREE_DRAW_TRIES`].
    #[serde(default = "default_collect_free_draw_tries")]
    pub collect_free_draw_tries: u32,
}

/// The default [`WsilOptions::collect_free_draw_tries`]: one try, the
/// paper's draw, although SIL-RRT\* plans with
/// [`crate::model::learned_sampler::DEFAULT_FREE_DRAW_TRIES`].
///
/// The shipped WSIL models were collected so, and a default that followed
/// the planner's would make their commands collect other episodes; free
/// draws in the collection are not measured.
pub const DEFAULT_COLLECT_FREE_DRAW_TRIES: u32 = 1;

fn default_collect_free_draw_tries() -> u32 {
    DEFAULT_COLLECT_FREE_DRAW_TRIES
}

/// The default [`WsilOptions::collect_extend_steps`]: one step, although
/// SIL-RRT\* plans with [`silrrt_core::planner::bidir::SIL_EXTEND_STEPS`].
///
/// WSIL imitates the paths it collects, so it wants them short, and a
/// one-step tree refined for the sample cap gives shorter paths. Measured
/// on the 2D validation set, evaluated with 2 steps, paired change of path
/// length against the pretrained model: collected with 1 step −0.131 ±
/// 0.054, with 2 steps −0.039 ± 0.054.
pub const DEFAULT_COLLECT_EXTEND_STEPS: usize = 1;

fn default_collect_extend_steps() -> usize {
    DEFAULT_COLLECT_EXTEND_STEPS
}

impl Default for WsilOptions {
    fn default() -> Self {
        WsilOptions {
            iterations: 5000,
            seed: 0,
            batch: 64,
            clouds_per_batch: 8,
            learning_rate: 3e-4,
            buffer: 5000,
            epsilon_start: 1.0,
            epsilon_end: 0.1,
            epsilon_anneal_fraction: 0.5,
            k_start: 8.0,
            k_divisor: 2.0,
            k_every: 1000,
            entropy_weight: 0.01,
            uniform_mix: WSIL_UNIFORM_MIX,
            collect_anytime: true,
            estimator_on_rrt_paths: false,
            checkpoint_every: 250,
            log_episode_every: 50,
            backend: BackendKind::Cpu,
            waypoint_spacing: Some(DEFAULT_WAYPOINT_SPACING),
            augment_symmetry: false,
            collect_extend_steps: DEFAULT_COLLECT_EXTEND_STEPS,
            collect_free_draw_tries: DEFAULT_COLLECT_FREE_DRAW_TRIES,
        }
    }
}

/// The default [`WsilOptions::waypoint_spacing`]: three steps.
///
/// The buffer's paths are RRT\* paths, whose rewired edges can span many
/// steps; the collected ones, refined for the whole sample cap, often cross
/// the workspace in one or two edges, and imitating such far waypoints
/// widens the Gaussian. Cutting every edge at the step size helps where
/// paths are nearly straight and hurts where they bend round obstacles (the
/// far waypoint is the next corner to aim at). Measured on the validation
/// sets (`silrrt evaluate --trials 3`; the paired mean change of path length
/// against the pretrained model over the plans both solve, ± its standard
/// error), as recorded / spacing 6 / spacing 2: 2D +0.11 ± 0.05 /
/// −0.18 ± 0.04 / +0.07 ± 0.05; rigid +0.01 ± 0.05 / +0.03 ± 0.06 /
/// +0.33 ± 0.07; 3D +0.26 ± 0.02 / −0.025 ± 0.012 / −0.090 ± 0.015.
pub const DEFAULT_WAYPOINT_SPACING: f64 = 6.0;

/// ε at iteration `it` (0-based): linear from `epsilon_start` to
/// `epsilon_end` over the first `epsilon_anneal_fraction` of the run, then flat.
pub fn epsilon(o: &WsilOptions, it: usize) -> f64 {
    let span = (o.iterations as f64 * o.epsilon_anneal_fraction).max(1.0);
    let t = (it as f64 / span).min(1.0);
    o.epsilon_start + (o.epsilon_end - o.epsilon_start) * t
}

/// K at iteration `it`: `k_start / μ^(it / k_every)`.
pub fn k_at(o: &WsilOptions, it: usize) -> f64 {
    let steps = (it / o.k_every.max(1)) as i32;
    o.k_start / o.k_divisor.powi(steps)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn k_is_divided_by_mu_every_k_every_iterations() {
        let o = WsilOptions::default();
        assert_eq!(k_at(&o, 0), 8.0);
        assert_eq!(k_at(&o, 999), 8.0);
        assert_eq!(k_at(&o, 1000), 4.0);
        assert_eq!(k_at(&o, 2500), 2.0);
        assert_eq!(k_at(&o, 3999), 1.0);
        assert_eq!(k_at(&o, 4999), 0.5);
    }

    #[test]
    fn epsilon_anneals_linearly_over_the_first_half() {
        let o = WsilOptions::default();
        assert_eq!(epsilon(&o, 0), 1.0);
        assert!((epsilon(&o, 1250) - 0.55).abs() < 1e-12);
        assert!((epsilon(&o, 2500) - 0.1).abs() < 1e-12);
        assert!((epsilon(&o, 4000) - 0.1).abs() < 1e-12);
    }

    #[test]
    fn old_option_files_read_with_the_estimator_default() {
        let mut o = serde_json::to_value(WsilOptions::default()).unwrap();
        o.as_object_mut().unwrap().remove("estimator_on_rrt_paths");
        let o: WsilOptions = serde_json::from_value(o).unwrap();
        assert!(!o.estimator_on_rrt_paths);
    }

    #[test]
    fn old_option_files_collect_with_the_papers_single_try() {
        let tuned = WsilOptions {
            collect_free_draw_tries: 10,
            ..WsilOptions::default()
        };
        let mut o = serde_json::to_value(tuned).unwrap();
        o.as_object_mut().unwrap().remove("collect_free_draw_tries");
        let o: WsilOptions = serde_json::from_value(o).unwrap();
        assert_eq!(o.collect_free_draw_tries, 1);
        assert_eq!(WsilOptions::default().collect_free_draw_tries, 1);
    }
}

//! What a WSIL run tells the outside after each iteration: the one channel
//! through which the command line's progress bar, its Rerun recording and
//! the workbench's WSIL view follow a run.

use serde::{Deserialize, Serialize};
use silrrt_core::scene::Scene;

/// One collected episode, as a watcher sees it.
#[derive(Clone, Debug)]
pub struct EpisodeTick {
    /// The scene planned on.
    pub scene: Scene,
    /// What the collecting planner returned (with its event log).
    pub outcome: silrrt_core::planner::PlanOutcome,
    /// Whether plain RRT collected it (probability ε), else SIL-RRT*.
    pub by_rrt: bool,
    /// Its weight `w` under the current estimator and K, when solved.
    pub weight: Option<f64>,
}

/// What a watcher of a WSIL run is told after each iteration.
#[derive(Clone, Debug)]
pub struct WsilTick {
    /// Iterations done.
    pub iteration: usize,
    /// Of all iterations.
    pub iterations: usize,
    /// ε of this iteration.
    pub epsilon: f64,
    /// K of this iteration.
    pub k: f64,
    /// Sampler loss.
    pub sampler_loss: f64,
    /// Estimator loss.
    pub estimator_loss: f64,
    /// The batch's weights.
    pub batch_weights: Vec<f32>,
    /// Paths in the buffer.
    pub buffer_len: usize,
    /// Per batched path, the estimator's cost and the real one (C_est, C_real).
    pub batch_costs: Vec<(f32, f32)>,
    /// The episode collected in this iteration, when the watcher asked for
    /// it ([`WsilWatcher::wants_episode`]).
    pub episode: Option<EpisodeTick>,
}

/// Follows a WSIL run.
pub trait WsilWatcher {
    /// Whether iteration `iteration` (0-based) should keep its episode with
    /// the search's event log, which costs time to record.
    fn wants_episode(&self, iteration: usize) -> bool;

    /// Called after every iteration.
    fn tick(&mut self, tick: WsilTick);
}

/// A closure watches every iteration and asks for no episodes.
impl<F: FnMut(WsilTick)> WsilWatcher for F {
    fn wants_episode(&self, _iteration: usize) -> bool {
        false
    }

    fn tick(&mut self, tick: WsilTick) {
        self(tick)
    }
}

/// A watcher that wants every episode (the workbench draws each one).
pub struct EveryEpisode<F: FnMut(WsilTick)>(pub F);

impl<F: FnMut(WsilTick)> WsilWatcher for EveryEpisode<F> {
    fn wants_episode(&self, _iteration: usize) -> bool {
        true
    }

    fn tick(&mut self, tick: WsilTick) {
        (self.0)(tick)
    }
}

/// What a finished run reports.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct WsilReport {
    /// Iterations done in all.
    pub iterations: usize,
    /// Mean sampler loss over the last 100 iterations.
    pub sampler_loss: f64,
    /// Mean estimator loss over the last 100 iterations.
    pub estimator_loss: f64,
    /// Episodes solved by RRT and by SIL-RRT*, and attempted by each.
    pub episodes: EpisodeCounts,
    /// Mean weight over the last 100 batches.
    pub mean_weight: f64,
    /// Wall time in all, seconds.
    pub wall_time_s: f64,
    /// Wall time per 1000 iterations, seconds.
    pub seconds_per_1000_iterations: f64,
    /// Whether the run continued from a checkpoint.
    pub resumed: bool,
    /// SHA-256 of the data set folder.
    pub data_checksum_sha256: String,
}

/// Episode tallies.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct EpisodeCounts {
    /// RRT episodes.
    pub rrt: usize,
    /// Of which solved.
    pub rrt_solved: usize,
    /// SIL-RRT* episodes.
    pub sil: usize,
    /// Of which solved.
    pub sil_solved: usize,
}

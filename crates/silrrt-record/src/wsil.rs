//! A WSIL run in Rerun: the losses, ε, K, the batch's weights, the
//! buffer's C_real against C_est, and every Nth episode in full, logged on
//! the `iteration` timeline by a [`WsilRecording`].
//!
//! The recording takes each iteration as a plain [`WsilFrame`], so this
//! crate knows nothing of the training loop; the command line's watcher of
//! a run hands its ticks on.

use crate::rerun;
use crate::{Recorder, search};
use silrrt_core::planner::PlanOutcome;
use silrrt_core::planner::replay::SearchSnapshot;
use silrrt_core::scene::Scene;
use std::collections::VecDeque;

/// Entity paths of the WSIL stream.
pub mod entities {
    /// Sampler and estimator losses.
    pub const LOSS: &str = "wsil/loss";
    /// ε.
    pub const EPSILON: &str = "wsil/epsilon";
    /// K.
    pub const K: &str = "wsil/k";
    /// Histogram of the batch's weights (10 bins over [0, 1]).
    pub const WEIGHTS: &str = "wsil/weights";
    /// Mean batch weight.
    pub const MEAN_WEIGHT: &str = "wsil/mean_weight";
    /// Points (C_est, C_real) of recently batched buffer paths.
    pub const COSTS: &str = "wsil/buffer/cost_real_vs_est";
    /// Buffer fill.
    pub const BUFFER_LEN: &str = "wsil/buffer/len";
    /// An episode drawn in full: `.../scene`, `.../search`, `.../weight`.
    pub const EPISODE: &str = "wsil/episode";
}

/// How many recent (C_est, C_real) pairs the cost scatter shows.
const COST_WINDOW: usize = 1000;
/// The cost scatter is logged every this many iterations.
const COSTS_EVERY: usize = 25;

/// One WSIL iteration, as the recording draws it.
#[derive(Clone, Copy, Debug)]
pub struct WsilFrame<'a> {
    /// Iterations done (1 after the first).
    pub iteration: usize,
    /// ε of this iteration.
    pub epsilon: f64,
    /// K of this iteration.
    pub k: f64,
    /// Sampler loss.
    pub sampler_loss: f64,
    /// Estimator loss.
    pub estimator_loss: f64,
    /// The batch's weights.
    pub batch_weights: &'a [f32],
    /// Paths in the buffer.
    pub buffer_len: usize,
    /// Per batched path, (C_est, C_real).
    pub batch_costs: &'a [(f32, f32)],
    /// The episode collected in this iteration, when it was kept
    /// ([`WsilRecording::wants_episode`]).
    pub episode: Option<EpisodeFrame<'a>>,
}

/// An episode drawn in full.
#[derive(Clone, Copy, Debug)]
pub struct EpisodeFrame<'a> {
    /// The scene planned on.
    pub scene: &'a Scene,
    /// What the collecting planner returned, with its event log.
    pub outcome: &'a PlanOutcome,
    /// Its weight, when solved.
    pub weight: Option<f64>,
}

/// Logs a WSIL run to a [`Recorder`] (a disabled one costs nothing).
pub struct WsilRecording<'a> {
    rec: &'a Recorder,
    episode_every: usize,
    costs: VecDeque<(f32, f32)>,
}

impl<'a> WsilRecording<'a> {
    /// Logs to `rec`, drawing every `episode_every`-th episode in full.
    pub fn new(rec: &'a Recorder, episode_every: usize) -> WsilRecording<'a> {
        WsilRecording {
            rec,
            episode_every: episode_every.max(1),
            costs: VecDeque::new(),
        }
    }
}

impl WsilRecording<'_> {
    /// Whether iteration `iteration` (0-based) should keep its episode for
    /// the recording.
    pub fn wants_episode(&self, iteration: usize) -> bool {
        self.rec.is_enabled() && iteration.is_multiple_of(self.episode_every)
    }

    /// Logs one iteration.
    pub fn log(&mut self, t: WsilFrame<'_>) {
        if !self.rec.is_enabled() {
            return;
        }
        self.costs.extend(t.batch_costs.iter().copied());
        while self.costs.len() > COST_WINDOW {
            self.costs.pop_front();
        }
        use entities as e;
        let (rec, it) = (self.rec, t.iteration - 1);
        rec.set_step("iteration", it as u64);
        let w = t.batch_weights;
        let mean_w = w.iter().map(|&x| x as f64).sum::<f64>() / w.len().max(1) as f64;
        rec.scalar(&format!("{}/sampler", e::LOSS), t.sampler_loss);
        rec.scalar(&format!("{}/estimator", e::LOSS), t.estimator_loss);
        rec.scalar(e::EPSILON, t.epsilon);
        rec.scalar(e::K, t.k);
        rec.scalar(e::BUFFER_LEN, t.buffer_len as f64);
        rec.scalar(e::MEAN_WEIGHT, mean_w);
        let mut bins = [0f64; 10];
        for &x in w {
            bins[((x.clamp(0.0, 1.0) * 10.0) as usize).min(9)] += 1.0;
        }
        rec.log(e::WEIGHTS, &rerun::BarChart::new(bins.to_vec()));
        if it.is_multiple_of(COSTS_EVERY) {
            let pts: Vec<[f32; 2]> = self.costs.iter().map(|&(est, real)| [est, real]).collect();
            rec.log(e::COSTS, &rerun::Points2D::new(pts).with_radii([0.15]));
        }
        if let Some(ep) = t.episode {
            let base = e::EPISODE;
            let scene = ep.scene;
            search::log_scene(rec, &format!("{base}/scene"), scene, false);
            let snap = SearchSnapshot::after_all(scene.start, scene.goal, &ep.outcome.events);
            search::log_snapshot(rec, &format!("{base}/search"), scene, &snap);
            search::log_path(rec, &format!("{base}/search"), scene, &ep.outcome.path);
            if let (Some(cost), Some(weight)) = (ep.outcome.cost, ep.weight) {
                rec.scalar(&format!("{base}/weight"), weight);
                rec.scalar(&format!("{base}/cost"), cost);
            }
        }
    }
}

//! Weighted self-imitation learning (the paper's Algorithm 1,
//! `docs/protocol.md` §5): fine-tunes a pretrained sampler on the paths it
//! finds itself, each path weighted by how much shorter it is than the
//! estimator predicts.
//!
//! Each iteration collects one episode on a random train scenario (plain RRT
//! with probability ε, else SIL-RRT\* with the current sampler), adds a
//! solution to the FIFO buffer, then takes one step on each network from a
//! batch drawn from the buffer. A [`WsilWatcher`] hears about every
//! iteration (the command line's bar and Rerun stream, the workbench).
//!
//! - [`options`]: the options, ε and K schedules;
//! - [`loss`]: the weight and both losses;
//! - [`watch`]: what a watcher is told, and the final report;
//! - [`run`]: the run itself, as a [`WsilRun`] with resume, collect, step,
//!   report and checkpoint steps.

pub mod loss;
pub mod options;
pub mod run;
pub mod watch;

pub use loss::{estimator_mask, masked_half_mse, sampler_loss, weight};
pub use options::{
    DEFAULT_COLLECT_EXTEND_STEPS, DEFAULT_COLLECT_FREE_DRAW_TRIES, DEFAULT_WAYPOINT_SPACING,
    WsilOptions, epsilon, k_at,
};
pub use run::{WsilRun, checkpoint_options};
pub use watch::{EpisodeCounts, EpisodeTick, EveryEpisode, WsilReport, WsilTick, WsilWatcher};

use super::TrainError;
use silrrt_core::generate::ProblemSet;
use std::path::Path;

/// Runs WSIL from the model in `base`, writing the tuned model to `out`;
/// resumes from `out/checkpoint` when it holds a compatible run.
pub fn wsil(
    set: &ProblemSet,
    base: &Path,
    out: &Path,
    opts: &WsilOptions,
    watcher: &mut dyn WsilWatcher,
) -> Result<WsilReport, TrainError> {
    let mut run = WsilRun::start(set, base, out, opts)?;
    while !run.is_done() {
        run.iteration(watcher)?;
    }
    run.finish()
}

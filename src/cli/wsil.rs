//! `silrrt wsil`: weighted self-imitation fine-tuning of a pretrained model.

use super::args::{RerunArgs, training_bar};
use super::common::{FineTuneFolders, LoopArgs, open_set};
use super::loss_log::LossLog;
use anyhow::Result;
use silrrt::model::probe::Workload;
use silrrt::record::Recorder;
use silrrt::record::wsil::{EpisodeFrame, WsilFrame, WsilRecording};
use silrrt::train::wsil::{WsilOptions, WsilTick, WsilWatcher, wsil};

/// Arguments of `silrrt wsil`; every hyperparameter has docs/protocol.md §5's default.
#[derive(clap::Args, Debug)]
pub struct WsilArgs {
    #[command(flatten)]
    folders: FineTuneFolders,
    #[command(flatten)]
    looping: LoopArgs,
    /// Buffer capacity, in paths.
    #[arg(long, default_value_t = WsilOptions::default().buffer)]
    buffer: usize,
    /// ε (probability of collecting with plain RRT) at the start ...
    #[arg(long, default_value_t = WsilOptions::default().epsilon_start)]
    epsilon_start: f64,
    /// ... and after annealing.
    #[arg(long, default_value_t = WsilOptions::default().epsilon_end)]
    epsilon_end: f64,
    /// Fraction of the run over which ε falls linearly.
    #[arg(long, default_value_t = WsilOptions::default().epsilon_anneal_fraction)]
    epsilon_anneal_fraction: f64,
    /// K at the start of the run.
    #[arg(long, default_value_t = WsilOptions::default().k_start)]
    k_start: f64,
    /// μ: K is divided by this ...
    #[arg(long, default_value_t = WsilOptions::default().k_divisor)]
    k_divisor: f64,
    /// ... every this many iterations.
    #[arg(long, default_value_t = WsilOptions::default().k_every)]
    k_every: usize,
    /// λ, the weight of the entropy bonus.
    #[arg(long, default_value_t = WsilOptions::default().entropy_weight)]
    entropy_weight: f64,
    /// Probability of a uniform draw in the collecting SIL-RRT*.
    #[arg(long, default_value_t = WsilOptions::default().uniform_mix)]
    uniform_mix: f64,
    /// Collect with SIL-RRT* stopping at its first solution, instead of
    /// refining until the sample cap.
    #[arg(long)]
    collect_first_solution: bool,
    /// Train the estimator on the plain-RRT episodes too (by default it
    /// learns only from demonstrations and SIL-RRT* episodes).
    #[arg(long)]
    estimator_on_rrt_paths: bool,
    /// Split every buffered path so that consecutive waypoints are at most
    /// this far apart before training on it (0: as recorded; the shipped 3D
    /// model uses 2, the step size).
    #[arg(long, default_value_t = silrrt::train::wsil::DEFAULT_WAYPOINT_SPACING)]
    waypoint_spacing: f64,
    /// Show each cloud and its paths under a random mirror or quarter turn
    /// of the workspace in every batch (see `silrrt train --help`).
    #[arg(long)]
    augment_symmetry: bool,
    /// Extension steps of the SIL-RRT* that collects episodes (1: the
    /// classic extension, which gives shorter paths to imitate).
    #[arg(long, default_value_t = silrrt::train::wsil::DEFAULT_COLLECT_EXTEND_STEPS)]
    collect_extend_steps: usize,
    /// Free-draw tries of the SIL-RRT* that collects episodes (1: the
    /// paper's draw, which the shipped WSIL models were collected with; see
    /// `silrrt plan --help`, whose default is 10).
    #[arg(long, default_value_t = silrrt::train::wsil::DEFAULT_COLLECT_FREE_DRAW_TRIES)]
    collect_free_draw_tries: u32,
    /// Draw every Nth episode in full in Rerun.
    #[arg(long, default_value_t = WsilOptions::default().log_episode_every)]
    log_episode_every: usize,
    /// Stream to Rerun.
    #[command(flatten)]
    rerun: RerunArgs,
    #[command(flatten)]
    curves: super::loss_log::CurveArgs,
}

pub fn run(a: WsilArgs) -> Result<()> {
    let f = &a.folders;
    let set = open_set(&f.data, f.env)?;
    let l = &a.looping;
    l.check()?;
    anyhow::ensure!(
        a.buffer > 0 && a.k_every > 0,
        "--buffer and --k-every must be positive"
    );
    anyhow::ensure!(
        (0.0..=1.0).contains(&a.epsilon_start) && (0.0..=1.0).contains(&a.epsilon_end),
        "--epsilon-start and --epsilon-end must be in [0, 1]"
    );
    anyhow::ensure!(
        (0.0..=1.0).contains(&a.uniform_mix),
        "--uniform-mix must be in [0, 1], got {}",
        a.uniform_mix
    );
    anyhow::ensure!(
        a.k_divisor > 0.0 && a.k_start.is_finite() && a.entropy_weight.is_finite(),
        "--k-divisor must be positive and K, λ finite"
    );
    super::common::check_at_least_one("--collect-extend-steps", Some(a.collect_extend_steps))?;
    super::common::check_at_least_one(
        "--collect-free-draw-tries",
        Some(a.collect_free_draw_tries as usize),
    )?;
    let opts = WsilOptions {
        iterations: l.iterations_or(WsilOptions::default().iterations),
        seed: l.seed,
        batch: l.batch,
        clouds_per_batch: l.clouds_per_batch.max(1),
        learning_rate: l.learning_rate,
        buffer: a.buffer,
        epsilon_start: a.epsilon_start,
        epsilon_end: a.epsilon_end,
        epsilon_anneal_fraction: a.epsilon_anneal_fraction,
        k_start: a.k_start,
        k_divisor: a.k_divisor,
        k_every: a.k_every,
        entropy_weight: a.entropy_weight,
        uniform_mix: a.uniform_mix,
        collect_anytime: !a.collect_first_solution,
        estimator_on_rrt_paths: a.estimator_on_rrt_paths,
        checkpoint_every: l.checkpoint_every,
        log_episode_every: a.log_episode_every.max(1),
        backend: {
            super::common::log_backend(l.backend, Workload::Training);
            l.backend.resolve_for(Workload::Training)
        },
        waypoint_spacing: super::common::waypoint_spacing(a.waypoint_spacing)?,
        augment_symmetry: a.augment_symmetry,
        collect_extend_steps: a.collect_extend_steps,
        collect_free_draw_tries: a.collect_free_draw_tries,
    };
    let rec = Recorder::open("silrrt-wsil", a.rerun.sink().as_ref())?;
    let mut watcher = Watcher {
        bar: training_bar(opts.iterations, "wsil"),
        recording: WsilRecording::new(&rec, opts.log_episode_every),
        losses: LossLog::open(&f.out, ["sampler_loss", "estimator_loss"]),
        log_error: None,
    };
    let report = wsil(&set, &f.model, &f.out, &opts, &mut watcher)?;
    watcher.bar.finish();
    if let Some(e) = watcher.log_error {
        return Err(e);
    }
    let curves = watcher.losses.finish(
        ["Sampler loss (weighted NLL)", "Estimator loss"],
        a.curves.figure_format,
    )?;
    eprintln!("loss curves in {}", curves.display());
    if let Some(p) = rec.finish()? {
        eprintln!("Rerun stream written to {}", p.display());
    }
    f.write_provenance(
        l.seed,
        &report.data_checksum_sha256,
        serde_json::json!({ "options": opts, "report": report }),
    )?;
    eprintln!(
        "WSIL: {} iterations in {:.1} s ({:.1} s per 1000); episodes RRT {}/{} SIL-RRT* {}/{} solved; mean weight {:.3}; wrote {}",
        report.iterations,
        report.wall_time_s,
        report.seconds_per_1000_iterations,
        report.episodes.rrt_solved,
        report.episodes.rrt,
        report.episodes.sil_solved,
        report.episodes.sil,
        report.mean_weight,
        f.out.display()
    );
    Ok(())
}

/// Follows the run on a progress bar, in the Rerun recording and in the
/// loss log.
struct Watcher<'a> {
    bar: indicatif::ProgressBar,
    recording: WsilRecording<'a>,
    losses: LossLog,
    log_error: Option<anyhow::Error>,
}

impl WsilWatcher for Watcher<'_> {
    fn wants_episode(&self, iteration: usize) -> bool {
        self.recording.wants_episode(iteration)
    }

    fn tick(&mut self, t: WsilTick) {
        if let Err(e) = self
            .losses
            .push(t.iteration, [t.sampler_loss, t.estimator_loss])
        {
            self.log_error.get_or_insert(e);
        }
        self.bar.set_position(t.iteration as u64);
        self.bar.set_message(format!(
            "sampler {:.3}  estimator {:.3}",
            t.sampler_loss, t.estimator_loss
        ));
        self.recording.log(WsilFrame {
            iteration: t.iteration,
            epsilon: t.epsilon,
            k: t.k,
            sampler_loss: t.sampler_loss,
            estimator_loss: t.estimator_loss,
            batch_weights: &t.batch_weights,
            buffer_len: t.buffer_len,
            batch_costs: &t.batch_costs,
            episode: t.episode.as_ref().map(|ep| EpisodeFrame {
                scene: &ep.scene,
                outcome: &ep.outcome,
                weight: ep.weight,
            }),
        });
    }
}

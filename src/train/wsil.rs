//! Weighted self-imitation learning (the paper's Algorithm 1, PROTOCOL §5):
//! fine-tunes a pretrained sampler on the paths it finds itself, each path
//! weighted by how much shorter it is than the estimator predicts.
//!
//! Each iteration collects one episode on a random train scenario (plain RRT
//! with probability ε, else SIL-RRT* with the current sampler), adds a
//! solution to the FIFO buffer, then takes one step on each network from a
//! batch drawn from the buffer. Rerun gets the losses, ε, K, the weights, the
//! buffer's C_real against C_est, and every Nth episode in full.

use super::buffer::{BufferedPath, PathSource};
use super::data::{SamplerBatch, TrainingData};
use super::{TrainError, cloud_tensor, index_tensor, io_err, scalar};
use crate::bench::{BenchPlanner, protocol_cap};
use crate::config::Config;
use crate::generate::ProblemSet;
use crate::model::learned_sampler::plan_sil_rrt_star;
use crate::model::sampler_net::{gaussian_entropy, gaussian_nll};
use crate::model::{BackendKind, Features, Models};
use crate::planner::replay::SearchSnapshot;
use crate::planner::{PlanSettings, PlannerKind, plan_uniform};
use crate::record::{Recorder, search};
use crate::scene::Scene;
use burn::module::Module;
use burn::optim::{AdamConfig, GradientsParams};
use burn::tensor::{Device, Tensor, TensorData};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use std::collections::VecDeque;
use std::path::Path;
use std::time::Instant;

/// WSIL's options; defaults from PROTOCOL §5.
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
    /// leaves it too far off to tell good paths from bad (see the README).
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
    /// see [`super::data::subdivide_path`] and [`DEFAULT_WAYPOINT_SPACING`].
    #[serde(default)]
    pub waypoint_spacing: Option<f64>,
    /// Show each batch's clouds and paths under a random symmetry of the
    /// workspace (see [`super::augment::Symmetry`]); runs saved before this
    /// option read as false.
    #[serde(default)]
    pub augment_symmetry: bool,
    /// Extension steps of the SIL-RRT\* that collects episodes (see
    /// [`crate::planner::PlanSettings::extend_steps`]). One, the classic
    /// extension, by default, and what runs saved before this option used;
    /// see [`DEFAULT_COLLECT_EXTEND_STEPS`].
    #[serde(default = "default_collect_extend_steps")]
    pub collect_extend_steps: usize,
}

/// The default [`WsilOptions::collect_extend_steps`]: one step, although
/// SIL-RRT\* plans with [`crate::planner::bidir::SIL_EXTEND_STEPS`].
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
            uniform_mix: crate::model::learned_sampler::DEFAULT_UNIFORM_MIX,
            collect_anytime: true,
            estimator_on_rrt_paths: false,
            checkpoint_every: 250,
            log_episode_every: 50,
            backend: BackendKind::Cpu,
            waypoint_spacing: Some(DEFAULT_WAYPOINT_SPACING),
            augment_symmetry: false,
            collect_extend_steps: DEFAULT_COLLECT_EXTEND_STEPS,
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

/// The weight of a path: `1 / (1 + exp(C_real − C_est − K))`; near 1 for
/// paths shorter than predicted, near 0 for much longer ones.
pub fn weight(c_real: f64, c_est: f64, k: f64) -> f64 {
    1.0 / (1.0 + (c_real - c_est - k).exp())
}

/// Per query, 1 where the estimator learns from its path and 0 where not:
/// plain-RRT episodes are left out unless `include_rrt`.
pub fn estimator_mask(sources: &[PathSource], include_rrt: bool) -> Vec<f32> {
    sources
        .iter()
        .map(|&s| (include_rrt || s != PathSource::Rrt) as u8 as f32)
        .collect()
}

/// The estimator loss `½(C_real − C_est)²`, averaged over the queries whose
/// mask is 1 (zero, with no gradient, when none is).
pub fn masked_half_mse(
    c_real: Tensor<1>,
    c_est: Tensor<1>,
    mask: &[f32],
    device: &Device,
) -> Tensor<1> {
    let n = mask.len();
    let kept = mask.iter().sum::<f32>().max(1.0);
    let m = Tensor::<1>::from_data(TensorData::new(mask.to_vec(), [n]), device);
    ((c_real - c_est).powf_scalar(2.0) * m)
        .sum()
        .mul_scalar(0.5 / kept as f64)
}

/// The WSIL sampler loss: `mean(w · NLL) − λ · mean(H)`. `nll`, `entropy` and
/// `w` are per query, shape `[B]`.
pub fn sampler_loss(nll: Tensor<1>, entropy: Tensor<1>, w: Tensor<1>, lambda: f64) -> Tensor<1> {
    (nll * w).mean() - entropy.mean().mul_scalar(lambda)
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

/// The checkpoint's bookkeeping (`checkpoint/state.json`); the buffer goes
/// in `checkpoint/buffer.json`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct WsilState {
    iteration: usize,
    rng_word_pos: String,
    options: WsilOptions,
    data_checksum: String,
    base_model: String,
    elapsed_s: f64,
    episodes: EpisodeCounts,
}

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

/// A training scenario: workspace (cloud index), start, goal.
#[derive(Clone, Copy, Debug)]
struct Scenario {
    ws: usize,
    start: Config,
    goal: Config,
}

/// One collected episode, as a watcher sees it.
#[derive(Clone, Debug)]
pub struct EpisodeTick {
    /// The scene planned on.
    pub scene: Scene,
    /// What the collecting planner returned (with its event log).
    pub outcome: crate::planner::PlanOutcome,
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
    /// The episode collected in this iteration.
    pub episode: Option<EpisodeTick>,
}

/// A watcher of a WSIL run (the workbench's WSIL view).
pub type Observer<'a> = &'a mut dyn FnMut(WsilTick);

/// The options of the checkpoint in `out/checkpoint`, if there is a
/// complete one: what `wsil` resumes when called with them.
pub fn checkpoint_options(out: &Path) -> Option<WsilOptions> {
    let text = std::fs::read_to_string(out.join("checkpoint/state.json")).ok()?;
    serde_json::from_str::<WsilState>(&text)
        .ok()
        .map(|s| s.options)
}

/// Runs WSIL from the model in `base`, writing the tuned model to `out`;
/// resumes from `out/checkpoint` when it holds a compatible run.
pub fn wsil(
    set: &ProblemSet,
    base: &Path,
    out: &Path,
    opts: &WsilOptions,
    rec: &Recorder,
    progress: super::Progress<'_>,
) -> Result<WsilReport, TrainError> {
    wsil_observed(set, base, out, opts, rec, progress, None)
}

/// [`wsil`], telling `observer` about every iteration and its episode.
pub fn wsil_observed(
    set: &ProblemSet,
    base: &Path,
    out: &Path,
    opts: &WsilOptions,
    rec: &Recorder,
    progress: super::Progress<'_>,
    mut observer: Option<Observer<'_>>,
) -> Result<WsilReport, TrainError> {
    let mut data = TrainingData::load_with_capacity(set, Some(opts.buffer))?;
    data.waypoint_spacing = opts.waypoint_spacing;
    data.augment = opts.augment_symmetry;
    // Scenarios: the demonstrations' start/goal pairs (before any eviction).
    let scenarios: Vec<Scenario> = data
        .buffer
        .iter()
        .map(|e| Scenario {
            ws: e.workspace,
            start: e.path[0],
            goal: e.path[e.path.len() - 1],
        })
        .collect();
    let checksum = crate::io::dir_checksum(&set.dir).map_err(io_err(&set.dir))?;
    let plain = opts.backend.device();
    plain.seed(opts.seed);
    let device = plain.clone().autodiff();
    let loaded = Models::load(base, &device)?;
    let meta = loaded.meta.clone();
    if meta.env != data.env {
        return Err(TrainError::ModelEnv {
            path: base.display().to_string(),
            model: meta.env.name(),
            data: data.env.name(),
        });
    }
    let mut models = loaded;
    let mut sampler_opt = AdamConfig::new().init();
    let mut estimator_opt = AdamConfig::new().init();
    let mut rng = ChaCha8Rng::seed_from_u64(opts.seed);
    let ckpt = out.join("checkpoint");
    let mut start = 0;
    let mut elapsed_before = 0.0;
    let mut resumed = false;
    let mut counts = EpisodeCounts::default();
    if let Ok(text) = std::fs::read_to_string(ckpt.join("state.json"))
        && let Ok(state) = serde_json::from_str::<WsilState>(&text)
        && state.options == *opts
        && state.data_checksum == checksum
        && state.base_model == base.display().to_string()
    {
        let buffer_path = ckpt.join("buffer.json");
        data.buffer = crate::generate::set::read_json(&buffer_path)?;
        (models, sampler_opt, estimator_opt) =
            super::load_networks(&ckpt, models, sampler_opt, estimator_opt)?;
        if let Ok(pos) = state.rng_word_pos.parse::<u128>() {
            rng.set_word_pos(pos);
        }
        start = state.iteration;
        elapsed_before = state.elapsed_s;
        counts = state.episodes;
        resumed = true;
    }
    let robot = data.env.robot();
    let pd = meta.sampler.point_dim;
    let td = meta.sampler.token_dim;
    let t = meta.sampler.context_nodes + 1;
    let out_dim = meta.sampler.out_dim;
    let started = Instant::now();
    let mut recent = super::LossWindow::default();
    let mut cost_pairs: VecDeque<(f32, f32)> = VecDeque::new();
    let mut scene_cache: Option<(usize, Scene)> = None;
    for it in start..opts.iterations {
        let eps = epsilon(opts, it);
        let k = k_at(opts, it);
        rec.set_step("iteration", it as u64);

        // 1. Collect one episode.
        let sc = scenarios
            [((rng.random::<f64>() * scenarios.len() as f64) as usize).min(scenarios.len() - 1)];
        let use_rrt = rng.random::<f64>() <= eps;
        let seed = rng.random::<u64>();
        let scene = scenario_scene(set, &data, &mut scene_cache, &sc)?;
        let log_episode = rec.is_enabled() && it % opts.log_episode_every.max(1) == 0;
        let episode = scene.as_ref().map(|scene| {
            let settings = PlanSettings {
                max_samples: protocol_cap(
                    &robot,
                    if use_rrt {
                        BenchPlanner::Uniform(PlannerKind::Rrt)
                    } else {
                        BenchPlanner::SilRrtStar
                    },
                ),
                anytime: opts.collect_anytime && !use_rrt,
                extend_steps: Some(opts.collect_extend_steps),
                seed,
                record_events: log_episode || observer.is_some(),
                ..Default::default()
            };
            if use_rrt {
                plan_uniform(scene, PlannerKind::Rrt, &settings)
            } else {
                let net = models.sampler.valid();
                plan_sil_rrt_star(
                    scene,
                    &net,
                    meta.sampler.context_nodes,
                    &plain,
                    opts.uniform_mix,
                    &settings,
                )
                .0
            }
        });
        if let Some(ep) = &episode {
            if use_rrt {
                counts.rrt += 1;
                counts.rrt_solved += ep.solved as usize;
            } else {
                counts.sil += 1;
                counts.sil_solved += ep.solved as usize;
            }
            if let Some(cost) = ep.cost {
                data.buffer.push(BufferedPath {
                    workspace: sc.ws,
                    path: ep.path.clone(),
                    cost,
                    source: if use_rrt {
                        PathSource::Rrt
                    } else {
                        PathSource::SilRrtStar
                    },
                });
            }
        }

        // 2. One batch from the buffer; the estimator's prediction for each
        //    query's whole path gives its weight.
        let b: SamplerBatch =
            data.sampler_batch(&mut rng, opts.batch, opts.clouds_per_batch, t - 1);
        let n = b.cloud_index.len();
        let clouds = cloud_tensor(&b.clouds, b.cloud_count, pd, &device);
        let idx = index_tensor(&b.cloud_index, &device);
        let e_lat = models
            .estimator
            .encode(clouds.clone())
            .select(0, idx.clone());
        let ends = Tensor::<3>::from_data(TensorData::new(b.ends.clone(), [n, 2, td]), &device);
        let c_real = Tensor::<1>::from_data(TensorData::new(b.cost.clone(), [n]), &device);
        let c_est = models.estimator.predict(e_lat, ends);
        let c_est_values: Vec<f32> = c_est
            .clone()
            .detach()
            .into_data()
            .try_to_vec()
            .unwrap_or_default();
        let w: Vec<f32> = b
            .cost
            .iter()
            .zip(&c_est_values)
            .map(|(&r, &e)| weight(r as f64, e as f64, k) as f32)
            .collect();
        let mask = estimator_mask(&b.source, opts.estimator_on_rrt_paths);
        let mse = masked_half_mse(c_real, c_est, &mask, &device);
        let mse_value = scalar(&mse);
        let grads = GradientsParams::from_grads(mse.backward(), &models.estimator);
        models.estimator = estimator_opt.step(opts.learning_rate, models.estimator, grads);

        let s_lat = models.sampler.encode(clouds).select(0, idx);
        let tokens = Tensor::<3>::from_data(TensorData::new(b.tokens, [n, t, td]), &device);
        let readout = Tensor::<3>::from_data(TensorData::new(b.readout, [n, t, 1]), &device);
        let target = Tensor::<2>::from_data(TensorData::new(b.target, [n, out_dim]), &device);
        let (mean, log_std) = models.sampler.decode(s_lat, tokens, readout);
        let nll = gaussian_nll(mean, log_std.clone(), target);
        let entropy = gaussian_entropy(log_std);
        let w_t = Tensor::<1>::from_data(TensorData::new(w.clone(), [n]), &device);
        let loss = sampler_loss(nll, entropy, w_t, opts.entropy_weight);
        let loss_value = scalar(&loss);
        let grads = GradientsParams::from_grads(loss.backward(), &models.sampler);
        models.sampler = sampler_opt.step(opts.learning_rate, models.sampler, grads);

        // 3. Report.
        let mean_w = w.iter().map(|&x| x as f64).sum::<f64>() / w.len().max(1) as f64;
        recent.push([loss_value, mse_value, mean_w]);
        for (r, e) in b.cost.iter().zip(&c_est_values) {
            cost_pairs.push_back((*e, *r));
        }
        while cost_pairs.len() > 1000 {
            cost_pairs.pop_front();
        }
        if rec.is_enabled() {
            log_iteration(
                rec,
                it,
                [loss_value, mse_value, mean_w],
                eps,
                k,
                &w,
                &cost_pairs,
                &data,
            );
            if let (true, Some(ep), Some(scene)) = (log_episode, &episode, &scene) {
                log_episode_in_full(rec, scene, ep, &models, &meta, &data, &sc, k, &device);
            }
        }
        if let Some(watch) = observer.as_mut() {
            let episode = match (episode, scene) {
                (Some(outcome), Some(scene)) => {
                    let episode_weight = outcome.cost.map(|cost| {
                        weight(cost, estimated_cost(&models, &meta, &data, &sc, &device), k)
                    });
                    Some(EpisodeTick {
                        scene,
                        outcome,
                        by_rrt: use_rrt,
                        weight: episode_weight,
                    })
                }
                _ => None,
            };
            watch(WsilTick {
                iteration: it + 1,
                iterations: opts.iterations,
                epsilon: eps,
                k,
                sampler_loss: loss_value,
                estimator_loss: mse_value,
                batch_weights: w.clone(),
                buffer_len: data.buffer.len(),
                episode,
            });
        }
        progress(it + 1, loss_value, mse_value);
        let done = it + 1;
        if done % opts.checkpoint_every.max(1) == 0 && done < opts.iterations {
            let state = WsilState {
                iteration: done,
                rng_word_pos: rng.get_word_pos().to_string(),
                options: opts.clone(),
                data_checksum: checksum.clone(),
                base_model: base.display().to_string(),
                elapsed_s: elapsed_before + started.elapsed().as_secs_f64(),
                episodes: counts,
            };
            save_wsil_checkpoint(&ckpt, &models, &sampler_opt, &estimator_opt, &data, &state)?;
        }
    }
    let wall = elapsed_before + started.elapsed().as_secs_f64();
    let mut tuned = models;
    tuned.dir = out.to_path_buf();
    tuned.save(out)?;
    let _ = std::fs::remove_dir_all(&ckpt);
    Ok(WsilReport {
        iterations: opts.iterations,
        sampler_loss: recent.mean(0),
        estimator_loss: recent.mean(1),
        mean_weight: recent.mean(2),
        episodes: counts,
        wall_time_s: wall,
        seconds_per_1000_iterations: wall / opts.iterations.max(1) as f64 * 1000.0,
        resumed,
        data_checksum_sha256: checksum,
    })
}

/// The scene of a scenario: the workspace's obstacles (from its first scene
/// file, cached while the workspace repeats) with the scenario's start and
/// goal. `None` when the set's files no longer give a valid scene.
fn scenario_scene(
    set: &ProblemSet,
    data: &TrainingData,
    cache: &mut Option<(usize, Scene)>,
    sc: &Scenario,
) -> Result<Option<Scene>, TrainError> {
    let ws = data.set_workspace(sc.ws);
    if cache.as_ref().is_none_or(|(w, _)| *w != ws) {
        *cache = Some((ws, set.scene(ws, 0)?));
    }
    let Some((_, base)) = cache.as_ref() else {
        return Ok(None);
    };
    Ok(base.with_endpoints(sc.start, sc.goal).ok())
}

#[allow(clippy::too_many_arguments)]
fn log_iteration(
    rec: &Recorder,
    it: usize,
    [loss, mse, mean_w]: [f64; 3],
    eps: f64,
    k: f64,
    w: &[f32],
    cost_pairs: &VecDeque<(f32, f32)>,
    data: &TrainingData,
) {
    use entities as e;
    rec.scalar(&format!("{}/sampler", e::LOSS), loss);
    rec.scalar(&format!("{}/estimator", e::LOSS), mse);
    rec.scalar(e::EPSILON, eps);
    rec.scalar(e::K, k);
    rec.scalar(e::BUFFER_LEN, data.buffer.len() as f64);
    rec.scalar(e::MEAN_WEIGHT, mean_w);
    let mut bins = [0f64; 10];
    for &x in w {
        bins[((x.clamp(0.0, 1.0) * 10.0) as usize).min(9)] += 1.0;
    }
    rec.log(e::WEIGHTS, &rerun::BarChart::new(bins.to_vec()));
    if it.is_multiple_of(25) {
        let pts: Vec<[f32; 2]> = cost_pairs.iter().map(|&(est, real)| [est, real]).collect();
        rec.log(e::COSTS, &rerun::Points2D::new(pts).with_radii([0.15]));
    }
}

#[allow(clippy::too_many_arguments)]
fn log_episode_in_full(
    rec: &Recorder,
    scene: &Scene,
    ep: &crate::planner::PlanOutcome,
    models: &Models,
    meta: &crate::model::ModelMeta,
    data: &TrainingData,
    sc: &Scenario,
    k: f64,
    device: &Device,
) {
    let base = entities::EPISODE;
    search::log_scene(rec, &format!("{base}/scene"), scene, false);
    let snap = SearchSnapshot::after_all(scene.start, scene.goal, &ep.events);
    search::log_snapshot(rec, &format!("{base}/search"), scene, &snap);
    search::log_path(rec, &format!("{base}/search"), scene, &ep.path);
    if let Some(cost) = ep.cost {
        // The episode's own weight under the current estimator.
        let est = estimated_cost(models, meta, data, sc, device);
        rec.scalar(&format!("{base}/weight"), weight(cost, est, k));
        rec.scalar(&format!("{base}/cost"), cost);
    }
}

/// The estimator's path-length prediction for a scenario.
fn estimated_cost(
    models: &Models,
    meta: &crate::model::ModelMeta,
    data: &TrainingData,
    sc: &Scenario,
    device: &Device,
) -> f64 {
    let f: Features = data.features;
    let mut ends = Vec::new();
    f.push_token(&sc.start, &mut ends);
    f.push_token(&sc.goal, &mut ends);
    let td = meta.sampler.token_dim;
    let cloud = data.cloud(sc.ws);
    let lat = models
        .estimator
        .encode(cloud_tensor(cloud, 1, meta.sampler.point_dim, device));
    let ends = Tensor::<3>::from_data(TensorData::new(ends, [1, 2, td]), device);
    scalar(&models.estimator.predict(lat, ends).detach())
}

fn save_wsil_checkpoint(
    dir: &Path,
    models: &Models,
    sampler_opt: &burn::optim::ModuleOptimizer,
    estimator_opt: &burn::optim::ModuleOptimizer,
    data: &TrainingData,
    state: &WsilState,
) -> Result<(), TrainError> {
    super::save_networks(dir, models, sampler_opt, estimator_opt)?;
    let p = dir.join("buffer.json");
    crate::io::write_json_atomic(&p, &data.buffer).map_err(io_err(&p))?;
    // The state goes last: it is what marks the checkpoint complete.
    let p = dir.join("state.json");
    crate::io::write_json_atomic(&p, state).map_err(io_err(&p))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weight_follows_the_formula() {
        assert!((weight(10.0, 10.0, 0.0) - 0.5).abs() < 1e-12);
        // Shorter than predicted: weight above one half; longer: below.
        assert!(weight(8.0, 10.0, 0.0) > 0.88 && weight(8.0, 10.0, 0.0) < 0.881);
        assert!((weight(12.0, 10.0, 0.0) - 1.0 / (1.0 + 2f64.exp())).abs() < 1e-12);
        // A large K lets nearly everything in.
        assert!(weight(15.0, 10.0, 8.0) > 0.95);
    }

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
    fn loss_weights_the_nll_and_rewards_entropy() {
        let d = Device::flex();
        let t = |v: Vec<f32>| Tensor::<1>::from_data(TensorData::new(v, [2]), &d);
        // mean(w·nll) − λ·mean(H) = mean(0.5·2, 1·4) − 0.1·mean(1, 3) = 2.5 − 0.2.
        let l = sampler_loss(t(vec![2.0, 4.0]), t(vec![1.0, 3.0]), t(vec![0.5, 1.0]), 0.1);
        assert!((scalar(&l) - 2.3).abs() < 1e-6);
        // More entropy, lower loss: the term rewards exploration.
        let l2 = sampler_loss(t(vec![2.0, 4.0]), t(vec![2.0, 4.0]), t(vec![0.5, 1.0]), 0.1);
        assert!(scalar(&l2) < scalar(&l));
        // Zero weight removes a query's NLL.
        let l3 = sampler_loss(
            t(vec![2.0, 400.0]),
            t(vec![0.0, 0.0]),
            t(vec![1.0, 0.0]),
            0.1,
        );
        assert!((scalar(&l3) - 1.0).abs() < 1e-6);
    }

    #[test]
    fn the_estimator_leaves_out_rrt_episodes_unless_asked() {
        let sources = [PathSource::Demo, PathSource::Rrt, PathSource::SilRrtStar];
        assert_eq!(estimator_mask(&sources, false), vec![1.0, 0.0, 1.0]);
        assert_eq!(estimator_mask(&sources, true), vec![1.0, 1.0, 1.0]);
        let d = Device::flex();
        let t = |v: Vec<f32>| Tensor::<1>::from_data(TensorData::new(v, [3]), &d);
        // ½ · mean over kept queries of (real − est)²: (½·4 + ½·16) / 2 = 5;
        // the RRT query's error (100²) is not in it.
        let l = masked_half_mse(
            t(vec![12.0, 110.0, 6.0]),
            t(vec![10.0, 10.0, 10.0]),
            &[1.0, 0.0, 1.0],
            &d,
        );
        assert!((scalar(&l) - 5.0).abs() < 1e-5);
        // Nothing kept: zero, not NaN.
        let none = masked_half_mse(t(vec![1.0; 3]), t(vec![0.0; 3]), &[0.0; 3], &d);
        assert_eq!(scalar(&none), 0.0);
    }

    #[test]
    fn old_checkpoints_read_as_demonstrations_and_estimator_default() {
        let p: BufferedPath =
            serde_json::from_str(r#"{"workspace": 0, "path": [[0, 0], [1, 1]], "cost": 1.4}"#)
                .unwrap();
        assert_eq!(p.source, PathSource::Demo);
        let mut o = serde_json::to_value(WsilOptions::default()).unwrap();
        o.as_object_mut().unwrap().remove("estimator_on_rrt_paths");
        let o: WsilOptions = serde_json::from_value(o).unwrap();
        assert!(!o.estimator_on_rrt_paths);
    }
}

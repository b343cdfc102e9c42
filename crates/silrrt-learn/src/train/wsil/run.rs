//! One WSIL run as a value: [`WsilRun::start`] loads the data and the base
//! model and resumes a checkpoint; each [`WsilRun::iteration`] collects an
//! episode, takes a step, reports to the watcher and checkpoints when due;
//! [`WsilRun::finish`] writes the tuned model.

use super::loss::{estimator_mask, masked_half_mse, sampler_loss, weight};
use super::options::{WsilOptions, epsilon, k_at};
use super::watch::{EpisodeCounts, EpisodeTick, WsilReport, WsilTick, WsilWatcher};
use crate::checkpoint::{Checkpoint, RunState};
use crate::model::DecoderInput;
use crate::model::learned_sampler::{DrawOptions, plan_sil_rrt_star};
use crate::model::probe::Workload;
use crate::model::{Features, ModelMeta, Models};
use crate::registry::PlannerKind;
use crate::train::buffer::{BufferedPath, PathSource};
use crate::train::data::{SamplerBatch, TrainingData};
use crate::train::{LossWindow, TrainError, cloud_tensor, index_tensor, io_err, scalar};
use burn::module::Module;
use burn::optim::{AdamConfig, GradientsParams, ModuleOptimizer};
use burn::tensor::{Device, Tensor, TensorData};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use silrrt_core::config::Config;
use silrrt_core::generate::ProblemSet;
use silrrt_core::planner::{PlanOutcome, PlanSettings, plan_uniform, single};
use silrrt_core::scene::Scene;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// What WSIL keeps in its checkpoint besides the common [`RunState`]
/// fields; the buffer goes in `checkpoint/buffer.json`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct WsilProgress {
    base_model: String,
    episodes: EpisodeCounts,
}

type WsilState = RunState<WsilOptions, WsilProgress>;

/// A training scenario: workspace (cloud index), start, goal.
#[derive(Clone, Copy, Debug)]
struct Scenario {
    ws: usize,
    start: Config,
    goal: Config,
}

/// One collected episode.
struct Episode {
    scenario: Scenario,
    by_rrt: bool,
    /// The scene and the planner's outcome; `None` when the set's files no
    /// longer give a valid scene for the scenario.
    planned: Option<(Scene, PlanOutcome)>,
}

/// What one step on both networks gave.
struct Step {
    sampler_loss: f64,
    estimator_loss: f64,
    weights: Vec<f32>,
    costs: Vec<(f32, f32)>,
}

/// The options of the checkpoint in `out/checkpoint`, if there is a
/// complete one: what `wsil` resumes when called with them.
pub fn checkpoint_options(out: &Path) -> Option<WsilOptions> {
    Checkpoint::of_run(out)
        .state::<WsilState>()
        .map(|s| s.options)
}

/// A WSIL run in progress.
pub struct WsilRun<'a> {
    set: &'a ProblemSet,
    base: PathBuf,
    out: PathBuf,
    opts: WsilOptions,
    data: TrainingData,
    scenarios: Vec<Scenario>,
    checksum: String,
    /// The device without autodiff (collection), and with it (training).
    plain: Device,
    device: Device,
    models: Models,
    meta: ModelMeta,
    sampler_opt: ModuleOptimizer,
    estimator_opt: ModuleOptimizer,
    rng: ChaCha8Rng,
    ckpt: Checkpoint,
    next: usize,
    elapsed_before: f64,
    resumed: bool,
    counts: EpisodeCounts,
    recent: LossWindow,
    scene_cache: Option<(usize, Scene)>,
    started: Instant,
}

impl<'a> WsilRun<'a> {
    /// Loads the data and the base model, and resumes `out/checkpoint` when
    /// it holds a run with the same options, data and base model.
    pub fn start(
        set: &'a ProblemSet,
        base: &Path,
        out: &Path,
        opts: &WsilOptions,
    ) -> Result<WsilRun<'a>, TrainError> {
        let mut data = TrainingData::load_with_capacity(set, Some(opts.buffer))?;
        data.waypoint_spacing = opts.waypoint_spacing;
        data.augment = opts.augment_symmetry;
        // Scenarios: the demonstrations' start/goal pairs (before any eviction).
        let scenarios = data
            .buffer
            .iter()
            .map(|e| Scenario {
                ws: e.workspace,
                start: e.path[0],
                goal: e.path[e.path.len() - 1],
            })
            .collect();
        let checksum = silrrt_core::io::dir_checksum(&set.dir).map_err(io_err(&set.dir))?;
        let plain = opts.backend.device_for(Workload::Training);
        plain.seed(opts.seed);
        let device = plain.clone().autodiff();
        let models = Models::load(base, &device)?;
        let meta = models.meta.clone();
        if meta.env != data.env {
            return Err(TrainError::ModelEnv {
                path: base.display().to_string(),
                model: meta.env.name(),
                data: data.env.name(),
            });
        }
        let mut run = WsilRun {
            set,
            base: base.to_path_buf(),
            out: out.to_path_buf(),
            opts: opts.clone(),
            data,
            scenarios,
            checksum,
            plain,
            device,
            models,
            meta,
            sampler_opt: AdamConfig::new().init(),
            estimator_opt: AdamConfig::new().init(),
            rng: ChaCha8Rng::seed_from_u64(opts.seed),
            ckpt: Checkpoint::of_run(out),
            next: 0,
            elapsed_before: 0.0,
            resumed: false,
            counts: EpisodeCounts::default(),
            recent: LossWindow::default(),
            scene_cache: None,
            started: Instant::now(),
        };
        run.resume()?;
        Ok(run)
    }

    /// Continues from the checkpoint, if it is this run's.
    fn resume(&mut self) -> Result<(), TrainError> {
        let Some(state) = self.ckpt.state::<WsilState>() else {
            return Ok(());
        };
        if state.options != self.opts
            || state.data_checksum != self.checksum
            || state.extra.base_model != self.base.display().to_string()
        {
            return Ok(());
        }
        self.data.buffer = self.ckpt.load_json("buffer")?;
        (self.sampler_opt, self.estimator_opt) = crate::train::load_networks(
            &self.ckpt,
            &mut self.models,
            self.sampler_opt.clone(),
            self.estimator_opt.clone(),
        )?;
        state.restore_rng(&mut self.rng);
        self.next = state.iteration;
        self.elapsed_before = state.elapsed_s;
        self.counts = state.extra.episodes;
        self.resumed = true;
        Ok(())
    }

    /// Whether every iteration is done.
    pub fn is_done(&self) -> bool {
        self.next >= self.opts.iterations
    }

    /// Runs the next iteration: collect, step, report, checkpoint.
    pub fn iteration(&mut self, watcher: &mut dyn WsilWatcher) -> Result<(), TrainError> {
        let it = self.next;
        let keep_episode = watcher.wants_episode(it);
        let (eps, k) = (epsilon(&self.opts, it), k_at(&self.opts, it));
        let episode = self.collect(eps, keep_episode)?;
        let step = self.step(k);
        self.report(it, [eps, k], step, episode, keep_episode, watcher);
        self.next = it + 1;
        if self.next.is_multiple_of(self.opts.checkpoint_every.max(1)) && !self.is_done() {
            self.checkpoint()?;
        }
        Ok(())
    }

    /// Collects one episode on a random scenario (plain RRT with
    /// probability `eps`) and buffers its path.
    fn collect(&mut self, eps: f64, record_events: bool) -> Result<Episode, TrainError> {
        let n = self.scenarios.len();
        let sc = self.scenarios[((self.rng.random::<f64>() * n as f64) as usize).min(n - 1)];
        let by_rrt = self.rng.random::<f64>() <= eps;
        let seed = self.rng.random::<u64>();
        let scene = self.scenario_scene(&sc)?;
        let planned = scene.map(|scene| {
            let kind = if by_rrt {
                PlannerKind::Rrt
            } else {
                PlannerKind::SilRrtStar
            };
            let settings = PlanSettings {
                max_samples: kind.protocol_cap(&scene.robot),
                anytime: self.opts.collect_anytime && !by_rrt,
                extend_steps: Some(self.opts.collect_extend_steps),
                seed,
                record_events,
                ..Default::default()
            };
            let outcome = if by_rrt {
                plan_uniform(&scene, &single::Rrt, &settings)
            } else {
                let net = self.models.sampler.valid();
                plan_sil_rrt_star(
                    &scene,
                    &net,
                    self.meta.sampler.context_nodes,
                    &self.plain,
                    // The paper's decoding: one call per changed input.
                    DrawOptions {
                        free_draw_tries: self.opts.collect_free_draw_tries,
                        mixture_draws: 1,
                        ..DrawOptions::with_uniform_mix(self.opts.uniform_mix)
                    },
                    &settings,
                    // The weights change after every episode: no latents
                    // to share between episodes.
                    None,
                )
                .0
            };
            (scene, outcome)
        });
        if let Some((_, ep)) = &planned {
            if by_rrt {
                self.counts.rrt += 1;
                self.counts.rrt_solved += ep.solved as usize;
            } else {
                self.counts.sil += 1;
                self.counts.sil_solved += ep.solved as usize;
            }
            if let Some(cost) = ep.cost {
                self.data.buffer.push(BufferedPath {
                    workspace: sc.ws,
                    path: ep.path.clone(),
                    cost,
                    source: if by_rrt {
                        PathSource::Rrt
                    } else {
                        PathSource::SilRrtStar
                    },
                });
            }
        }
        Ok(Episode {
            scenario: sc,
            by_rrt,
            planned,
        })
    }

    /// One batch from the buffer, one step on each network. The estimator's
    /// prediction for each query's whole path gives its weight.
    fn step(&mut self, k: f64) -> Step {
        let (opts, device) = (&self.opts, &self.device);
        let (pd, td) = (self.meta.sampler.point_dim, self.meta.sampler.token_dim);
        let t = self.meta.sampler.context_nodes + 1;
        let out_dim = self.meta.sampler.out_dim;
        let k_local = self.meta.sampler.local_points;
        let b: SamplerBatch = self.data.sampler_batch(
            &mut self.rng,
            opts.batch,
            opts.clouds_per_batch,
            t - 1,
            k_local,
        );
        let n = b.cloud_index.len();
        let clouds = cloud_tensor(&b.clouds, b.cloud_count, pd, device);
        let idx = index_tensor(&b.cloud_index, device);
        let models = &mut self.models;
        let e_lat = models
            .estimator
            .encode(clouds.clone())
            .select(0, idx.clone());
        let ends = Tensor::<3>::from_data(TensorData::new(b.ends.clone(), [n, 2, td]), device);
        let c_real = Tensor::<1>::from_data(TensorData::new(b.cost.clone(), [n]), device);
        let c_est = models.estimator.predict(e_lat, ends);
        let c_est_values: Vec<f32> = c_est
            .clone()
            .detach()
            .into_data()
            .try_to_vec()
            .unwrap_or_default();
        let weights: Vec<f32> = b
            .cost
            .iter()
            .zip(&c_est_values)
            .map(|(&r, &e)| weight(r as f64, e as f64, k) as f32)
            .collect();
        let mask = estimator_mask(&b.source, opts.estimator_on_rrt_paths);
        let mse = masked_half_mse(c_real, c_est, &mask, device);
        let estimator_loss = scalar(&mse);
        let grads = GradientsParams::from_grads(mse.backward(), &models.estimator);
        models.estimator =
            self.estimator_opt
                .step(opts.learning_rate, models.estimator.clone(), grads);

        let s_lat = models.sampler.encode(clouds).select(0, idx);
        let input =
            DecoderInput::from_rows(b.tokens, b.readout, b.local, n, t, td, k_local, pd, device);
        let target = Tensor::<2>::from_data(TensorData::new(b.target, [n, out_dim]), device);
        let out = models.sampler.decode(s_lat, input);
        let nll = out.nll(target);
        let entropy = out.entropy_bound();
        let w_t = Tensor::<1>::from_data(TensorData::new(weights.clone(), [n]), device);
        let loss = sampler_loss(nll, entropy, w_t, opts.entropy_weight);
        let sampler_loss = scalar(&loss);
        let grads = GradientsParams::from_grads(loss.backward(), &models.sampler);
        models.sampler = self
            .sampler_opt
            .step(opts.learning_rate, models.sampler.clone(), grads);
        let costs = c_est_values.iter().copied().zip(b.cost).collect();
        Step {
            sampler_loss,
            estimator_loss,
            weights,
            costs,
        }
    }

    /// Tells the watcher about iteration `it`, run with schedules ε and K.
    fn report(
        &mut self,
        it: usize,
        [eps, k]: [f64; 2],
        step: Step,
        episode: Episode,
        keep_episode: bool,
        watcher: &mut dyn WsilWatcher,
    ) {
        let mean_w =
            step.weights.iter().map(|&x| x as f64).sum::<f64>() / step.weights.len().max(1) as f64;
        self.recent
            .push([step.sampler_loss, step.estimator_loss, mean_w]);
        let tick_episode = match episode.planned {
            Some((scene, outcome)) if keep_episode => {
                let weight = outcome
                    .cost
                    .map(|cost| weight(cost, self.estimated_cost(&episode.scenario), k));
                Some(EpisodeTick {
                    scene,
                    outcome,
                    by_rrt: episode.by_rrt,
                    weight,
                })
            }
            _ => None,
        };
        watcher.tick(WsilTick {
            iteration: it + 1,
            iterations: self.opts.iterations,
            epsilon: eps,
            k,
            sampler_loss: step.sampler_loss,
            estimator_loss: step.estimator_loss,
            batch_weights: step.weights,
            buffer_len: self.data.buffer.len(),
            batch_costs: step.costs,
            episode: tick_episode,
        });
    }

    /// Writes the checkpoint: networks, Adam states, buffer, then the state.
    fn checkpoint(&self) -> Result<(), TrainError> {
        crate::train::save_networks(
            &self.ckpt,
            &self.models,
            &self.sampler_opt,
            &self.estimator_opt,
        )?;
        self.ckpt.save_json("buffer", &self.data.buffer)?;
        let state = WsilState::new(
            self.next,
            &self.rng,
            self.opts.clone(),
            self.checksum.clone(),
            self.elapsed_s(),
            WsilProgress {
                base_model: self.base.display().to_string(),
                episodes: self.counts,
            },
        );
        Ok(self.ckpt.commit(&state)?)
    }

    fn elapsed_s(&self) -> f64 {
        self.elapsed_before + self.started.elapsed().as_secs_f64()
    }

    /// Writes the tuned model to the output folder, removes the checkpoint
    /// and reports the run.
    pub fn finish(self) -> Result<WsilReport, TrainError> {
        let wall = self.elapsed_s();
        let mut tuned = self.models;
        tuned.dir = self.out.clone();
        tuned.save(&self.out)?;
        self.ckpt.remove();
        Ok(WsilReport {
            iterations: self.opts.iterations,
            sampler_loss: self.recent.mean(0),
            estimator_loss: self.recent.mean(1),
            mean_weight: self.recent.mean(2),
            episodes: self.counts,
            wall_time_s: wall,
            seconds_per_1000_iterations: wall / self.opts.iterations.max(1) as f64 * 1000.0,
            resumed: self.resumed,
            data_checksum_sha256: self.checksum,
        })
    }

    /// The scene of a scenario: the workspace's obstacles (from its first
    /// scene file, cached while the workspace repeats) with the scenario's
    /// start and goal. `None` when the set's files no longer give a valid
    /// scene.
    fn scenario_scene(&mut self, sc: &Scenario) -> Result<Option<Scene>, TrainError> {
        let ws = self.data.set_workspace(sc.ws);
        if self.scene_cache.as_ref().is_none_or(|(w, _)| *w != ws) {
            self.scene_cache = Some((ws, self.set.scene(ws, 0)?));
        }
        let Some((_, base)) = self.scene_cache.as_ref() else {
            return Ok(None);
        };
        Ok(base.with_endpoints(sc.start, sc.goal).ok())
    }

    /// The estimator's path-length prediction for a scenario.
    fn estimated_cost(&self, sc: &Scenario) -> f64 {
        let f: Features = self.data.features;
        let mut ends = Vec::new();
        f.push_token(&sc.start, &mut ends);
        f.push_token(&sc.goal, &mut ends);
        let td = self.meta.sampler.token_dim;
        let cloud = self.data.cloud(sc.ws);
        let device = &self.device;
        let lat = self.models.estimator.encode(cloud_tensor(
            cloud,
            1,
            self.meta.sampler.point_dim,
            device,
        ));
        let ends = Tensor::<3>::from_data(TensorData::new(ends, [1, 2, td]), device);
        scalar(&self.models.estimator.predict(lat, ends).detach())
    }
}

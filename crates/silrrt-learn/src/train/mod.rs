//! Supervised training of the sampler (NLL of the next demonstration
//! waypoint) and the estimator (½ squared cost error), in our own loop:
//! burn's `train` feature does not build here. Checkpoints let a killed run
//! resume where it stopped.

pub mod augment;
pub mod buffer;
pub mod dagger;
pub mod data;
pub mod mpnet;
pub mod wsil;

use crate::checkpoint::{Checkpoint, RunState};
use crate::model::probe::Workload;
use crate::model::store::ModelError;
use crate::model::{BackendKind, DecoderInput, ModelMeta, Models, SamplerConfig};
use burn::optim::{AdamConfig, GradientsParams};
use burn::tensor::{Device, Int, Tensor, TensorData};
use data::TrainingData;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use silrrt_core::generate::set::SetError;
use silrrt_core::generate::{Env, ProblemSet};
use std::path::Path;
use std::time::Instant;

/// Options of a training run (defaults from docs/protocol.md §5).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrainOptions {
    /// Iterations (one sampler and one estimator step each).
    pub iterations: usize,
    /// Seed of weights and batches.
    pub seed: u64,
    /// Batch size.
    pub batch: usize,
    /// Distinct workspaces per batch: each cloud is encoded once and shared
    /// by `batch / clouds` queries, which cuts encoder work by that factor.
    pub clouds_per_batch: usize,
    /// Adam learning rate.
    pub learning_rate: f64,
    /// Save a checkpoint every this many iterations.
    pub checkpoint_every: usize,
    /// The backend.
    pub backend: BackendKind,
    /// Subdivide the demonstrations so that their waypoints are at most
    /// this far apart before drawing transitions (`None`: as recorded);
    /// see [`data::subdivide_path`].
    #[serde(default)]
    pub waypoint_spacing: Option<f64>,
    /// Show each batch's clouds and paths under a random symmetry of the
    /// workspace (see [`augment::Symmetry`]); runs saved before this option
    /// read as false.
    #[serde(default)]
    pub augment_symmetry: bool,
    /// The sampler's architecture (burn's [`SamplerConfig`], as saved in
    /// `model.json`): `None` trains the paper's network for the data's
    /// robot ([`ModelMeta::for_env`]). A run that fine-tunes a model holds
    /// that model's, with its count of local points possibly changed.
    #[serde(default)]
    pub sampler: Option<SamplerConfig>,
    /// How often each loaded set (the first, then the others in their
    /// order) gives a batch's clouds, relative to the others (`None`: every
    /// workspace equally likely, so a large added set crowds out a small
    /// one); see [`data::TrainingData::set_weights`]. Older runs read as
    /// `None`.
    #[serde(default)]
    pub set_weights: Option<Vec<f64>>,
    /// The model the run starts from instead of fresh weights
    /// (fine-tuning: its architecture wins over the head options above);
    /// `None`, and older runs: fresh weights.
    #[serde(default)]
    pub init_model: Option<InitModel>,
}

/// A trained model folder a run starts from, named by its path and the
/// checksum of its files when the run began, so that the provenance says
/// which weights were fine-tuned and a resume does not mix two of them.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct InitModel {
    /// The model folder, as given.
    pub path: String,
    /// [`silrrt_core::io::dir_checksum`] of the folder.
    pub checksum_sha256: String,
}

impl InitModel {
    /// The model folder `dir`, with its checksum.
    pub fn of(dir: &Path) -> Result<InitModel, TrainError> {
        let checksum_sha256 = silrrt_core::io::dir_checksum(dir).map_err(io_err(dir))?;
        Ok(InitModel {
            path: dir.display().to_string(),
            checksum_sha256,
        })
    }
}

impl Default for TrainOptions {
    fn default() -> Self {
        TrainOptions {
            iterations: 5000,
            seed: 0,
            batch: 64,
            clouds_per_batch: 8,
            learning_rate: 3e-4,
            checkpoint_every: 250,
            backend: BackendKind::Cpu,
            waypoint_spacing: None,
            augment_symmetry: false,
            sampler: None,
            set_weights: None,
            init_model: None,
        }
    }
}

impl TrainOptions {
    /// These options for a run that fine-tunes the model folder `dir`:
    /// its architecture ([`TrainOptions::with_architecture_of`]) and its
    /// path and checksum as [`TrainOptions::init_model`], which `train`
    /// then starts from.
    pub fn starting_from(self, dir: &Path) -> Result<TrainOptions, TrainError> {
        let meta = ModelMeta::read(dir)?;
        Ok(TrainOptions {
            init_model: Some(InitModel::of(dir)?),
            ..self.with_architecture_of(&meta.sampler)
        })
    }

    /// These options with the sampler architecture `sampler`: what a run
    /// that fine-tunes a loaded model (DAgger) trains, whatever the flags'
    /// defaults say, so that its provenance records that.
    pub fn with_architecture_of(self, sampler: &SamplerConfig) -> TrainOptions {
        TrainOptions {
            sampler: Some(sampler.clone()),
            ..self
        }
    }

    /// The architecture this run trains for `env`: [`TrainOptions::sampler`],
    /// or the paper's network. A config for another robot's inputs is
    /// refused.
    pub fn sampler_for(&self, env: Env) -> Result<SamplerConfig, TrainError> {
        let paper = ModelMeta::for_env(env).sampler;
        let Some(asked) = &self.sampler else {
            return Ok(paper);
        };
        let dims = |c: &SamplerConfig| (c.point_dim, c.token_dim, c.out_dim);
        if dims(asked) != dims(&paper) {
            return Err(TrainError::SamplerDims {
                env: env.name(),
                asked: dims(asked),
                wanted: dims(&paper),
            });
        }
        Ok(asked.clone())
    }
}

/// The architecture a run that fine-tunes `dir` trains: the model's own,
/// with the local points of `opts.sampler` in place of its count. That
/// count sizes no weight (each point goes through the same layers), so a
/// decoder that reads points can be fine-tuned to read fewer or more; one
/// that reads none has no layers for them, and one that reads some cannot
/// drop them. The weights load in this architecture.
fn fine_tuned_meta(dir: &Path, env: Env, opts: &TrainOptions) -> Result<ModelMeta, TrainError> {
    let mut meta = ModelMeta::read(dir)?;
    let path = || dir.display().to_string();
    if meta.env != env {
        return Err(TrainError::ModelEnv {
            path: path(),
            model: meta.env.name(),
            data: env.name(),
        });
    }
    let asked = opts
        .sampler
        .as_ref()
        .map_or(meta.sampler.local_points, |s| s.local_points);
    let model = meta.sampler.local_points;
    if (model == 0) != (asked == 0) {
        return Err(TrainError::LocalPoints {
            path: path(),
            model,
            asked,
        });
    }
    meta.sampler.local_points = asked;
    Ok(meta)
}

/// The models a run that fine-tunes `dir` starts from: its weights in the
/// architecture of [`fine_tuned_meta`].
fn fine_tuned_models(
    dir: &Path,
    env: Env,
    opts: &TrainOptions,
    device: &Device,
) -> Result<Models, TrainError> {
    let meta = fine_tuned_meta(dir, env, opts)?;
    Ok(Models::load_as(dir, meta, device)?)
}

/// Why training failed.
#[derive(Debug, thiserror::Error)]
pub enum TrainError {
    /// The data set could not be read.
    #[error(transparent)]
    Data(#[from] SetError),
    /// The set weights do not fit the loaded sets.
    #[error("set weights: {0}")]
    SetWeights(#[from] data::SetWeightsError),
    /// A model or checkpoint file could not be written or read.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// I/O on the output folder failed.
    #[error("{path}: {error}")]
    Io {
        /// The file.
        path: String,
        /// The error.
        error: std::io::Error,
    },
    /// The model to fine-tune is for another environment than the data.
    #[error("{path}: the model is for `{model}`, the data set for `{data}`")]
    ModelEnv {
        /// The model folder.
        path: String,
        /// The model's environment.
        model: &'static str,
        /// The data's environment.
        data: &'static str,
    },
    /// Fine-tuning asked a model to start or stop reading local points
    /// (only their count can change; see [`TrainOptions::local_points`]).
    #[error(
        "{path}: the model's decoder reads {model} local points; fine-tuning can change how many it reads, but not to or from 0 (asked: {asked})"
    )]
    LocalPoints {
        /// The model folder.
        path: String,
        /// The model's count.
        model: usize,
        /// The count asked for.
        asked: usize,
    },
    /// The sampler architecture asked for reads another robot's inputs.
    #[error(
        "the sampler architecture has (point, token, output) dimensions {asked:?}; a `{env}` model has {wanted:?}"
    )]
    SamplerDims {
        /// The environment trained.
        env: &'static str,
        /// The architecture's dimensions.
        asked: (usize, usize, usize),
        /// The environment's.
        wanted: (usize, usize, usize),
    },
    /// The data set is for another environment than asked.
    #[error("{path}: the set is for `{found}`, --env says `{wanted}`")]
    WrongEnv {
        /// The set folder.
        path: String,
        /// The set's environment.
        found: &'static str,
        /// The requested one.
        wanted: &'static str,
    },
}

/// What supervised training keeps in its checkpoint besides the common
/// [`RunState`] fields: the last iteration's losses.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct TrainProgress {
    sampler_loss: f64,
    estimator_loss: f64,
}

type TrainState = RunState<TrainOptions, TrainProgress>;

/// What a finished run reports (and writes into the provenance).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrainReport {
    /// Iterations done in all (including before a resume).
    pub iterations: usize,
    /// Mean sampler NLL over the last 100 iterations.
    pub sampler_loss: f64,
    /// Mean estimator loss over the last 100 iterations.
    pub estimator_loss: f64,
    /// Wall time in all (including before a resume), seconds.
    pub wall_time_s: f64,
    /// Wall time per 1000 iterations, seconds.
    pub seconds_per_1000_iterations: f64,
    /// Whether the run continued from a checkpoint.
    pub resumed: bool,
    /// Demonstrations trained on.
    pub data_paths: usize,
    /// SHA-256 of the data set folder (see `io::dir_checksum`).
    pub data_checksum_sha256: String,
}

fn io_err(path: &Path) -> impl FnOnce(std::io::Error) -> TrainError + '_ {
    move |error| TrainError::Io {
        path: path.display().to_string(),
        error,
    }
}

fn cloud_tensor(data: &[f32], count: usize, pd: usize, device: &Device) -> Tensor<3> {
    let n = data.len() / (count * pd).max(1);
    Tensor::from_data(TensorData::new(data.to_vec(), [count, n, pd]), device)
}

fn index_tensor(idx: &[i64], device: &Device) -> Tensor<1, Int> {
    Tensor::from_data(TensorData::new(idx.to_vec(), [idx.len()]), device)
}

/// The last 100 iterations' values of up to three running quantities
/// (losses, mean weight), whose means a finished run reports.
#[derive(Clone, Debug, Default)]
struct LossWindow {
    rows: std::collections::VecDeque<[f64; 3]>,
}

impl LossWindow {
    const LEN: usize = 100;

    fn push(&mut self, row: [f64; 3]) {
        self.rows.push_back(row);
        if self.rows.len() > Self::LEN {
            self.rows.pop_front();
        }
    }

    /// The mean of column `i` over the window (0 when empty).
    fn mean(&self, i: usize) -> f64 {
        self.rows.iter().map(|r| r[i]).sum::<f64>() / self.rows.len().max(1) as f64
    }
}

/// Called after every iteration with (iteration, sampler loss, estimator loss).
pub type OnIteration<'a> = &'a mut dyn FnMut(usize, f64, f64);

/// The checksum of the training data: the set folder's SHA-256 for one set,
/// the SHA-256 of the sets' checksums in order for several.
pub fn data_checksum(sets: &[ProblemSet]) -> Result<String, TrainError> {
    let mut sums = Vec::with_capacity(sets.len());
    for set in sets {
        sums.push(silrrt_core::io::dir_checksum(&set.dir).map_err(io_err(&set.dir))?);
    }
    if sums.len() == 1 {
        return Ok(sums.remove(0));
    }
    Ok(silrrt_core::io::sha256_hex(sums.join("\n").as_bytes()))
}

/// Trains both networks on the demonstrations of `sets` (one or more sets
/// of one environment), from fresh weights or from `opts.init_model`,
/// writing the model folder `out`; resumes from `out/checkpoint` when it
/// holds a compatible run.
pub fn train(
    sets: &[ProblemSet],
    out: &Path,
    opts: &TrainOptions,
    on_iteration: OnIteration<'_>,
) -> Result<TrainReport, TrainError> {
    let data = TrainingData::load_many(sets)?;
    let checksum = data_checksum(sets)?;
    let start = opts.init_model.as_ref().map(|m| Path::new(&m.path));
    train_data(data, &checksum, start, out, opts, on_iteration)
}

/// Trains both networks on the paths of `data` (whose checksum names it in
/// the checkpoint and report), from fresh weights with `opts`' head options,
/// or, with `start`, from the model in that folder (fine-tuning: its config
/// wins). Writes the model folder `out`; resumes from `out/checkpoint`.
pub fn train_data(
    mut data: TrainingData,
    checksum: &str,
    start: Option<&Path>,
    out: &Path,
    opts: &TrainOptions,
    on_iteration: OnIteration<'_>,
) -> Result<TrainReport, TrainError> {
    data.waypoint_spacing = opts.waypoint_spacing;
    data.augment = opts.augment_symmetry;
    if let Some(w) = &opts.set_weights {
        data::check_set_weights(w, data.set_count())?;
    }
    data.set_weights = opts.set_weights.clone();
    let checksum = checksum.to_string();
    let env = data.env;
    let device = opts.backend.device_for(Workload::Training);
    device.seed(opts.seed);
    let device = device.autodiff();
    let mut models = match start {
        Some(dir) => fine_tuned_models(dir, env, opts, &device)?,
        None => {
            let mut meta = ModelMeta::for_env(env);
            meta.sampler = opts.sampler_for(env)?;
            Models::init(meta, &device)
        }
    };
    let meta = models.meta.clone();
    let mut sampler_opt = AdamConfig::new().init();
    let mut estimator_opt = AdamConfig::new().init();
    let mut rng = ChaCha8Rng::seed_from_u64(opts.seed);
    let ckpt = Checkpoint::of_run(out);
    let mut start = 0;
    let mut elapsed_before = 0.0;
    let mut resumed = false;
    if let Some(state) = ckpt.state::<TrainState>()
        && state.options == *opts
        && state.data_checksum == checksum
    {
        (sampler_opt, estimator_opt) =
            load_networks(&ckpt, &mut models, sampler_opt, estimator_opt)?;
        state.restore_rng(&mut rng);
        start = state.iteration;
        elapsed_before = state.elapsed_s;
        resumed = true;
    }
    let pd = meta.sampler.point_dim;
    let td = meta.sampler.token_dim;
    let t = meta.sampler.context_nodes + 1;
    let out_dim = meta.sampler.out_dim;
    let started = Instant::now();
    let mut recent = LossWindow::default();
    for it in start..opts.iterations {
        let rate = opts.learning_rate;
        // Sampler: NLL of the next waypoint's offset.
        let k = meta.sampler.local_points;
        let b = data.sampler_batch(
            &mut rng,
            opts.batch,
            opts.clouds_per_batch,
            meta.sampler.context_nodes,
            k,
        );
        let n = b.cloud_index.len();
        let latents = models
            .sampler
            .encode(cloud_tensor(&b.clouds, b.cloud_count, pd, &device))
            .select(0, index_tensor(&b.cloud_index, &device));
        let input = DecoderInput::from_rows(b.tokens, b.readout, b.local, n, t, td, k, pd, &device);
        let target = Tensor::<2>::from_data(TensorData::new(b.target, [n, out_dim]), &device);
        let nll = models.sampler.decode(latents, input).nll(target).mean();
        let nll_value = scalar(&nll);
        let grads = GradientsParams::from_grads(nll.backward(), &models.sampler);
        models.sampler = sampler_opt.step(rate, models.sampler, grads);

        // Estimator: ½ (C_real − C_est)².
        let e = data.estimator_batch(&mut rng, opts.batch, opts.clouds_per_batch);
        let n = e.cloud_index.len();
        let latents = models
            .estimator
            .encode(cloud_tensor(&e.clouds, e.cloud_count, pd, &device))
            .select(0, index_tensor(&e.cloud_index, &device));
        let tokens = Tensor::<3>::from_data(TensorData::new(e.tokens, [n, 2, td]), &device);
        let cost = Tensor::<1>::from_data(TensorData::new(e.cost, [n]), &device);
        let pred = models.estimator.predict(latents, tokens);
        let mse = (cost - pred).powf_scalar(2.0).mul_scalar(0.5).mean();
        let mse_value = scalar(&mse);
        let grads = GradientsParams::from_grads(mse.backward(), &models.estimator);
        models.estimator = estimator_opt.step(rate, models.estimator, grads);

        recent.push([nll_value, mse_value, 0.0]);
        on_iteration(it + 1, nll_value, mse_value);
        let done = it + 1;
        if done % opts.checkpoint_every == 0 && done < opts.iterations {
            let state = TrainState::new(
                done,
                &rng,
                opts.clone(),
                checksum.clone(),
                elapsed_before + started.elapsed().as_secs_f64(),
                TrainProgress {
                    sampler_loss: nll_value,
                    estimator_loss: mse_value,
                },
            );
            save_networks(&ckpt, &models, &sampler_opt, &estimator_opt)?;
            ckpt.commit(&state)?;
        }
    }
    let wall = elapsed_before + started.elapsed().as_secs_f64();
    models.save(out)?;
    let report = TrainReport {
        iterations: opts.iterations,
        sampler_loss: recent.mean(0),
        estimator_loss: recent.mean(1),
        wall_time_s: wall,
        seconds_per_1000_iterations: wall / opts.iterations.max(1) as f64 * 1000.0,
        resumed,
        data_paths: data.path_count(),
        data_checksum_sha256: checksum,
    };
    ckpt.remove();
    Ok(report)
}

fn scalar(t: &Tensor<1>) -> f64 {
    t.clone()
        .into_data()
        .try_to_vec::<f32>()
        .ok()
        .and_then(|v| v.first().copied())
        .map_or(f64::NAN, f64::from)
}

/// Reads both networks into `models` and both Adam states from a
/// checkpoint (supervised training and WSIL keep the same four files).
fn load_networks(
    ckpt: &Checkpoint,
    models: &mut Models,
    sampler_opt: burn::optim::ModuleOptimizer,
    estimator_opt: burn::optim::ModuleOptimizer,
) -> Result<(burn::optim::ModuleOptimizer, burn::optim::ModuleOptimizer), ModelError> {
    models.sampler = ckpt.load_module("sampler", models.sampler.clone())?;
    models.estimator = ckpt.load_module("estimator", models.estimator.clone())?;
    Ok((
        ckpt.load_optimizer("sampler", sampler_opt)?,
        ckpt.load_optimizer("estimator", estimator_opt)?,
    ))
}

/// Writes both networks and both Adam states into a checkpoint.
fn save_networks(
    ckpt: &Checkpoint,
    models: &Models,
    sampler_opt: &burn::optim::ModuleOptimizer,
    estimator_opt: &burn::optim::ModuleOptimizer,
) -> Result<(), ModelError> {
    ckpt.save_module("sampler", &models.sampler)?;
    ckpt.save_module("estimator", &models.estimator)?;
    ckpt.save_optimizer("sampler", sampler_opt)?;
    ckpt.save_optimizer("estimator", estimator_opt)
}

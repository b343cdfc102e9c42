//! Training MPNet on the same demonstrations as SIL-RRT*: the contractive
//! autoencoder (reconstruction plus contractive penalty) and the planning
//! network (MSE to the next waypoint's offset), end to end with one Adam.
//! Checkpoints let a killed run resume.

use super::data::TrainingData;
use super::{TrainError, index_tensor, io_err, scalar};
use crate::checkpoint::{Checkpoint, RunState};
use crate::model::mpnet::Mpnet;
use crate::model::probe::Workload;
use burn::optim::{AdamConfig, GradientsParams};
use burn::tensor::{Tensor, TensorData};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use silrrt_core::generate::ProblemSet;
use std::path::Path;
use std::time::Instant;

/// Options of an MPNet training run: the same as supervised training's
/// (`clouds_per_batch` workspaces per batch of transitions).
pub type MpnetOptions = super::TrainOptions;

/// What a finished run reports.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MpnetReport {
    /// Iterations in all.
    pub iterations: usize,
    /// Mean planner MSE over the last 100 iterations.
    pub planner_loss: f64,
    /// Mean CAE loss over the last 100 iterations.
    pub cae_loss: f64,
    /// Wall time in all, seconds.
    pub wall_time_s: f64,
    /// Wall time per 1000 iterations, seconds.
    pub seconds_per_1000_iterations: f64,
    /// Whether the run continued from a checkpoint.
    pub resumed: bool,
    /// Demonstrations trained on.
    pub data_paths: usize,
    /// SHA-256 of the data set folder.
    pub data_checksum_sha256: String,
}

/// MPNet's checkpoint state: the common fields only.
type MpnetState = RunState<MpnetOptions, NoExtra>;

/// A checkpoint state with nothing beyond the common fields.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct NoExtra {}

/// Trains MPNet on the demonstrations of `set` and writes `out`; resumes
/// from `out/checkpoint` when it holds a compatible run. `on_iteration` gets
/// (iteration, planner loss, CAE loss).
pub fn train_mpnet(
    set: &ProblemSet,
    out: &Path,
    opts: &MpnetOptions,
    on_iteration: super::OnIteration<'_>,
) -> Result<MpnetReport, TrainError> {
    let data = TrainingData::load(set)?;
    let checksum = silrrt_core::io::dir_checksum(&set.dir).map_err(io_err(&set.dir))?;
    let device = opts.backend.device_for(Workload::Training);
    device.seed(opts.seed);
    let device = device.autodiff();
    let mut model = Mpnet::init(data.env, &device);
    let cfg = model.meta.config.clone();
    let width = cfg.points * cfg.point_dim;
    // Interior clouds, normalised, one flat row per workspace.
    let mut interiors = Vec::with_capacity(data.workspace_count());
    for ws in 0..data.workspace_count() {
        let cloud = set.points(data.set_workspace(ws))?;
        let mut flat = Vec::with_capacity(width);
        for p in cloud.interior.chunks(cloud.dims.max(1)) {
            data.features.push_point(p, &mut flat);
        }
        flat.resize(width, 0.0);
        interiors.push(flat);
    }
    let mut opt = AdamConfig::new().init();
    let mut rng = ChaCha8Rng::seed_from_u64(opts.seed);
    let ckpt = Checkpoint::of_run(out);
    let (mut start, mut elapsed_before, mut resumed) = (0, 0.0, false);
    if let Some(state) = ckpt.state::<MpnetState>()
        && state.options == *opts
        && state.data_checksum == checksum
    {
        model.net = ckpt.load_module("mpnet", model.net)?;
        opt = ckpt.load_optimizer("mpnet", opt)?;
        state.restore_rng(&mut rng);
        start = state.iteration;
        elapsed_before = state.elapsed_s;
        resumed = true;
    }
    let td = cfg.token_dim;
    let started = Instant::now();
    let mut recent = super::LossWindow::default();
    for it in start..opts.iterations {
        let b = data.transition_batch(&mut rng, opts.batch, opts.clouds_per_batch);
        let n = b.cloud_index.len();
        let mut clouds = Vec::with_capacity(b.workspaces.len() * width);
        for &w in &b.workspaces {
            clouds.extend_from_slice(&interiors[w]);
        }
        let clouds = Tensor::<2>::from_data(
            TensorData::new(clouds, [b.workspaces.len(), width]),
            &device,
        );
        let z = model
            .net
            .encode(clouds.clone())
            .select(0, index_tensor(&b.cloud_index, &device));
        let cur = Tensor::<2>::from_data(TensorData::new(b.current, [n, td]), &device);
        let goal = Tensor::<2>::from_data(TensorData::new(b.goal, [n, td]), &device);
        let target = Tensor::<2>::from_data(TensorData::new(b.target, [n, cfg.out_dim]), &device);
        let plan = (model.net.step(z, cur, goal) - target)
            .powf_scalar(2.0)
            .mean();
        let cae = model.net.cae_loss(clouds);
        let (plan_v, cae_v) = (scalar(&plan), scalar(&cae));
        let grads = GradientsParams::from_grads((plan + cae).backward(), &model.net);
        let rate = opts.learning_rate;
        model.net = opt.step(rate, model.net, grads);
        recent.push([plan_v, cae_v, 0.0]);
        on_iteration(it + 1, plan_v, cae_v);
        let done = it + 1;
        if done % opts.checkpoint_every.max(1) == 0 && done < opts.iterations {
            ckpt.save_module("mpnet", &model.net)?;
            ckpt.save_optimizer("mpnet", &opt)?;
            ckpt.commit(&MpnetState::new(
                done,
                &rng,
                opts.clone(),
                checksum.clone(),
                elapsed_before + started.elapsed().as_secs_f64(),
                NoExtra {},
            ))?;
        }
    }
    let wall = elapsed_before + started.elapsed().as_secs_f64();
    model.save(out)?;
    ckpt.remove();
    Ok(MpnetReport {
        iterations: opts.iterations,
        planner_loss: recent.mean(0),
        cae_loss: recent.mean(1),
        wall_time_s: wall,
        seconds_per_1000_iterations: wall / opts.iterations.max(1) as f64 * 1000.0,
        resumed,
        data_paths: data.path_count(),
        data_checksum_sha256: checksum,
    })
}

//! `silrrt train`: supervised training of the sampler and the estimator.

use super::args::{RerunArgs, training_bar};
use super::common::{LoopArgs, RunFolders, TrainSets, waypoint_spacing};
use super::loss_log::LossLog;
use anyhow::Result;
use silrrt::record::{Recorder, paths};
use silrrt::train::train;

/// Arguments of `silrrt train`.
#[derive(clap::Args, Debug)]
pub struct TrainArgs {
    #[command(flatten)]
    folders: RunFolders,
    #[command(flatten)]
    looping: LoopArgs,
    /// Split the demonstrations so that consecutive waypoints are at most
    /// this far apart before training on them (0: as recorded, the default).
    #[arg(long, default_value_t = 0.0)]
    waypoint_spacing: f64,
    /// Show each cloud and its paths under a random mirror or quarter turn
    /// of the workspace in every batch (8 variants of each 2D layout, 16 in
    /// 3D), so the encoder sees more than the set's 100 layouts.
    #[arg(long)]
    augment_symmetry: bool,
    #[command(flatten)]
    sets: TrainSets,
    /// Gaussians in the sampler's output mixture (1: the paper's single
    /// Gaussian; docs/learned-sampler.md).
    #[arg(long, default_value_t = silrrt::model::SamplerConfig::new(0, 0, 0).components)]
    components: usize,
    /// Surface points nearest the extended node that the decoder attends to
    /// (0, the default: the paper's global-only decoder). Beside
    /// --init-model it changes how many a model that reads local points
    /// reads (the weights fit any count); without it the model's own count.
    #[arg(long)]
    local_points: Option<usize>,
    /// How the decoder reads the local points: `joint` (beside the latents,
    /// in the one cross-attention) or `separate` (a block of their own).
    #[arg(long, default_value = "joint")]
    local_attention: silrrt::model::LocalAttention,
    /// Causal self-attention blocks in the sampler's decoder (default: two,
    /// the paper's). Fewer make each draw cheaper.
    #[arg(long)]
    decoder_blocks: Option<usize>,
    /// Branch nodes the sampler's decoder reads besides the target (default:
    /// five, the paper's). Fewer make each draw cheaper: a draw's rows are
    /// these nodes and the target.
    #[arg(long)]
    context_nodes: Option<usize>,
    /// The sampler's width, encoder and decoder (default: 64, the
    /// paper's; a multiple of its 4 attention heads). Narrower makes each
    /// draw cheaper.
    #[arg(long)]
    width: Option<usize>,
    /// Add the decoder's position embedding after its cross-attention to
    /// the latents, so that a plan computes that block once per tree node
    /// instead of once per draw.
    #[arg(long)]
    late_positions: bool,
    /// Start from this trained model folder's weights instead of fresh
    /// ones (fine-tuning). Its architecture is kept, so the flags that set
    /// one cannot be given beside it, but for --local-points.
    #[arg(long, conflicts_with_all = ["components", "local_attention", "decoder_blocks", "context_nodes", "width", "late_positions"])]
    init_model: Option<std::path::PathBuf>,
    /// Log the losses to Rerun.
    #[command(flatten)]
    rerun: RerunArgs,
    #[command(flatten)]
    curves: super::loss_log::CurveArgs,
}

pub fn run(a: TrainArgs) -> Result<()> {
    let (sets, set_weights) = a.sets.open(&a.folders.data, a.folders.env)?;
    use silrrt::model::store::{
        MAX_COMPONENTS, MAX_CONTEXT_NODES, MAX_DECODER_BLOCKS, MAX_LOCAL_POINTS, range_problem,
    };
    let bounds = [
        ("--components", Some(a.components), 1..=MAX_COMPONENTS),
        ("--local-points", a.local_points, 0..=MAX_LOCAL_POINTS),
        ("--decoder-blocks", a.decoder_blocks, 1..=MAX_DECODER_BLOCKS),
        ("--context-nodes", a.context_nodes, 1..=MAX_CONTEXT_NODES),
    ];
    for (flag, value, range) in bounds {
        if let Some(problem) = value.and_then(|v| range_problem(flag, v, range)) {
            anyhow::bail!(problem);
        }
    }
    if let Some(w) = a.width {
        let heads = silrrt::model::ModelMeta::for_env(a.folders.env)
            .sampler
            .heads;
        if let Some(problem) = silrrt::model::store::width_problem(w, heads) {
            anyhow::bail!("--{problem}");
        }
    }
    // The architecture: the paper's network for the robot, with the flags.
    let mut sampler = silrrt::model::ModelMeta::for_env(a.folders.env).sampler;
    sampler.components = a.components;
    sampler.local_points = a.local_points.unwrap_or(sampler.local_points);
    sampler.local_attention = a.local_attention;
    sampler.decoder_blocks = a.decoder_blocks.unwrap_or(sampler.decoder_blocks);
    sampler.context_nodes = a.context_nodes.unwrap_or(sampler.context_nodes);
    sampler.width = a.width.unwrap_or(sampler.width);
    sampler.late_positions = a.late_positions;
    let opts = silrrt::train::TrainOptions {
        waypoint_spacing: waypoint_spacing(a.waypoint_spacing)?,
        augment_symmetry: a.augment_symmetry,
        sampler: Some(sampler),
        set_weights,
        ..a.looping.train_options()?
    };
    // Fine-tuning keeps the model's architecture; the options (and so the
    // provenance) say which it is, and which weights it started from.
    let opts = match &a.init_model {
        Some(dir) => {
            // The run writes its checkpoints and the new weights into
            // --out, so fine-tuning in place would change the model it reads.
            let init = std::fs::canonicalize(dir).ok();
            anyhow::ensure!(
                init.is_none() || init != std::fs::canonicalize(&a.folders.out).ok(),
                "--init-model and --out are the same folder ({}): fine-tuning writes a new model folder",
                dir.display()
            );
            let mut opts = opts.starting_from(dir)?;
            if let (Some(k), Some(sampler)) = (a.local_points, opts.sampler.as_mut()) {
                sampler.local_points = k;
            }
            opts
        }
        None => opts,
    };
    let bar = training_bar(opts.iterations, "train");
    let rec = Recorder::open("silrrt-train", a.rerun.sink().as_ref())?;
    let mut losses = LossLog::open(&a.folders.out, ["sampler_nll", "estimator_loss"]);
    let mut log_error = None;
    let mut on_step = |it: usize, nll: f64, mse: f64| {
        if let Err(e) = losses.push(it, [nll, mse]) {
            log_error.get_or_insert(e);
        }
        bar.set_position(it as u64);
        bar.set_message(format!("nll {nll:.3}  mse {mse:.3}"));
        rec.set_step("iteration", it as u64);
        rec.scalar(&format!("{}/sampler_nll", paths::TRAIN_LOSS), nll);
        rec.scalar(&format!("{}/estimator_mse", paths::TRAIN_LOSS), mse);
    };
    let report = train(&sets, &a.folders.out, &opts, &mut on_step)?;
    bar.finish();
    if let Some(e) = log_error {
        return Err(e);
    }
    let curves = losses.finish(["Sampler NLL", "Estimator loss"], a.curves.figure_format)?;
    eprintln!("loss curves in {}", curves.display());
    if let Some(p) = rec.finish()? {
        eprintln!("losses logged to {}", p.display());
    }
    a.folders.write_supervised_provenance(
        &opts,
        &a.sets.also_data,
        &report.data_checksum_sha256,
        report.data_paths,
        &report,
    )?;
    eprintln!(
        "trained {} iterations in {:.1} s ({:.1} s per 1000{}); sampler NLL {:.3}, estimator loss {:.3}; wrote {}",
        report.iterations,
        report.wall_time_s,
        report.seconds_per_1000_iterations,
        if report.resumed { ", resumed" } else { "" },
        report.sampler_loss,
        report.estimator_loss,
        a.folders.out.display()
    );
    Ok(())
}

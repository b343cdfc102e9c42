//! `silrrt train`: supervised training of the sampler and the estimator.

use anyhow::{Context, Result};
use silrrt::generate::{Env, ProblemSet};
use silrrt::model::BackendKind;
use silrrt::record::{Recorder, RerunArgs, paths};
use silrrt::train::{TrainOptions, train};
use std::path::PathBuf;

/// Arguments of `silrrt train`.
#[derive(clap::Args, Debug)]
pub struct TrainArgs {
    /// The environment (must match the data set).
    #[arg(long, value_enum)]
    env: Env,
    /// A train set with demonstrations (`silrrt generate` then `silrrt demos`).
    #[arg(long)]
    data: PathBuf,
    /// Output model folder, e.g. assets/models/2d.
    #[arg(long)]
    out: PathBuf,
    /// Training iterations.
    #[arg(long, default_value_t = 5000)]
    iterations: usize,
    /// Seed of initial weights and batches.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Backend.
    #[arg(long, value_enum, default_value = "auto")]
    backend: BackendKind,
    /// Batch size.
    #[arg(long, default_value_t = 64)]
    batch: usize,
    /// Distinct workspaces per batch (each cloud encoded once per batch).
    #[arg(long, default_value_t = 8)]
    clouds_per_batch: usize,
    /// Adam learning rate.
    #[arg(long, default_value_t = 3e-4)]
    learning_rate: f64,
    /// Checkpoint every N iterations.
    #[arg(long, default_value_t = 250)]
    checkpoint_every: usize,
    /// Log the losses to Rerun.
    #[command(flatten)]
    rerun: RerunArgs,
}

pub fn run(a: TrainArgs) -> Result<()> {
    let set = ProblemSet::open(&a.data)?;
    anyhow::ensure!(
        set.manifest.env == a.env,
        "{}: the set is for `{}`, --env says `{}`",
        a.data.display(),
        set.manifest.env.name(),
        a.env.name()
    );
    anyhow::ensure!(
        a.iterations > 0 && a.batch > 0 && a.checkpoint_every > 0,
        "iterations, batch and checkpoint interval must be positive"
    );
    let opts = TrainOptions {
        iterations: a.iterations,
        seed: a.seed,
        batch: a.batch,
        clouds_per_batch: a.clouds_per_batch.max(1),
        learning_rate: a.learning_rate,
        checkpoint_every: a.checkpoint_every,
        backend: a.backend.resolve(),
    };
    let bar = silrrt::generate::set::progress_bar(a.iterations, "train");
    let rec = Recorder::open("silrrt-train", a.rerun.sink().as_ref())?;
    let mut on_step = |it: usize, nll: f64, mse: f64| {
        bar.set_position(it as u64);
        bar.set_message(format!("nll {nll:.3}  mse {mse:.3}"));
        rec.set_step("iteration", it as u64);
        rec.scalar(&format!("{}/sampler_nll", paths::TRAIN_LOSS), nll);
        rec.scalar(&format!("{}/estimator_mse", paths::TRAIN_LOSS), mse);
    };
    if let Ok(style) = indicatif::ProgressStyle::with_template(
        "train [{elapsed_precise}] {bar:30} {pos}/{len} {msg} (eta {eta})",
    ) {
        bar.set_style(style);
    }
    let report = train(&set, &a.out, &opts, &mut on_step)?;
    bar.finish();
    if let Some(p) = rec.finish()? {
        eprintln!("losses logged to {}", p.display());
    }
    let provenance = serde_json::json!({
        "command": std::iter::once("silrrt".to_string())
            .chain(std::env::args().skip(1))
            .collect::<Vec<_>>()
            .join(" "),
        "env": a.env.name(),
        "seed": a.seed,
        "data": a.data.display().to_string(),
        "data_checksum_sha256": report.data_checksum_sha256,
        "data_paths": report.data_paths,
        "options": opts,
        "report": report,
        "silrrt_version": env!("CARGO_PKG_VERSION"),
        "test": serde_json::Value::Null,
    });
    let p = a.out.join("provenance.json");
    silrrt::io::write_json_atomic(&p, &provenance)
        .with_context(|| format!("writing {}", p.display()))?;
    eprintln!(
        "trained {} iterations in {:.1} s ({:.1} s per 1000{}); sampler NLL {:.3}, estimator loss {:.3}; wrote {}",
        report.iterations,
        report.wall_time_s,
        report.seconds_per_1000_iterations,
        if report.resumed { ", resumed" } else { "" },
        report.sampler_loss,
        report.estimator_loss,
        a.out.display()
    );
    Ok(())
}

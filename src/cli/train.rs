//! `silrrt train`: supervised training of the sampler and the estimator.

use super::common::{LoopArgs, open_set, training_bar, write_provenance};
use anyhow::Result;
use silrrt::generate::Env;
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
    #[command(flatten)]
    looping: LoopArgs,
    /// Log the losses to Rerun.
    #[command(flatten)]
    rerun: RerunArgs,
}

pub fn run(a: TrainArgs) -> Result<()> {
    let set = open_set(&a.data, a.env)?;
    let l = &a.looping;
    l.check()?;
    let opts = TrainOptions {
        iterations: l.iterations,
        seed: l.seed,
        batch: l.batch,
        clouds_per_batch: l.clouds_per_batch.max(1),
        learning_rate: l.learning_rate,
        checkpoint_every: l.checkpoint_every,
        backend: l.backend.resolve(),
    };
    let bar = training_bar(l.iterations, "train");
    let rec = Recorder::open("silrrt-train", a.rerun.sink().as_ref())?;
    let mut on_step = |it: usize, nll: f64, mse: f64| {
        bar.set_position(it as u64);
        bar.set_message(format!("nll {nll:.3}  mse {mse:.3}"));
        rec.set_step("iteration", it as u64);
        rec.scalar(&format!("{}/sampler_nll", paths::TRAIN_LOSS), nll);
        rec.scalar(&format!("{}/estimator_mse", paths::TRAIN_LOSS), mse);
    };
    let report = train(&set, &a.out, &opts, &mut on_step)?;
    bar.finish();
    if let Some(p) = rec.finish()? {
        eprintln!("losses logged to {}", p.display());
    }
    write_provenance(
        &a.out,
        serde_json::json!({
            "env": a.env.name(),
            "seed": l.seed,
            "data": a.data.display().to_string(),
            "data_checksum_sha256": report.data_checksum_sha256,
            "data_paths": report.data_paths,
            "options": opts,
            "report": report,
        }),
    )?;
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

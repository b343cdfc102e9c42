//! `silrrt train-mpnet`: the MPNet baseline on the SIL-RRT* demonstrations.

use super::common::{LoopArgs, open_set, training_bar, write_provenance};
use anyhow::Result;
use silrrt::generate::Env;
use silrrt::train::mpnet::{MpnetOptions, train_mpnet};
use std::path::PathBuf;

/// Arguments of `silrrt train-mpnet`.
#[derive(clap::Args, Debug)]
pub struct TrainMpnetArgs {
    /// The environment (must match the data set).
    #[arg(long, value_enum)]
    env: Env,
    /// A train set with demonstrations.
    #[arg(long)]
    data: PathBuf,
    /// Output folder, e.g. assets/models/2d-mpnet.
    #[arg(long)]
    out: PathBuf,
    #[command(flatten)]
    looping: LoopArgs,
}

pub fn run(a: TrainMpnetArgs) -> Result<()> {
    let set = open_set(&a.data, a.env)?;
    let l = &a.looping;
    l.check()?;
    let opts = MpnetOptions {
        iterations: l.iterations,
        seed: l.seed,
        batch: l.batch,
        clouds_per_batch: l.clouds_per_batch.max(1),
        learning_rate: l.learning_rate,
        checkpoint_every: l.checkpoint_every,
        backend: l.backend.resolve(),
    };
    let bar = training_bar(l.iterations, "mpnet");
    let mut on_step = |it: usize, plan: f64, cae: f64| {
        bar.set_position(it as u64);
        bar.set_message(format!("planner {plan:.4}  cae {cae:.4}"));
    };
    let report = train_mpnet(&set, &a.out, &opts, &mut on_step)?;
    bar.finish();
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
        "MPNet: {} iterations in {:.1} s ({:.1} s per 1000); planner MSE {:.4}, CAE {:.4}; wrote {}",
        report.iterations,
        report.wall_time_s,
        report.seconds_per_1000_iterations,
        report.planner_loss,
        report.cae_loss,
        a.out.display()
    );
    Ok(())
}

//! `silrrt train-mpnet`: the MPNet baseline on the SIL-RRT* demonstrations.

use super::args::training_bar;
use super::common::{LoopArgs, RunFolders, open_set};
use anyhow::Result;
use silrrt::train::mpnet::train_mpnet;

/// Arguments of `silrrt train-mpnet`.
#[derive(clap::Args, Debug)]
pub struct TrainMpnetArgs {
    #[command(flatten)]
    folders: RunFolders,
    #[command(flatten)]
    looping: LoopArgs,
}

pub fn run(a: TrainMpnetArgs) -> Result<()> {
    let set = open_set(&a.folders.data, a.folders.env)?;
    let opts = a.looping.train_options()?;
    let bar = training_bar(opts.iterations, "mpnet");
    let mut on_step = |it: usize, plan: f64, cae: f64| {
        bar.set_position(it as u64);
        bar.set_message(format!("planner {plan:.4}  cae {cae:.4}"));
    };
    let report = train_mpnet(&set, &a.folders.out, &opts, &mut on_step)?;
    bar.finish();
    a.folders.write_supervised_provenance(
        &opts,
        &[],
        &report.data_checksum_sha256,
        report.data_paths,
        &report,
    )?;
    eprintln!(
        "MPNet: {} iterations in {:.1} s ({:.1} s per 1000); planner MSE {:.4}, CAE {:.4}; wrote {}",
        report.iterations,
        report.wall_time_s,
        report.seconds_per_1000_iterations,
        report.planner_loss,
        report.cae_loss,
        a.folders.out.display()
    );
    Ok(())
}

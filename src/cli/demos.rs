//! `silrrt demos`.

use anyhow::Result;
use silrrt::demos::{DEMO_SAMPLES, DemoOptions, run_demos};
use silrrt::generate::{ProblemSet, Shard};
use std::path::PathBuf;

/// Arguments of `silrrt demos`.
#[derive(clap::Args, Debug)]
pub struct DemosArgs {
    /// The problem set folder (from `silrrt generate --set train`).
    #[arg(long)]
    set: PathBuf,
    /// Do only share K of N (1-based).
    #[arg(long, default_value = "1/1")]
    shard: Shard,
    /// The anytime RRT* sample budget.
    #[arg(long, default_value_t = DEMO_SAMPLES)]
    samples: usize,
}

pub fn run(a: DemosArgs) -> Result<()> {
    let set = ProblemSet::open(&a.set)?;
    let started = std::time::Instant::now();
    let s = run_demos(
        &set,
        DemoOptions {
            shard: a.shard,
            samples: a.samples,
        },
    )?;
    eprintln!(
        "demos: {} workspaces computed, {} already done; {} paths written, {} scenarios replaced; {:.1} s",
        s.computed,
        s.skipped,
        s.demos,
        s.replaced,
        started.elapsed().as_secs_f64()
    );
    Ok(())
}

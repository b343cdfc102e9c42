//! `silrrt certify`: solvability certificates for every problem of a set.

use anyhow::Result;
use silrrt::certify::{DEFAULT_CERTIFY_SAMPLES, certify_set};
use silrrt::generate::{ProblemSet, Shard};
use std::path::PathBuf;

/// Arguments of `silrrt certify`.
#[derive(clap::Args, Debug)]
pub struct CertifyArgs {
    /// The problem set folder (any set from `silrrt generate`).
    #[arg(long)]
    set: PathBuf,
    /// Do only share K of N (1-based).
    #[arg(long, default_value = "1/1")]
    shard: Shard,
    /// Sample cap of each certifying run (BiRRT*, then RRT-Connect).
    #[arg(long, default_value_t = DEFAULT_CERTIFY_SAMPLES)]
    samples: usize,
}

pub fn run(a: CertifyArgs) -> Result<()> {
    super::common::check_at_least_one("--samples", Some(a.samples))?;
    let set = ProblemSet::open(&a.set)?;
    let started = std::time::Instant::now();
    let s = certify_set(&set, a.samples, a.shard)?;
    eprintln!(
        "certify: {} workspaces certified, {} already done; {} problems certified, {} not; {:.1} s",
        s.workspaces_done,
        s.workspaces_skipped,
        s.certified,
        s.uncertified,
        started.elapsed().as_secs_f64()
    );
    Ok(())
}

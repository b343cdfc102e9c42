//! `silrrt generate`.

use super::args::named;
use anyhow::Result;
use silrrt::generate::set::generate_set;
use silrrt::generate::{Env, SetKind, Shard};
use std::path::PathBuf;

/// Arguments of `silrrt generate`.
#[derive(clap::Args, Debug)]
pub struct GenerateArgs {
    /// The environment.
    #[arg(long, value_parser = named::<Env>())]
    env: Env,
    /// The set (sizes and seed from docs/protocol.md §2).
    #[arg(long, value_parser = named::<SetKind>())]
    set: SetKind,
    /// Output folder.
    #[arg(long)]
    out: PathBuf,
    /// Write only share K of N (1-based), e.g. `--shard 3/8`.
    #[arg(long, default_value = "1/1")]
    shard: Shard,
    /// Override the number of workspaces (a smaller set for quick runs).
    #[arg(long)]
    workspaces: Option<usize>,
    /// Override the number of scenarios per workspace.
    #[arg(long)]
    scenarios: Option<usize>,
}

pub fn run(a: GenerateArgs) -> Result<()> {
    let mut spec = a.set.spec();
    if let Some(w) = a.workspaces {
        spec.workspaces = w;
    }
    if let Some(s) = a.scenarios {
        anyhow::ensure!(
            s <= 100,
            "--scenarios is at most 100 (scene files are numbered 00-99)"
        );
        spec.scenarios = s;
    }
    let written = generate_set(&a.out, a.env, a.set, spec, a.shard)?;
    eprintln!(
        "wrote {} workspaces x {} scenarios ({} {}) to {}",
        written.len(),
        spec.scenarios,
        a.env.name(),
        a.set.name(),
        a.out.display()
    );
    Ok(())
}

//! Pieces the training commands (`train`, `wsil`, `train-mpnet`) share:
//! the loop options, opening the data set and the provenance file.

use super::args::named;
use anyhow::{Context, Result};
use silrrt::generate::{Env, ProblemSet};
use silrrt::model::BackendKind;
use silrrt::model::probe::Workload;
use silrrt::train::TrainOptions;
use std::path::Path;

/// The environment, the train set and the output folder of a supervised
/// training command (`train`, `train-mpnet`).
#[derive(clap::Args, Debug, Clone)]
pub struct RunFolders {
    /// The environment (must match the data set).
    #[arg(long, value_parser = named::<Env>())]
    pub env: Env,
    /// A train set with demonstrations (`silrrt generate` then `silrrt demos`).
    #[arg(long)]
    pub data: std::path::PathBuf,
    /// Output model folder, e.g. assets/models/2d (or assets/models/2d-mpnet).
    #[arg(long)]
    pub out: std::path::PathBuf,
}

/// The folders of a run that starts from a model (`wsil`, `dagger`).
#[derive(clap::Args, Debug)]
pub struct FineTuneFolders {
    /// The environment (must match the model and the data set).
    #[arg(long, value_parser = named::<Env>())]
    pub env: Env,
    /// The model to start from, e.g. assets/models/2d.
    #[arg(long)]
    pub model: std::path::PathBuf,
    /// A train set with demonstrations: they stay in the training data, and
    /// its scenarios are where the run plans.
    #[arg(long)]
    pub data: std::path::PathBuf,
    /// Output model folder, e.g. assets/models/2d-wsil.
    #[arg(long)]
    pub out: std::path::PathBuf,
}

impl FineTuneFolders {
    /// Writes `out/provenance.json` of a run from `model`: the base model and
    /// its command, the data and its checksum, then `fields`.
    pub fn write_provenance(
        &self,
        seed: u64,
        checksum: &str,
        fields: serde_json::Value,
    ) -> Result<()> {
        let base = std::fs::read_to_string(self.model.join("provenance.json"))
            .ok()
            .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok());
        let mut v = serde_json::json!({
            "env": self.env.name(),
            "seed": seed,
            "base_model": self.model.display().to_string(),
            "base_model_command": base.as_ref().and_then(|v| v.get("command")).cloned(),
            "data": self.data.display().to_string(),
            "data_checksum_sha256": checksum,
        });
        if let (Some(obj), serde_json::Value::Object(extra)) = (v.as_object_mut(), fields) {
            obj.extend(extra);
        }
        write_provenance(&self.out, v)
    }
}

/// Options of every training loop.
#[derive(clap::Args, Debug, Clone)]
pub struct LoopArgs {
    /// Iterations (default: 5000; `dagger`: 1000 per round).
    #[arg(long)]
    pub iterations: Option<usize>,
    /// Seed of initial weights, episodes and batches.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Backend (`auto`: wgpu on a hardware GPU, else the CPU).
    #[arg(long, value_parser = named::<BackendKind>(), default_value = "auto")]
    pub backend: BackendKind,
    /// Batch size.
    #[arg(long, default_value_t = TrainOptions::default().batch)]
    pub batch: usize,
    /// Distinct workspaces per batch (each cloud encoded once per batch).
    #[arg(long, default_value_t = TrainOptions::default().clouds_per_batch)]
    pub clouds_per_batch: usize,
    /// Adam learning rate.
    #[arg(long, default_value_t = TrainOptions::default().learning_rate)]
    pub learning_rate: f64,
    /// Checkpoint every N iterations.
    #[arg(long, default_value_t = TrainOptions::default().checkpoint_every)]
    pub checkpoint_every: usize,
}

impl LoopArgs {
    /// Refuses sizes a loop cannot run with.
    pub fn check(&self) -> Result<()> {
        anyhow::ensure!(
            self.iterations != Some(0) && self.batch > 0 && self.checkpoint_every > 0,
            "--iterations, --batch and --checkpoint-every must be positive"
        );
        anyhow::ensure!(
            self.learning_rate.is_finite() && self.learning_rate > 0.0,
            "--learning-rate must be a positive number, got {}",
            self.learning_rate
        );
        Ok(())
    }

    /// The iterations asked for, or `default`.
    pub fn iterations_or(&self, default: usize) -> usize {
        self.iterations.unwrap_or(default)
    }

    /// The checked options of a supervised loop (`train`, `train-mpnet`).
    pub fn train_options(&self) -> Result<TrainOptions> {
        self.check()?;
        Ok(TrainOptions {
            iterations: self.iterations_or(TrainOptions::default().iterations),
            seed: self.seed,
            batch: self.batch,
            clouds_per_batch: self.clouds_per_batch.max(1),
            learning_rate: self.learning_rate,
            checkpoint_every: self.checkpoint_every,
            backend: {
                log_backend(self.backend, Workload::Training);
                self.backend.resolve_for(Workload::Training)
            },
            ..TrainOptions::default()
        })
    }
}

impl RunFolders {
    /// Writes the provenance of a supervised run on these folders into the
    /// output folder: what `train` and `train-mpnet` both record beside the
    /// weights.
    pub fn write_supervised_provenance(
        &self,
        opts: &TrainOptions,
        also_data: &[std::path::PathBuf],
        checksum: &str,
        paths: usize,
        report: &impl serde::Serialize,
    ) -> Result<()> {
        write_provenance(
            &self.out,
            serde_json::json!({
                "env": self.env.name(),
                "seed": opts.seed,
                "data": self.data.display().to_string(),
                "also_data": also_data.iter().map(|p| p.display().to_string()).collect::<Vec<_>>(),
                "data_checksum_sha256": checksum,
                "data_paths": paths,
                "options": opts,
                "report": report,
            }),
        )
    }
}

/// The train sets a supervised loop reads beside `--data`, and how its
/// batches weigh them: the flags `train` and `dagger` share.
#[derive(clap::Args, Debug)]
pub struct TrainSets {
    /// More train sets of the same environment whose demonstrations join
    /// --data's (for example `--also-data data/sets/2d-train-hard`).
    #[arg(long)]
    pub also_data: Vec<std::path::PathBuf>,
    /// How often each train set gives a batch's clouds, relative to the
    /// others: one weight per set, --data's first, then each --also-data's,
    /// e.g. `--set-weights 1,1,2` (default: every workspace equally likely,
    /// so a set with many workspaces crowds out one with few).
    #[arg(long, value_delimiter = ',')]
    pub set_weights: Vec<f64>,
}

impl TrainSets {
    /// `data` and the `--also-data` sets, each checked to be for `env`,
    /// and the checked `--set-weights` (`None` when not given).
    pub fn open(&self, data: &Path, env: Env) -> Result<(Vec<ProblemSet>, Option<Vec<f64>>)> {
        let mut sets = vec![open_set(data, env)?];
        for dir in &self.also_data {
            sets.push(open_set(dir, env)?);
        }
        let weights = (!self.set_weights.is_empty()).then(|| self.set_weights.clone());
        if let Some(w) = &weights {
            silrrt::train::data::check_set_weights(w, sets.len())
                .map_err(|e| anyhow::anyhow!("--set-weights: {e}"))?;
        }
        Ok((sets, weights))
    }
}

/// Checks a `--waypoint-spacing`: finite and not negative (0 means "as
/// recorded"), returned as the option the training loops take.
pub fn waypoint_spacing(spacing: f64) -> Result<Option<f64>> {
    anyhow::ensure!(
        spacing.is_finite() && spacing >= 0.0,
        "--waypoint-spacing must be a number >= 0 (0: as recorded), got {spacing}"
    );
    Ok((spacing > 0.0).then_some(spacing))
}

/// Checks a count flag that must be at least 1 when given (`--extend-steps`,
/// `--max-samples`, ...); the error names `flag`.
pub fn check_at_least_one(flag: &str, value: Option<usize>) -> Result<()> {
    anyhow::ensure!(value != Some(0), "{flag} must be at least 1, got 0");
    Ok(())
}

/// Opens a train set and checks that it is for `env`.
pub fn open_set(data: &Path, env: Env) -> Result<ProblemSet> {
    let set = ProblemSet::open(data)?;
    anyhow::ensure!(
        set.manifest.env == env,
        "{}: the set is for `{}`, --env says `{}`",
        data.display(),
        set.manifest.env.name(),
        env.name()
    );
    Ok(set)
}

/// The command line as the user typed it, with the binary called `silrrt`.
pub fn command_line() -> String {
    std::iter::once("silrrt".to_string())
        .chain(std::env::args().skip(1))
        .collect::<Vec<_>>()
        .join(" ")
}

/// Writes `out/provenance.json`: the command line and version, then `fields`.
pub fn write_provenance(out: &Path, fields: serde_json::Value) -> Result<()> {
    let mut v = serde_json::json!({
        "command": command_line(),
        "silrrt_version": env!("CARGO_PKG_VERSION"),
        "test": serde_json::Value::Null,
    });
    if let (Some(obj), serde_json::Value::Object(extra)) = (v.as_object_mut(), fields) {
        obj.extend(extra);
    }
    let p = out.join("provenance.json");
    silrrt::io::write_json_atomic(&p, &v).with_context(|| format!("writing {}", p.display()))
}

/// Prints what `--backend auto` measured for `workload`, when it measured
/// anything (a hardware adapter is present), on stderr.
pub fn log_backend(kind: BackendKind, workload: Workload) {
    if let Some(line) = kind.probe_report(workload) {
        eprintln!("{line}");
    }
}

//! `silrrt dagger`: failure-driven data (DAgger-style rounds of planning,
//! expert labelling and fine-tuning; see docs/learned-sampler.md).

use super::args::{named, training_bar};
use super::common::{LoopArgs, open_set, write_provenance};
use anyhow::Result;
use silrrt::generate::Env;
use silrrt::train::dagger::{DaggerOptions, DaggerRound, DaggerWatcher, dagger};
use std::path::PathBuf;

/// Arguments of `silrrt dagger`.
#[derive(clap::Args, Debug)]
pub struct DaggerArgs {
    /// The environment (must match the model and the data sets).
    #[arg(long, value_parser = named::<Env>())]
    env: Env,
    /// The model to start from, e.g. assets/models/2d.
    #[arg(long)]
    model: PathBuf,
    /// A train set with demonstrations: its problems are planned and its
    /// demonstrations stay in the training data.
    #[arg(long)]
    data: PathBuf,
    /// More train sets of the same environment (for example a hard one).
    #[arg(long)]
    also_data: Vec<PathBuf>,
    /// Output model folder; rounds are kept under OUT/dagger/.
    #[arg(long)]
    out: PathBuf,
    /// Fine-tuning per round (`--iterations` is per round).
    #[command(flatten)]
    looping: LoopArgs,
    /// Rounds of plan, label, fine-tune.
    #[arg(long, default_value_t = DaggerOptions::default().rounds)]
    rounds: usize,
    /// Train problems SIL-RRT* tries per round.
    #[arg(long, default_value_t = DaggerOptions::default().problems)]
    problems: usize,
    /// SIL-RRT*'s sample cap on them.
    #[arg(long, default_value_t = DaggerOptions::default().cap)]
    cap: usize,
    /// Keep a solved problem too when it took at least this many samples.
    #[arg(long, default_value_t = DaggerOptions::default().slow_samples)]
    slow_samples: usize,
    /// The expert's budget (anytime BiRRT* samples).
    #[arg(long, default_value_t = DaggerOptions::default().expert_samples)]
    expert_samples: usize,
    /// Copies of each label in the training buffer.
    #[arg(long, default_value_t = DaggerOptions::default().label_copies)]
    label_copies: usize,
}

pub fn run(a: DaggerArgs) -> Result<()> {
    let mut sets = vec![open_set(&a.data, a.env)?];
    for dir in &a.also_data {
        sets.push(open_set(dir, a.env)?);
    }
    anyhow::ensure!(
        a.rounds > 0 && a.problems > 0 && a.cap > 0 && a.expert_samples > 0 && a.label_copies > 0,
        "--rounds, --problems, --cap, --expert-samples and --label-copies must be positive"
    );
    let train = silrrt::train::TrainOptions {
        iterations: a
            .looping
            .iterations_or(DaggerOptions::default().train.iterations),
        ..a.looping.train_options()?
    };
    let opts = DaggerOptions {
        rounds: a.rounds,
        problems: a.problems,
        cap: a.cap,
        slow_samples: a.slow_samples,
        expert_samples: a.expert_samples,
        label_copies: a.label_copies,
        train,
    };
    let mut watcher = Watcher {
        bar: None,
        iterations: opts.train.iterations,
    };
    let report = dagger(&sets, &a.model, &a.out, &opts, &mut watcher)?;
    if let Some(bar) = watcher.bar.take() {
        bar.finish();
    }
    let base_provenance = std::fs::read_to_string(a.model.join("provenance.json"))
        .ok()
        .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok());
    write_provenance(
        &a.out,
        serde_json::json!({
            "env": a.env.name(),
            "seed": opts.train.seed,
            "base_model": a.model.display().to_string(),
            "base_model_command": base_provenance.as_ref().and_then(|v| v.get("command")).cloned(),
            "data": a.data.display().to_string(),
            "also_data": a.also_data.iter().map(|p| p.display().to_string()).collect::<Vec<_>>(),
            "data_checksum_sha256": report.data_checksum_sha256,
            "options": opts,
            "report": report,
        }),
    )?;
    eprintln!(
        "DAgger: {} rounds; wrote {}",
        report.rounds.len(),
        a.out.display()
    );
    Ok(())
}

/// Reports each round on stderr and its fine-tuning on a progress bar.
struct Watcher {
    bar: Option<indicatif::ProgressBar>,
    iterations: usize,
}

impl DaggerWatcher for Watcher {
    fn planning(&mut self, round: usize, problems: usize) {
        eprintln!(
            "round {round}: SIL-RRT* on {problems} train problems, expert labels for the hard ones"
        );
    }

    fn training(&mut self, iteration: usize, sampler_loss: f64, estimator_loss: f64) {
        let bar = self
            .bar
            .get_or_insert_with(|| training_bar(self.iterations, "dagger"));
        bar.set_position(iteration as u64);
        bar.set_message(format!("nll {sampler_loss:.3}  mse {estimator_loss:.3}"));
    }

    fn round_done(&mut self, r: &DaggerRound) {
        if let Some(bar) = self.bar.take() {
            bar.finish_and_clear();
        }
        eprintln!(
            "round {}: SIL-RRT* solved {}/{} (median samples {}); {} labels ({} kept problems unsolved by the expert), {} in all; fine-tuned {} iterations, NLL {:.3}",
            r.round,
            r.solved,
            r.tried,
            r.median_samples
                .map_or("-".to_string(), |m| format!("{m:.0}")),
            r.labels,
            r.expert_failed,
            r.labels_total,
            r.train.iterations,
            r.train.sampler_loss
        );
    }
}

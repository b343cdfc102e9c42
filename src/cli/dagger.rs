//! `silrrt dagger`: failure-driven data (DAgger-style rounds of planning,
//! expert labelling and fine-tuning; see docs/learned-sampler.md).

use super::args::training_bar;
use super::common::{FineTuneFolders, LoopArgs, TrainSets};
use anyhow::Result;
use silrrt::train::dagger::{DaggerOptions, DaggerRound, DaggerWatcher, PlanOn, dagger};

/// Arguments of `silrrt dagger`.
#[derive(clap::Args, Debug)]
pub struct DaggerArgs {
    #[command(flatten)]
    folders: FineTuneFolders,
    #[command(flatten)]
    sets: TrainSets,
    /// Fine-tuning per round (`--iterations` is per round).
    #[command(flatten)]
    looping: LoopArgs,
    /// Rounds of plan, label, fine-tune.
    #[arg(long, default_value_t = DaggerOptions::default().rounds)]
    rounds: usize,
    /// Train problems SIL-RRT* tries per round.
    #[arg(long, default_value_t = DaggerOptions::default().problems)]
    problems: usize,
    /// Where those problems come from: `all` (every set's) or `data` (only
    /// --data's; --also-data then only adds demonstrations).
    #[arg(long, default_value_t = DaggerOptions::default().plan_on)]
    plan_on: PlanOn,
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
    let f = &a.folders;
    let (sets, set_weights) = a.sets.open(&f.data, f.env)?;
    anyhow::ensure!(
        a.rounds > 0 && a.problems > 0 && a.cap > 0 && a.expert_samples > 0 && a.label_copies > 0,
        "--rounds, --problems, --cap, --expert-samples and --label-copies must be positive"
    );
    // Fine-tuning keeps the base model's architecture; the options (and so
    // the provenance) say which it is.
    let base = silrrt::model::ModelMeta::read(&f.model)?;
    let train = silrrt::train::TrainOptions {
        iterations: a
            .looping
            .iterations_or(DaggerOptions::default().train.iterations),
        set_weights,
        ..a.looping.train_options()?
    }
    .with_architecture_of(&base.sampler);
    let opts = DaggerOptions {
        rounds: a.rounds,
        problems: a.problems,
        plan_on: a.plan_on,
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
    let report = dagger(&sets, &f.model, &f.out, &opts, &mut watcher)?;
    if let Some(bar) = watcher.bar.take() {
        bar.finish();
    }
    f.write_provenance(
        opts.train.seed,
        &report.data_checksum_sha256,
        serde_json::json!({
            "also_data": a.sets.also_data.iter().map(|p| p.display().to_string()).collect::<Vec<_>>(),
            "options": opts,
            "report": report,
        }),
    )?;
    eprintln!(
        "DAgger: {} rounds; wrote {}",
        report.rounds.len(),
        f.out.display()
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

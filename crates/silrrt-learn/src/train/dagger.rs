//! Failure-driven data, in the manner of DAgger: each round runs SIL-RRT\*
//! with the current model on train problems, keeps those it fails or needs
//! many samples for, labels them with an expert's path (anytime BiRRT\* with
//! a large budget, else RRT-Connect's first path with the same budget, each
//! checked by the independent validator), adds the labels to the training
//! data and fine-tunes the model on all of it.
//!
//! The problems come from every workspace of the chosen sets, including
//! those where no demonstration succeeded (the mazes of a hard set): that is
//! where labels are worth most.
//!
//! On disk, under the output folder:
//! - `dagger/labels-N.json`: round N's labelled problems (written before its
//!   training, so a killed round does not plan them again);
//! - `dagger/round-N/`: round N's model (its training checkpoints and
//!   resumes like `train`), with `round.json` once the round is done;
//! - the folder itself: the last round's model.
//!
//! A rerun skips finished rounds and resumes the one that was interrupted.

use super::buffer::{BufferedPath, PathSource};
use super::data::TrainingData;
use super::{OnIteration, TrainError, TrainOptions, TrainReport, io_err, train_data};
use crate::model::Models;
use crate::model::probe::Workload;
use crate::registry::{self, Learned, PlannerKind};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use silrrt_core::certify::plan_validated;
use silrrt_core::config::Config;
use silrrt_core::generate::ProblemSet;
use silrrt_core::generate::set::read_json;
use silrrt_core::io::write_json_atomic;
use silrrt_core::planner::{PlanSettings, bidir};
use std::path::{Path, PathBuf};

/// Which of the training sets a round draws its problems from.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PlanOn {
    /// Every set's problems (the first runs planned this way).
    #[default]
    All,
    /// Only the first set's (`--data`'s); the others only add their
    /// demonstrations, for example planning on a hard set while the
    /// random-clutter set's demonstrations stay in the training data.
    Data,
}

impl std::fmt::Display for PlanOn {
    /// As the `--plan-on` flag spells it.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            PlanOn::All => "all",
            PlanOn::Data => "data",
        })
    }
}

impl std::str::FromStr for PlanOn {
    type Err = String;

    /// `all` or `data`, as the `--plan-on` flag takes them.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "all" => Ok(PlanOn::All),
            "data" => Ok(PlanOn::Data),
            _ => Err(format!("expected all or data, got {s:?}")),
        }
    }
}

/// Options of a DAgger run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DaggerOptions {
    /// Rounds of plan, label, fine-tune.
    pub rounds: usize,
    /// Train problems SIL-RRT\* tries per round (drawn without replacement).
    pub problems: usize,
    /// Which sets those problems come from.
    #[serde(default)]
    pub plan_on: PlanOn,
    /// SIL-RRT\*'s sample cap on them.
    pub cap: usize,
    /// A solved problem that took at least this many samples is kept too.
    pub slow_samples: usize,
    /// The expert's budget: anytime BiRRT\* samples.
    pub expert_samples: usize,
    /// Each label enters the buffer this many times, so that the few hard
    /// problems are not drowned by the thousands of easy demonstrations.
    pub label_copies: usize,
    /// Fine-tuning per round; its `iterations` are per round, and each
    /// round's seed is `seed + round`.
    pub train: TrainOptions,
}

impl Default for DaggerOptions {
    fn default() -> Self {
        DaggerOptions {
            rounds: 3,
            problems: 300,
            plan_on: PlanOn::All,
            cap: 500,
            slow_samples: 100,
            expert_samples: 5000,
            label_copies: 4,
            train: TrainOptions {
                iterations: 1000,
                ..TrainOptions::default()
            },
        }
    }
}

/// One labelled problem: where it is and the expert's path.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Label {
    /// Which of the training sets (0: the first).
    pub set: usize,
    /// The workspace in that set.
    pub workspace: usize,
    /// The scenario in that workspace.
    pub scenario: usize,
    /// Whether SIL-RRT\* failed it (else it was slow).
    pub sil_failed: bool,
    /// SIL-RRT\*'s samples.
    pub sil_samples: usize,
    /// The expert's path and its cost.
    pub path: Vec<Config>,
    /// The path's cost.
    pub cost: f64,
}

/// `dagger/labels-N.json`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RoundLabels {
    /// The round (1-based).
    pub round: usize,
    /// Problems tried.
    pub tried: usize,
    /// Of them, solved by SIL-RRT\* within the cap.
    pub solved: usize,
    /// Median samples of the solved ones.
    pub median_samples: Option<f64>,
    /// Kept problems the expert could not solve either (not labelled).
    pub expert_failed: usize,
    /// The labels.
    pub labels: Vec<Label>,
}

/// What one round did (`dagger/round-N/round.json`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DaggerRound {
    /// The round (1-based).
    pub round: usize,
    /// Problems tried, solved and kept by SIL-RRT\*'s run of the round.
    pub tried: usize,
    /// Solved within the cap.
    pub solved: usize,
    /// Median samples of the solved ones.
    pub median_samples: Option<f64>,
    /// Labels the round added.
    pub labels: usize,
    /// Kept problems the expert could not solve either.
    pub expert_failed: usize,
    /// Labels in the buffer after the round, all rounds together.
    pub labels_total: usize,
    /// The round's fine-tuning.
    pub train: TrainReport,
}

/// A finished run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DaggerReport {
    /// Every round, in order.
    pub rounds: Vec<DaggerRound>,
    /// The training data's checksum before any label.
    pub data_checksum_sha256: String,
}

/// Called with each round's result as it finishes, and with training progress.
pub trait DaggerWatcher {
    /// A round is about to plan (`round` is 1-based).
    fn planning(&mut self, round: usize, problems: usize);
    /// Fine-tuning progress: iteration and losses.
    fn training(&mut self, iteration: usize, sampler_loss: f64, estimator_loss: f64);
    /// A round finished.
    fn round_done(&mut self, round: &DaggerRound);
}

fn round_dir(out: &Path, round: usize) -> PathBuf {
    out.join("dagger").join(format!("round-{round}"))
}

fn labels_path(out: &Path, round: usize) -> PathBuf {
    out.join("dagger").join(format!("labels-{round}.json"))
}

/// Runs DAgger from the model in `base` on the train sets `sets`, writing
/// the final model into `out`.
pub fn dagger(
    sets: &[ProblemSet],
    base: &Path,
    out: &Path,
    opts: &DaggerOptions,
    watcher: &mut dyn DaggerWatcher,
) -> Result<DaggerReport, TrainError> {
    let base_data = TrainingData::load_many(sets)?;
    let checksum = super::data_checksum(sets)?;
    let problems = plan_problems(sets, &base_data, opts.plan_on);
    std::fs::create_dir_all(out.join("dagger")).map_err(io_err(out))?;
    let mut labels: Vec<Label> = Vec::new();
    let mut rounds = Vec::new();
    let mut current = base.to_path_buf();
    for round in 1..=opts.rounds {
        let dir = round_dir(out, round);
        let done = dir.join("round.json");
        let labels_file = labels_path(out, round);
        let collected: RoundLabels = match read_json(&labels_file) {
            Ok(l) => l,
            Err(_) => {
                watcher.planning(round, opts.problems.min(problems.len()));
                let device = opts.train.backend.device();
                let model = Models::load(&current, &device)?;
                let l = collect(sets, &problems, &model, &device, opts, round);
                write_json_atomic(&labels_file, &l).map_err(io_err(&labels_file))?;
                l
            }
        };
        labels.extend(collected.labels.iter().cloned());
        if let Ok(r) = read_json::<DaggerRound>(&done) {
            watcher.round_done(&r);
            rounds.push(r);
            current = dir;
            continue;
        }
        let mut data = base_data.clone();
        data.add_paths(label_paths(&labels, &data, opts.label_copies));
        let label_sum = silrrt_core::io::sha256_hex(
            serde_json::to_string(&labels)
                .unwrap_or_default()
                .as_bytes(),
        );
        let round_opts = TrainOptions {
            seed: opts.train.seed + round as u64,
            ..opts.train.clone()
        };
        let mut on_it = |it: usize, s: f64, e: f64| watcher.training(it, s, e);
        let on_it: OnIteration<'_> = &mut on_it;
        let train = train_data(
            data,
            &format!("{checksum}+{label_sum}"),
            Some(&current),
            &dir,
            &round_opts,
            on_it,
        )?;
        let r = DaggerRound {
            round,
            tried: collected.tried,
            solved: collected.solved,
            median_samples: collected.median_samples,
            labels: collected.labels.len(),
            expert_failed: collected.expert_failed,
            labels_total: labels.len(),
            train,
        };
        write_json_atomic(&done, &r).map_err(io_err(&done))?;
        watcher.round_done(&r);
        rounds.push(r);
        current = dir;
    }
    let device = opts.train.backend.device_for(Workload::Training);
    Models::load(&current, &device)?.save(out)?;
    Ok(DaggerReport {
        rounds,
        data_checksum_sha256: checksum,
    })
}

/// Every (set, workspace, scenario) of the sets `plan_on` names whose
/// workspace has a cloud in the training data (its demonstrations were run,
/// successful or not).
fn plan_problems(
    sets: &[ProblemSet],
    data: &TrainingData,
    plan_on: PlanOn,
) -> Vec<(usize, usize, usize)> {
    let planned = match plan_on {
        PlanOn::All => sets.len(),
        PlanOn::Data => 1,
    };
    let mut out = Vec::new();
    for (k, set) in sets.iter().enumerate().take(planned) {
        for i in set.present_workspaces() {
            if data.cloud_index(k, i).is_none() {
                continue;
            }
            for j in 0..set.manifest.spec.scenarios {
                out.push((k, i, j));
            }
        }
    }
    out
}

/// Round `round`'s planning and labelling.
fn collect(
    sets: &[ProblemSet],
    problems: &[(usize, usize, usize)],
    model: &Models,
    device: &burn::tensor::Device,
    opts: &DaggerOptions,
    round: usize,
) -> RoundLabels {
    let mut rng = ChaCha8Rng::seed_from_u64(opts.train.seed ^ (0xda66e7 + round as u64));
    let picked =
        rand::seq::index::sample(&mut rng, problems.len(), opts.problems.min(problems.len()));
    // The model's weights are fixed for the round: its plans share one
    // inference cache (latents by scene, the CPU decoder's weights).
    let cache = crate::model::inference_cache::InferenceCache::default();
    let learned = Learned {
        pretrained: Some(model),
        inference_cache: Some(&cache),
        ..Learned::none(device)
    };
    let mut kept = Vec::new();
    let mut solved_samples = Vec::new();
    for idx in picked.iter() {
        let (k, i, j) = problems[idx];
        let Ok(scene) = sets[k].scene(i, j) else {
            continue;
        };
        let settings = PlanSettings {
            max_samples: opts.cap,
            seed: round as u64,
            ..PlanSettings::default()
        };
        let Ok((sil, _)) =
            registry::plan(&scene, PlannerKind::SilRrtStar, &settings, Some(&learned))
        else {
            continue;
        };
        if sil.solved {
            solved_samples.push(sil.samples as f64);
            if sil.samples < opts.slow_samples {
                continue;
            }
        }
        kept.push((k, i, j, scene, sil.solved, sil.samples));
    }
    // The experts are independent of each other and of the model: in
    // parallel, each with the round's seed, so the labels do not depend on
    // the thread count.
    use rayon::prelude::*;
    let experts: Vec<_> = kept
        .into_par_iter()
        .map(|(k, i, j, scene, sil_solved, sil_samples)| {
            expert_path(&scene, opts.expert_samples, round as u64).map(|(path, cost)| Label {
                set: k,
                workspace: i,
                scenario: j,
                sil_failed: !sil_solved,
                sil_samples,
                path,
                cost,
            })
        })
        .collect();
    let expert_failed = experts.iter().filter(|e| e.is_none()).count();
    let labels: Vec<Label> = experts.into_iter().flatten().collect();
    let solved = solved_samples.len();
    RoundLabels {
        round,
        tried: picked.len(),
        solved,
        median_samples: median(&mut solved_samples),
        expert_failed,
        labels,
    }
}

/// The expert: anytime BiRRT\* with `samples`, else RRT-Connect's first
/// path with the same cap (it gets through mazes and pockets that BiRRT\*'s
/// one-step extensions do not); a path only if the validator accepts it.
fn expert_path(
    scene: &silrrt_core::scene::Scene,
    samples: usize,
    seed: u64,
) -> Option<(Vec<Config>, f64)> {
    let anytime = PlanSettings {
        max_samples: samples,
        anytime: true,
        seed,
        ..PlanSettings::default()
    };
    let first = PlanSettings {
        anytime: false,
        ..anytime.clone()
    };
    plan_validated(scene, &bidir::BiRrtStar, &anytime)
        .or_else(|| plan_validated(scene, &bidir::RrtConnect, &first))
        .map(|out| (out.path, out.cost.unwrap_or(f64::NAN)))
}

/// The buffer entries of `labels`, `copies` of each.
fn label_paths(labels: &[Label], data: &TrainingData, copies: usize) -> Vec<BufferedPath> {
    let mut out = Vec::new();
    for l in labels {
        let Some(ws) = data.cloud_index(l.set, l.workspace) else {
            continue;
        };
        for _ in 0..copies.max(1) {
            out.push(BufferedPath {
                workspace: ws,
                path: l.path.clone(),
                cost: l.cost,
                source: PathSource::Demo,
            });
        }
    }
    out
}

fn median(v: &mut [f64]) -> Option<f64> {
    if v.is_empty() {
        return None;
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    Some(if n % 2 == 1 {
        v[n / 2]
    } else {
        (v[n / 2 - 1] + v[n / 2]) / 2.0
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::train::data::test_sets;
    use silrrt_core::generate::SetKind;

    #[test]
    fn problems_come_from_the_named_sets_and_from_workspaces_without_demonstrations() {
        let dir = tempfile::tempdir().unwrap();
        let mut sets = Vec::new();
        for (name, kind) in [("hard", SetKind::TrainHard), ("plain", SetKind::Train)] {
            sets.push(test_sets::with_demos(&dir.path().join(name), kind, 2, 3));
        }
        // The hard set's workspace 1 got no demonstration at all.
        test_sets::clear_demos(&sets[0], 1);
        let data = TrainingData::load_many(&sets).unwrap();

        let all = plan_problems(&sets, &data, PlanOn::All);
        assert_eq!(all.len(), 12);
        assert!(all.iter().any(|p| p.0 == 1));
        let hard = plan_problems(&sets, &data, PlanOn::Data);
        assert_eq!(hard.len(), 6);
        assert!(hard.iter().all(|p| p.0 == 0));
        assert_eq!(hard.iter().filter(|p| p.1 == 1).count(), 3);
        assert_eq!("data".parse::<PlanOn>(), Ok(PlanOn::Data));
        assert!("some".parse::<PlanOn>().is_err());
    }
}

//! Running planners over a problem set and summarising the results in the
//! paper's layout (docs/protocol.md §3): success rate; samples, path length and time
//! as mean ± std over successful plans, with median and p90; collision checks.

use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use silrrt_core::generate::ProblemSet;
use silrrt_core::generate::set::SetError;
use silrrt_core::planner::PlanSettings;

pub mod budget;
pub mod certified;
pub mod clock;
pub mod csv;
pub mod lineup;
pub mod ompl_log;
pub mod optimum;
pub mod paired;
pub mod paper;
pub mod scenes;

pub use silrrt_learn::registry::{Combination, Learned, PlannerKind};

/// One plan to run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Job {
    /// Workspace index.
    pub workspace: usize,
    /// Scenario index.
    pub scenario: usize,
    /// The planner and its sampler.
    pub planner: Combination,
    /// Plan seed.
    pub seed: u64,
}

/// Every (workspace, scenario, planner, seed) of `set`, problem by problem
/// ([`problem_jobs`]); `workspaces` limits them to the first N workspaces
/// present.
pub fn jobs(
    set: &ProblemSet,
    planners: &[Combination],
    seeds: &[u64],
    workspaces: Option<usize>,
) -> Vec<Job> {
    let mut present = set.present_workspaces();
    if let Some(n) = workspaces {
        present.truncate(n);
    }
    let scenarios = set.manifest.spec.scenarios;
    let problems = present
        .iter()
        .flat_map(|&w| (0..scenarios).map(move |s| (w, s)));
    problem_jobs(problems, planners, seeds)
}

/// The jobs of `problems` (workspace, scenario), problem by problem: each
/// planner's seeds in turn, the planners' order turned by one from each
/// problem to the next.
///
/// Why turned: a plan that follows another on the same problem finds its
/// memory warm and runs a few percent faster, most on short plans, so a
/// fixed order would favour the planners listed later in every
/// problem-by-problem comparison. Turning it lets each planner go first on
/// an equal share of the problems.
pub fn problem_jobs(
    problems: impl IntoIterator<Item = (usize, usize)>,
    planners: &[Combination],
    seeds: &[u64],
) -> Vec<Job> {
    let mut out = Vec::new();
    for (i, (workspace, scenario)) in problems.into_iter().enumerate() {
        for k in 0..planners.len() {
            let planner = planners[(i + k) % planners.len()];
            for &seed in seeds {
                out.push(Job {
                    workspace,
                    scenario,
                    planner,
                    seed,
                });
            }
        }
    }
    out
}

/// A record with the given identity and outcome and placeholder costs, for
/// the unit tests of the tables built from records.
#[cfg(test)]
pub(crate) fn test_record(
    planner: &str,
    (workspace, scenario, seed): (usize, usize, u64),
    solved: bool,
    samples: usize,
) -> PlanRecord {
    PlanRecord {
        planner: planner.into(),
        workspace,
        scenario,
        seed,
        solved,
        samples,
        cost: 1.0,
        time_ms: 0.1,
        collision_checks: 1,
        nodes: 2,
        encode_ms: 0.0,
        decode_ms: 0.0,
        decodes: 0,
        reused_draws: 0,
        correct: solved.then_some(true),
        progress: Vec::new(),
    }
}

/// The planners of `records`, in the order they first appear.
pub fn planner_names(records: &[PlanRecord]) -> Vec<&str> {
    let mut names: Vec<&str> = Vec::new();
    for r in records {
        if !names.contains(&r.planner.as_str()) {
            names.push(&r.planner);
        }
    }
    names
}

/// One plan's result: one CSV row.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlanRecord {
    /// The planner.
    pub planner: String,
    /// Workspace index.
    pub workspace: usize,
    /// Scenario index.
    pub scenario: usize,
    /// Plan seed.
    pub seed: u64,
    /// Whether it solved.
    pub solved: bool,
    /// Samples drawn.
    pub samples: usize,
    /// Path cost (NaN when unsolved).
    pub cost: f64,
    /// Wall time, ms.
    pub time_ms: f64,
    /// Collision checks.
    pub collision_checks: u64,
    /// Nodes in all trees.
    pub nodes: usize,
    /// Encoder time, ms (learned planners).
    pub encode_ms: f64,
    /// Decoder time in all, ms (learned planners).
    pub decode_ms: f64,
    /// Decoder calls.
    pub decodes: u32,
    /// Learned draws that re-sampled a tree's cached mixture instead of
    /// calling the decoder (records written before this field read as 0).
    #[serde(default)]
    pub reused_draws: u32,
    /// Whether the independent validator (`validate_path`, at the
    /// certificates' resolution) accepts the solved path: `None` for an
    /// unsolved plan and for records written before this field.
    #[serde(default)]
    pub correct: Option<bool>,
    /// (ms since the plan started, best cost) at each new best solution
    /// (one entry for a first-solution run; empty when unsolved).
    #[serde(default)]
    pub progress: Vec<(f64, f64)>,
}

/// Departures from docs/protocol.md §3's settings that `silrrt evaluate` can ask
/// for, to study a model beyond the benchmark's rules. The default changes
/// nothing, which is what the benchmark uses.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PlanOverrides {
    /// Replaces the bidirectional planners'
    /// [`PlanSettings::extend_steps`] (`None`: each planner's default).
    pub extend_steps: Option<usize>,
    /// Replaces [`Combination::protocol_cap`] for every planner (`None`: the cap).
    pub max_samples: Option<usize>,
    /// Keep refining until the cap (the anytime planners: RRT\*, BiRRT\*,
    /// SIL-RRT\*); each record's progress is then its cost over time.
    pub anytime: bool,
    /// A wall-clock limit per plan, which also lifts the protocol's cap
    /// unless `max_samples` sets one.
    pub time_limit: Option<std::time::Duration>,
    /// Replaces the bidirectional planners' [`PlanSettings::uniform_first`]
    /// (`None`: each planner's default).
    pub uniform_first: Option<usize>,
}

/// Runs every planner on every scenario of `set` with each seed (see
/// [`run_jobs`]).
pub fn run_plans(
    set: &ProblemSet,
    planners: &[Combination],
    seeds: &[u64],
    learned: Option<&Learned>,
    workspaces: Option<usize>,
    overrides: PlanOverrides,
) -> Result<Vec<PlanRecord>, SetError> {
    let jobs = jobs(set, planners, seeds, workspaces);
    run_jobs(set, &jobs, learned, overrides)
}

/// Runs `jobs` in parallel over the cores, each plan single-threaded, with a
/// progress bar; records come back in the jobs' order. `extend_steps` as in
/// [`run_plans`].
pub fn run_jobs(
    set: &ProblemSet,
    jobs: &[Job],
    learned: Option<&Learned>,
    overrides: PlanOverrides,
) -> Result<Vec<PlanRecord>, SetError> {
    let progress = silrrt_core::progress::start("plans", jobs.len());
    jobs.par_iter()
        .map(|job| {
            let _tick = progress.tick_on_drop();
            run_job(set, job, learned, overrides)
        })
        .collect()
}

fn run_job(
    set: &ProblemSet,
    job: &Job,
    learned: Option<&Learned>,
    overrides: PlanOverrides,
) -> Result<PlanRecord, SetError> {
    let scene = set.scene(job.workspace, job.scenario)?;
    plan_record(&scene, job, learned, overrides).map_err(|message| SetError::Format {
        path: set.dir.display().to_string(),
        message,
    })
}

/// Runs `jobs` on scene files instead of a set: a job's workspace is the
/// index of its scene in `scenes` (its scenario is 0). In parallel, each
/// plan single-threaded, records in the jobs' order; an error names the
/// scene.
pub fn run_scene_jobs(
    scenes: &[silrrt_core::Scene],
    jobs: &[Job],
    learned: Option<&Learned>,
    overrides: PlanOverrides,
) -> Result<Vec<PlanRecord>, String> {
    let progress = silrrt_core::progress::start("plans", jobs.len());
    jobs.par_iter()
        .map(|job| {
            let _tick = progress.tick_on_drop();
            let scene = scenes
                .get(job.workspace)
                .ok_or_else(|| format!("no scene {}", job.workspace))?;
            plan_record(scene, job, learned, overrides).map_err(|e| format!("{}: {e}", scene.name))
        })
        .collect()
}

/// One plan of `job` on `scene`, audited by the independent validator.
fn plan_record(
    scene: &silrrt_core::Scene,
    job: &Job,
    learned: Option<&Learned>,
    overrides: PlanOverrides,
) -> Result<PlanRecord, String> {
    let settings = PlanSettings {
        max_samples: overrides
            .max_samples
            .unwrap_or_else(|| job.planner.default_cap(&scene.robot, overrides.time_limit)),
        time_limit: overrides.time_limit,
        uniform_first: overrides.uniform_first,
        seed: job.seed,
        extend_steps: overrides.extend_steps,
        anytime: overrides.anytime,
        fallback: job
            .planner
            .sampler
            .fallback(silrrt_core::planner::sampler::DEFAULT_BRIDGE_SIGMA),
        ..PlanSettings::default()
    };
    let (out, timing) =
        silrrt_learn::registry::plan_combination(scene, &job.planner, &settings, learned)
            .map_err(|e| e.to_string())?;
    let mut record = PlanRecord::of(job, &out, timing);
    // Audited after the plan, so the time above does not include it.
    record.correct = out.solved.then(|| {
        use silrrt_core::planner::validate::{planner_resolution, validate_path};
        validate_path(scene, &out.path, planner_resolution(scene)).is_ok()
    });
    Ok(record)
}

impl PlanRecord {
    /// The record of `job`'s outcome.
    pub fn of(
        job: &Job,
        out: &silrrt_core::planner::PlanOutcome,
        timing: silrrt_learn::model::learned_sampler::NetTiming,
    ) -> PlanRecord {
        PlanRecord {
            planner: job.planner.name(),
            workspace: job.workspace,
            scenario: job.scenario,
            seed: job.seed,
            solved: out.solved,
            samples: out.samples,
            cost: out.cost.unwrap_or(f64::NAN),
            time_ms: out.time_ms,
            collision_checks: out.collision_checks,
            nodes: out.nodes,
            encode_ms: timing.encode.as_secs_f64() * 1e3,
            decode_ms: timing.decode.as_secs_f64() * 1e3,
            decodes: timing.decodes,
            reused_draws: timing.reused,
            correct: None,
            progress: out.progress.clone(),
        }
    }
}

/// Mean, std, median and p90 of some values.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Stats {
    /// Mean.
    pub mean: f64,
    /// Population standard deviation.
    pub std: f64,
    /// Median.
    pub median: f64,
    /// 90th percentile (nearest rank).
    pub p90: f64,
}

impl Stats {
    /// Statistics of `v` (all zeros when empty).
    pub fn of(v: &[f64]) -> Stats {
        if v.is_empty() {
            return Stats::default();
        }
        let n = v.len() as f64;
        let mean = v.iter().sum::<f64>() / n;
        let std = (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n).sqrt();
        let mut s = v.to_vec();
        s.sort_by(f64::total_cmp);
        let rank = |q: f64| s[((q * n).ceil() as usize).clamp(1, s.len()) - 1];
        Stats {
            mean,
            std,
            median: rank(0.5),
            p90: rank(0.9),
        }
    }
}

/// One planner's row of the table.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// The planner.
    pub planner: String,
    /// Plans run.
    pub plans: usize,
    /// Fraction solved.
    pub success: f64,
    /// Samples to the first solution (successful plans).
    pub samples: Stats,
    /// Path length (successful plans).
    pub cost: Stats,
    /// Time per plan, ms (successful plans).
    pub time_ms: Stats,
    /// Collision checks per plan (all plans).
    pub collision_checks: f64,
    /// Encoder time per plan, ms (learned planners).
    pub encode_ms: f64,
    /// Decoder time per call, ms (learned planners).
    pub decode_ms_per_call: f64,
    /// The share of learned draws that re-sampled a cached mixture instead
    /// of calling the decoder (0 when there were none).
    pub reused_share: f64,
}

/// Summarises records per planner, in first-seen order.
pub fn summarize(records: &[PlanRecord]) -> Vec<Summary> {
    planner_names(records)
        .into_iter()
        .map(|name| {
            let all: Vec<&PlanRecord> = records.iter().filter(|r| r.planner == name).collect();
            let ok: Vec<&PlanRecord> = all.iter().copied().filter(|r| r.solved).collect();
            let f = |g: fn(&PlanRecord) -> f64| ok.iter().map(|r| g(r)).collect::<Vec<f64>>();
            let decodes: u32 = all.iter().map(|r| r.decodes).sum();
            let reused: u32 = all.iter().map(|r| r.reused_draws).sum();
            Summary {
                planner: name.to_string(),
                plans: all.len(),
                success: ok.len() as f64 / all.len().max(1) as f64,
                samples: Stats::of(&f(|r| r.samples as f64)),
                cost: Stats::of(&f(|r| r.cost)),
                time_ms: Stats::of(&f(|r| r.time_ms)),
                collision_checks: all.iter().map(|r| r.collision_checks as f64).sum::<f64>()
                    / all.len().max(1) as f64,
                encode_ms: all.iter().map(|r| r.encode_ms).sum::<f64>() / all.len().max(1) as f64,
                decode_ms_per_call: all.iter().map(|r| r.decode_ms).sum::<f64>()
                    / decodes.max(1) as f64,
                reused_share: reused as f64 / (decodes + reused).max(1) as f64,
            }
        })
        .collect()
}

/// A Markdown table: the header, its rule, one line per row of cells.
pub fn markdown(header: &[&str], rows: impl IntoIterator<Item = Vec<String>>) -> String {
    let mut s = format!(
        "| {} |\n|{}\n",
        header.join(" | "),
        "---|".repeat(header.len())
    );
    for row in rows {
        s.push_str(&format!("| {} |\n", row.join(" | ")));
    }
    s
}

/// The summaries as a Markdown table.
pub fn markdown_table(rows: &[Summary]) -> String {
    let header = [
        "planner",
        "plans",
        "success",
        "samples (mean ± std, median, p90)",
        "path length (mean ± std)",
        "time ms (mean ± std, median, p90)",
        "collision checks",
    ];
    markdown(
        &header,
        rows.iter().map(|r| {
            vec![
                r.planner.clone(),
                r.plans.to_string(),
                format!("{:.2}%", 100.0 * r.success),
                format!(
                    "{:.2} ± {:.2}, {:.0}, {:.0}",
                    r.samples.mean, r.samples.std, r.samples.median, r.samples.p90
                ),
                format!("{:.2} ± {:.2}", r.cost.mean, r.cost.std),
                format!(
                    "{:.3} ± {:.3}, {:.3}, {:.3}",
                    r.time_ms.mean, r.time_ms.std, r.time_ms.median, r.time_ms.p90
                ),
                format!("{:.0}", r.collision_checks),
            ]
        }),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stats_by_hand() {
        let s = Stats::of(&[1.0, 2.0, 3.0, 4.0, 10.0]);
        assert_eq!(s.mean, 4.0);
        assert_eq!(s.median, 3.0);
        assert_eq!(s.p90, 10.0);
        assert!((s.std - 10f64.sqrt()).abs() < 1e-12);
        assert_eq!(Stats::of(&[]), Stats::default());
    }

    #[test]
    fn each_planner_goes_first_on_an_equal_share_of_the_problems() {
        let planners: Vec<Combination> = ["rrt-connect", "sil-connect", "birrt-star"]
            .iter()
            .map(|n| Combination::from_name(n).unwrap())
            .collect();
        let problems: Vec<(usize, usize)> = (0..6).map(|i| (i / 2, i % 2)).collect();
        let jobs = problem_jobs(problems.iter().copied(), &planners, &[0, 1]);
        assert_eq!(jobs.len(), 6 * 3 * 2);
        for (i, &(workspace, scenario)) in problems.iter().enumerate() {
            let mine = &jobs[i * 6..(i + 1) * 6];
            assert!(
                mine.iter()
                    .all(|j| (j.workspace, j.scenario) == (workspace, scenario))
            );
            // Each planner's seeds in turn, the order turned by one per problem.
            for (k, pair) in mine.chunks(2).enumerate() {
                assert_eq!(pair[0].planner, planners[(i + k) % 3]);
                assert_eq!(pair[1].planner, pair[0].planner);
                assert_eq!((pair[0].seed, pair[1].seed), (0, 1));
            }
        }
        for p in &planners {
            let first = (0..6).filter(|i| jobs[i * 6].planner == *p).count();
            assert_eq!(first, 2, "{}", p.name());
        }
    }
}

//! Demonstrations (docs/protocol.md §2): RRT* run anytime for 2000 samples on every
//! train scenario; its best path is the demonstration. A scenario RRT* cannot
//! solve is replaced by a fresh one from the same workspace.
//!
//! Each workspace's demonstrations go to `ws-NNNN/demos.json`, written
//! atomically when the workspace is done, so a killed run resumes by skipping
//! the workspaces whose file exists and parses.

use crate::config::Config;
use crate::generate::set::{ProblemSet, SetError, Shard, read_json};
use crate::generate::{Purpose, draw_scenario, scenario_regions, stream_rng};
use crate::io::write_json_atomic;
use crate::planner::{PlanSettings, plan_uniform, single};
use rand::RngExt;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// The demonstration planner's sample budget.
pub const DEMO_SAMPLES: usize = 2000;
/// How many replacement scenarios to try before giving up on a slot.
pub const MAX_REPLACEMENTS: usize = 20;

/// One demonstration.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Demo {
    /// The scenario slot in its workspace.
    pub scenario: usize,
    /// 0 for the scenario as generated; n for the n-th replacement.
    pub attempt: usize,
    /// The start (the scene file's, unless replaced).
    pub start: Config,
    /// The goal (the scene file's, unless replaced).
    pub goal: Config,
    /// The best path found, start first.
    pub path: Vec<Config>,
    /// Its cost.
    pub cost: f64,
    /// The planner seed.
    pub seed: u64,
}

/// `ws-NNNN/demos.json`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WorkspaceDemos {
    /// The workspace index.
    pub workspace: usize,
    /// The planner that made them.
    pub planner: String,
    /// Its sample budget.
    pub samples: usize,
    /// One per scenario slot that could be solved.
    pub demos: Vec<Demo>,
}

/// Options of a demonstration run.
#[derive(Clone, Copy, Debug)]
pub struct DemoOptions {
    /// Which workspaces this run does.
    pub shard: Shard,
    /// The anytime RRT* budget.
    pub samples: usize,
}

impl Default for DemoOptions {
    fn default() -> Self {
        DemoOptions {
            shard: Shard::ALL,
            samples: DEMO_SAMPLES,
        }
    }
}

/// What a run did.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct DemoSummary {
    /// Workspaces computed now.
    pub computed: usize,
    /// Workspaces skipped because their demos were already there.
    pub skipped: usize,
    /// Demonstrations written now.
    pub demos: usize,
    /// Scenarios replaced because RRT* failed.
    pub replaced: usize,
}

fn demos_path(set: &ProblemSet, i: usize) -> std::path::PathBuf {
    set.workspace_dir(i).join("demos.json")
}

/// Loads the demonstrations of workspace `i`.
pub fn load_demos(set: &ProblemSet, i: usize) -> Result<WorkspaceDemos, SetError> {
    read_json(&demos_path(set, i))
}

/// Computes demonstrations for every workspace of the shard that lacks them.
pub fn run_demos(set: &ProblemSet, opts: DemoOptions) -> Result<DemoSummary, SetError> {
    let todo: Vec<usize> = set
        .present_workspaces()
        .into_iter()
        .filter(|&i| opts.shard.contains(i))
        .collect();
    let progress = crate::progress::start("demos", todo.len());
    let results: Vec<Result<(bool, usize, usize), SetError>> = todo
        .par_iter()
        .map(|&i| {
            let _tick = progress.tick_on_drop();
            if load_demos(set, i).is_ok() {
                return Ok((false, 0, 0));
            }
            let d = workspace_demos(set, i, opts.samples)?;
            let replaced = d.demos.iter().filter(|d| d.attempt > 0).count();
            let n = d.demos.len();
            let p = demos_path(set, i);
            write_json_atomic(&p, &d).map_err(|error| SetError::Io {
                path: p.display().to_string(),
                error,
            })?;
            Ok((true, n, replaced))
        })
        .collect();
    let mut s = DemoSummary::default();
    for r in results {
        let (done, n, replaced) = r?;
        if done {
            s.computed += 1;
        } else {
            s.skipped += 1;
        }
        s.demos += n;
        s.replaced += replaced;
    }
    Ok(s)
}

/// Runs the demonstrations of one workspace (single-threaded).
pub fn workspace_demos(
    set: &ProblemSet,
    i: usize,
    samples: usize,
) -> Result<WorkspaceDemos, SetError> {
    let spec = set.manifest.spec;
    let mut seeds = stream_rng(spec.base_seed, i, Purpose::DemoSeeds);
    let mut replacements = stream_rng(spec.base_seed, i, Purpose::Replacement);
    let regions = scenario_regions(set.manifest.env, set.manifest.set, &spec, i);
    let mut demos = Vec::with_capacity(spec.scenarios);
    for j in 0..spec.scenarios {
        let mut scene = set.scene(i, j)?;
        for attempt in 0..=MAX_REPLACEMENTS {
            if attempt > 0 {
                let (start, goal) = draw_scenario(&scene, regions.as_ref(), i, &mut replacements)?;
                scene = scene.with_endpoints(start, goal).map_err(|error| {
                    crate::generate::GenerateError::Invalid {
                        workspace: i,
                        error,
                    }
                })?;
            }
            let seed = seeds.random::<u64>();
            let settings = PlanSettings {
                max_samples: samples,
                anytime: true,
                seed,
                ..PlanSettings::default()
            };
            let out = plan_uniform(&scene, &single::RrtStar, &settings);
            if let (true, Some(cost)) = (out.solved, out.cost) {
                demos.push(Demo {
                    scenario: j,
                    attempt,
                    start: scene.start,
                    goal: scene.goal,
                    path: out.path,
                    cost,
                    seed,
                });
                break;
            }
        }
    }
    Ok(WorkspaceDemos {
        workspace: i,
        planner: "rrt-star".to_string(),
        samples,
        demos,
    })
}

//! `silrrt bench`: docs/protocol.md §3 over the test sets, for several planners and
//! environments. Per-plan records go to CSV after every chunk of plans, so a
//! killed run resumes where it stopped; the summary is a Markdown table in
//! the paper's layout, and figures of success rate against sample budget and
//! against wall-clock budget (PNG or SVG).

use super::args::named;
use anyhow::{Context, Result};
use silrrt::certify::certified_problems;
use silrrt::eval::certified::certified_report;
use silrrt::eval::csv::{from_csv, to_csv};
use silrrt::eval::lineup::Lineup;
use silrrt::eval::{Job, PlanRecord, jobs, markdown_table, problem_jobs, run_jobs, summarize};
use silrrt::generate::{Env, ProblemSet, SetKind};
use silrrt::model::BackendKind;
use silrrt::named::Named;
use silrrt::planner::draws::DrawChoice;
use silrrt::registry::{Combination, ModelRole, model_folder};
use silrrt::render::Format;
use std::collections::{HashMap, HashSet};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// `--env`: one environment or all four.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum EnvChoice {
    /// point2d
    #[value(name = "2d")]
    TwoD,
    /// rigid2d
    Rigid,
    /// point3d
    #[value(name = "3d")]
    ThreeD,
    /// snake2d
    Snake,
    /// All four.
    All,
}

impl EnvChoice {
    fn envs(self) -> Vec<Env> {
        match self {
            EnvChoice::TwoD => vec![Env::TwoD],
            EnvChoice::Rigid => vec![Env::Rigid],
            EnvChoice::ThreeD => vec![Env::ThreeD],
            EnvChoice::Snake => vec![Env::Snake],
            EnvChoice::All => Env::ALL.to_vec(),
        }
    }
}

/// Arguments of `silrrt bench`.
#[derive(clap::Args, Debug)]
pub struct BenchArgs {
    /// Environment(s).
    #[arg(long, value_enum, default_value = "all")]
    env: EnvChoice,
    /// Which test set (docs/protocol.md §2).
    #[arg(long, value_parser = named::<SetKind>(), default_value = "test")]
    set: SetKind,
    /// Planners, comma-separated: presets, or ALGORITHM+SAMPLER (e.g.
    /// birrt-star+bridge, rrt-connect+bridge).
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "rrt-star,birrt-star,sil-rrt-star-paper,sil-rrt-star-wsil,sil-rrt-star,mpnet-nr"
    )]
    planners: Vec<String>,
    /// Seeds per problem (0, 1, ...).
    #[arg(long, default_value_t = 3)]
    trials: u64,
    /// Output folder (records.csv, table.md and the figures).
    #[arg(long, default_value = "results/latest")]
    out: PathBuf,
    /// Format of the figures `success-vs-budget` and `success-vs-time`.
    #[arg(long, value_parser = named::<Format>(), default_value = "png")]
    format: Format,
    /// Where problem sets are read from, or generated into when missing.
    #[arg(long, default_value = "data/sets")]
    sets: PathBuf,
    /// Where the models are: `<env>`, `<env>-wsil` and `<env>-mpnet` below it.
    #[arg(long, default_value = silrrt::registry::MODELS_DIR)]
    models: PathBuf,
    /// Only the first 5 workspaces of each set: a table in minutes.
    #[arg(long)]
    quick: bool,
    /// Only the first N workspaces of each set.
    #[arg(long)]
    workspaces: Option<usize>,
    /// Backend that runs the models.
    #[arg(long, value_parser = named::<BackendKind>(), default_value = "auto")]
    backend: BackendKind,
    #[command(flatten)]
    draws: DrawChoice,
    /// Plans between two writes of records.csv.
    #[arg(long, default_value_t = 2000)]
    chunk: usize,
    /// Also write one OMPL benchmark log per environment here
    /// (`<env>.log`), for `ompl_benchmark_statistics.py` and Planner Arena
    /// (docs/benchmark.md).
    #[arg(long)]
    ompl_log: Option<PathBuf>,
    /// Run on the clock: every plan stops after this many ms and has no
    /// sample cap (unless --max-samples gives one), as in OMPL's benchmark.
    /// The table adds success within 1, 3, 10, 30 and 100 ms, the median
    /// time to the first solution, and each planner against rrt-connect when
    /// it is in the line-up. Records go to `records-time-<MS>ms-<QUERY>.csv`.
    #[arg(long, value_name = "MS")]
    time_limit_ms: Option<f64>,
    /// A sample cap for every planner, in place of the protocol's.
    #[arg(long)]
    max_samples: Option<usize>,
    /// Uniform draws before a bidirectional planner's sampler starts, in
    /// place of each planner's own (sil-connect's rule; for tuning).
    #[arg(long)]
    uniform_first: Option<usize>,
    /// Steps a draw may extend a bidirectional tree, in place of each
    /// planner's own (for tuning).
    #[arg(long)]
    extend_steps: Option<usize>,
    /// How plans share the encoder's work: `multi` keeps each workspace's
    /// latents for its other problems and seeds; `single` encodes every
    /// plan's scene anew, as one query in a process would (the model is
    /// loaded once either way). Default: single on the clock, multi
    /// otherwise.
    #[arg(long, value_enum)]
    query: Option<QueryMode>,
    /// Let the anytime planners (RRT*, BiRRT*, SIL-RRT*) refine until their
    /// sample cap instead of stopping at the first solution; each run's
    /// best cost over time goes to the records and, as OMPL progress
    /// properties, to the OMPL logs. Records go to `records-anytime.csv`.
    #[arg(long)]
    anytime: bool,
    /// Benchmark scene files instead of the test sets: files or folders of
    /// them (every `*.json` inside), comma-separated, such as the imported
    /// public problems `scenes/omplapp,scenes/maps`. Each scene is one
    /// problem; each planner uses the model of the scene's robot. Writes
    /// `records-scenes.csv` and `table.md`.
    #[arg(long, value_delimiter = ',')]
    scenes: Option<Vec<PathBuf>>,
}

/// `--query`: whether plans on the same workspace share its encoding.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum QueryMode {
    /// Every plan encodes its own scene.
    Single,
    /// Plans on one workspace's obstacles share their encoding.
    Multi,
}

impl QueryMode {
    fn name(self) -> &'static str {
        match self {
            QueryMode::Single => "single",
            QueryMode::Multi => "multi",
        }
    }
}

impl BenchArgs {
    /// The departures from the protocol's settings that the flags ask for
    /// (the time limit checked).
    fn overrides(&self) -> Result<silrrt::eval::PlanOverrides> {
        anyhow::ensure!(
            self.max_samples != Some(0),
            "--max-samples must be at least 1"
        );
        Ok(silrrt::eval::PlanOverrides {
            anytime: self.anytime,
            max_samples: self.max_samples,
            time_limit: silrrt::planner::request::time_limit_of_ms(self.time_limit_ms)?,
            uniform_first: self.uniform_first,
            extend_steps: self.extend_steps,
        })
    }

    /// `--query`, or its default: single on the clock, multi otherwise.
    fn query_mode(&self) -> QueryMode {
        self.query.unwrap_or(match self.time_limit_ms {
            Some(_) => QueryMode::Single,
            None => QueryMode::Multi,
        })
    }
}

fn open_or_generate(dir: &Path, env: Env, kind: SetKind) -> Result<ProblemSet> {
    let (set, generated) = silrrt::generate::set::open_or_generate(dir, env, kind)?;
    if generated {
        eprintln!("generated {}", dir.display());
    }
    Ok(set)
}

fn key(r: &PlanRecord) -> (String, usize, usize, u64) {
    (r.planner.clone(), r.workspace, r.scenario, r.seed)
}

fn job_key(j: &Job) -> (String, usize, usize, u64) {
    (j.planner.name(), j.workspace, j.scenario, j.seed)
}

pub fn run(a: BenchArgs) -> Result<()> {
    anyhow::ensure!(a.trials > 0, "--trials must be at least 1");
    if let Some(paths) = &a.scenes {
        return run_scenes(&a, paths);
    }
    let overrides = a.overrides()?;
    let query = a.query_mode();
    let draws = a.draws.options()?;
    let started = Instant::now();
    let workspaces = if a.quick { Some(5) } else { a.workspaces };
    let seeds: Vec<u64> = (0..a.trials).collect();
    super::common::log_backend(a.backend, silrrt::model::probe::Workload::Planning);
    let device = a.backend.device();
    let set_name = a.set.name();
    let mut report = String::new();
    let (mut budget_panels, mut time_panels) = (Vec::new(), Vec::new());
    for env in a.env.envs() {
        let env_started = (Instant::now(), std::time::SystemTime::now());
        let set = open_or_generate(
            &a.sets.join(format!("{}-{set_name}", env.name())),
            env,
            a.set,
        )?;
        let lineup = Lineup::load(&a.planners, env, &a.models, &device);
        let (planners, absent) = (&lineup.planners, &lineup.absent);
        // A cache of no scenes still keeps each network's CPU decoder, which
        // belongs to the loaded model, not to a plan.
        let inference_cache = match query {
            QueryMode::Multi => silrrt::model::inference_cache::InferenceCache::default(),
            QueryMode::Single => silrrt::model::inference_cache::InferenceCache::new(0),
        };
        let learned = lineup.learned(&device, draws, Some(&inference_cache));
        learned.warm_up(env.robot());
        let env_dir = a.out.join(env.name());
        let csv_path = env_dir.join(records_name(&a, query));
        let (mut records, bad) = match std::fs::read_to_string(&csv_path) {
            Ok(text) => from_csv(&text),
            Err(_) => (Vec::new(), 0),
        };
        if bad > 0 {
            eprintln!("{}: ignored {bad} unreadable line(s)", csv_path.display());
        }
        let wanted = jobs(&set, planners, &seeds, workspaces);
        let done: HashSet<_> = records.iter().map(key).collect();
        let todo: Vec<Job> = wanted
            .iter()
            .copied()
            .filter(|j| !done.contains(&job_key(j)))
            .collect();
        eprintln!(
            "{}: {} plans, {} already done",
            env.name(),
            wanted.len(),
            wanted.len() - todo.len()
        );
        for chunk in todo.chunks(a.chunk.max(1)) {
            records.extend(run_jobs(&set, chunk, Some(&learned), overrides)?);
            write_text(&csv_path, &to_csv(&records))?;
        }
        // Summarise exactly the requested plans, in the requested order.
        let wanted_keys: HashSet<_> = wanted.iter().map(job_key).collect();
        let mut mine: Vec<PlanRecord> = records
            .iter()
            .filter(|r| wanted_keys.contains(&key(r)))
            .cloned()
            .collect();
        let names: Vec<String> = planners.iter().map(|p| p.name()).collect();
        mine.sort_by_key(|r| {
            names
                .iter()
                .position(|n| *n == r.planner)
                .unwrap_or(usize::MAX)
        });
        let problems = mine
            .iter()
            .filter(|r| names.first() == Some(&r.planner))
            .count()
            / seeds.len();
        if let Some(dir) = &a.ompl_log {
            let path = dir.join(format!("{}.log", env.name()));
            let log = ompl_log_of(&a, &draws, env, planners, &mine, problems, env_started);
            write_text(&path, &log)?;
            eprintln!("wrote {}", path.display());
        }
        let refs = references(&set, &env_dir, &wanted)?;
        let mut table =
            markdown_table(&summarize(&mine)) + &ratio_table(planners, &mine, &refs, env);
        if let Some(ms) = a.time_limit_ms {
            table.push_str(&clock_report(&mine, ms, query, &names));
        }
        report.push_str(&format!(
            "## {} ({set_name} set, {problems} problems × {} seeds)\n\n{table}",
            env.name(),
            seeds.len()
        ));
        for ab in absent {
            report.push_str(&format!("| {} | absent: {} | | | | | |\n", ab.name, ab.why));
        }
        report.push('\n');
        report.push_str(&certified_report(&mine, &certified_problems(&set)));
        budget_panels.push(super::figures::budget_panel(env, a.set, planners, &mine));
        time_panels.push(super::figures::time_panel(env, planners, &mine));
    }
    let wall = started.elapsed().as_secs_f64();
    let header = format!(
        "# silrrt bench\n\n`{}`\n\nwall time {:.1} s; {}\n\n",
        super::common::command_line(),
        wall,
        machine()
    );
    let table_path = a.out.join("table.md");
    write_text(&table_path, &format!("{header}{report}"))?;
    let budget = super::figures::budget_chart(budget_panels, a.set);
    let by_samples = super::figures::write(&budget, &a.out, "success-vs-budget", a.format)?;
    let time = super::figures::time_chart(time_panels);
    let by_time = super::figures::write(&time, &a.out, "success-vs-time", a.format)?;
    println!("{report}");
    eprintln!(
        "wrote {}, {}, {} and per-env records.csv in {:.1} s",
        table_path.display(),
        by_samples.display(),
        by_time.display(),
        wall
    );
    Ok(())
}

/// The scene files named by `--scenes`: files as given, folders as their
/// `*.json` files in name order.
fn scene_files(paths: &[PathBuf]) -> Result<Vec<PathBuf>> {
    let mut files = Vec::new();
    for p in paths {
        if p.is_dir() {
            let mut inside: Vec<PathBuf> = std::fs::read_dir(p)
                .with_context(|| format!("reading {}", p.display()))?
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|f| f.extension().is_some_and(|x| x == "json"))
                .collect();
            inside.sort();
            files.extend(inside);
        } else if p.is_file() {
            files.push(p.clone());
        } else {
            anyhow::bail!(
                "--scenes: {} is no file or folder (scenes/omplapp is made by scripts/import-omplapp.sh)",
                p.display()
            );
        }
    }
    anyhow::ensure!(!files.is_empty(), "--scenes names no scene files");
    Ok(files)
}

/// `silrrt bench --scenes`: every planner on every scene file, grouped by
/// the robot's environment (for the models), on the clock when
/// `--time-limit-ms` is given.
fn run_scenes(a: &BenchArgs, paths: &[PathBuf]) -> Result<()> {
    use silrrt::eval::scenes::scene_table;
    let started = Instant::now();
    let overrides = a.overrides()?;
    let draws = a.draws.options()?;
    let seeds: Vec<u64> = (0..a.trials).collect();
    let files = scene_files(paths)?;
    let scenes: Vec<silrrt::Scene> = files
        .iter()
        .map(silrrt::Scene::load)
        .collect::<Result<_, _>>()?;
    let names: Vec<String> = files
        .iter()
        .map(|f| {
            f.file_stem()
                .map_or(String::new(), |s| s.to_string_lossy().into_owned())
        })
        .collect();
    super::common::log_backend(a.backend, silrrt::model::probe::Workload::Planning);
    let device = a.backend.device();
    let mut records = Vec::new();
    let mut absent = String::new();
    for env in Env::ALL {
        let mine: Vec<usize> = (0..scenes.len())
            .filter(|&i| Env::of_robot(&scenes[i].robot) == env)
            .collect();
        if mine.is_empty() {
            continue;
        }
        let lineup = Lineup::load(&a.planners, env, &a.models, &device);
        for ab in &lineup.absent {
            absent.push_str(&format!(
                "- {} ({}): absent: {}\n",
                ab.name,
                env.name(),
                ab.why
            ));
        }
        let cache = silrrt::model::inference_cache::InferenceCache::new(0);
        let learned = lineup.learned(&device, draws, Some(&cache));
        learned.warm_up(env.robot());
        let jobs = problem_jobs(mine.iter().map(|&w| (w, 0)), &lineup.planners, &seeds);
        eprintln!(
            "{}: {} plans on {} scenes",
            env.name(),
            jobs.len(),
            mine.len()
        );
        records.extend(
            silrrt::eval::run_scene_jobs(&scenes, &jobs, Some(&learned), overrides)
                .map_err(anyhow::Error::msg)?,
        );
    }
    let csv_path = a.out.join("records-scenes.csv");
    write_text(&csv_path, &to_csv(&records))?;
    let invalid = records.iter().filter(|r| r.correct == Some(false)).count();
    let limit = a
        .time_limit_ms
        .map_or("the protocol's sample caps".to_string(), |ms| {
            format!("{ms} ms per plan")
        });
    let report = format!(
        "# silrrt bench --scenes\n\n`{}`\n\nwall time {:.1} s; {}\n\n{} scenes × {} seeds, {limit}, one plan per thread; {invalid} solved paths rejected by the independent validator.\n\n{}\n{absent}",
        super::common::command_line(),
        started.elapsed().as_secs_f64(),
        machine(),
        scenes.len(),
        seeds.len(),
        scene_table(&records, &names)
    );
    let table_path = a.out.join("table.md");
    write_text(&table_path, &report)?;
    println!("{report}");
    eprintln!("wrote {} and {}", table_path.display(), csv_path.display());
    Ok(())
}

/// Where an environment's records go: one file per way of running, so that
/// a resumed run never mixes records of another.
fn records_name(a: &BenchArgs, query: QueryMode) -> String {
    match a.time_limit_ms {
        Some(ms) => format!("records-time-{ms}ms-{}.csv", query.name()),
        None if a.anytime => "records-anytime.csv".into(),
        None => "records.csv".into(),
    }
}

/// The clock's tables: success within each budget and the median time to
/// the first solution, then every planner against uniform RRT-Connect when
/// it ran.
fn clock_report(
    records: &[PlanRecord],
    limit_ms: f64,
    query: QueryMode,
    names: &[String],
) -> String {
    use silrrt::eval::clock::{clock_table, versus_table};
    let reference = silrrt::registry::PlannerKind::RrtConnect.name();
    let mut s = format!(
        "
On the clock ({limit_ms} ms per plan, {} query, one plan per thread):

{}",
        query.name(),
        clock_table(records)
    );
    if names.iter().any(|n| n == reference) {
        s.push('\n');
        s.push_str(&versus_table(records, reference));
    }
    s
}

/// Reference costs per (workspace, scenario) for the problems of `jobs`:
/// read from `dir/reference.csv`, computed for the missing ones (in
/// parallel) and written back.
fn references(set: &ProblemSet, dir: &Path, jobs: &[Job]) -> Result<HashMap<(usize, usize), f64>> {
    use rayon::prelude::*;
    let path = dir.join("reference.csv");
    let mut refs: HashMap<(usize, usize), f64> = HashMap::new();
    if let Ok(text) = std::fs::read_to_string(&path) {
        for line in text.lines().skip(1) {
            let f: Vec<&str> = line.split(',').collect();
            if let [w, s, c] = f[..]
                && let (Ok(w), Ok(s), Ok(c)) = (w.parse(), s.parse(), c.parse())
            {
                refs.insert((w, s), c);
            }
        }
    }
    let mut todo: Vec<(usize, usize)> = jobs
        .iter()
        .map(|j| (j.workspace, j.scenario))
        .filter(|k| !refs.contains_key(k))
        .collect();
    todo.sort();
    todo.dedup();
    if todo.is_empty() {
        return Ok(refs);
    }
    eprintln!("computing {} reference costs ...", todo.len());
    let found: Vec<((usize, usize), f64)> = todo
        .par_iter()
        .filter_map(|&(w, s)| {
            let scene = set.scene(w, s).ok()?;
            silrrt::eval::optimum::reference_cost(&scene).map(|c| ((w, s), c))
        })
        .collect();
    refs.extend(found);
    let mut rows: Vec<_> = refs.iter().collect();
    rows.sort_by_key(|(k, _)| **k);
    let mut text = String::from("workspace,scenario,cost\n");
    for ((w, s), c) in rows {
        text.push_str(&format!("{w},{s},{c}\n"));
    }
    write_text(&path, &text)?;
    Ok(refs)
}

/// Each planner's path length over the reference (solved plans that have one).
fn ratio_table(
    planners: &[Combination],
    records: &[PlanRecord],
    refs: &HashMap<(usize, usize), f64>,
    env: Env,
) -> String {
    let what = if env == Env::TwoD {
        "the exact optimum (visibility graph)"
    } else {
        "an anytime BiRRT* run of 5000 samples"
    };
    let mut s = format!(
        "\nPath length / {what}:\n\n| planner | plans | ratio (mean ± std, median, p90) |\n|---|---|---|\n"
    );
    for p in planners {
        let name = p.name();
        let r: Vec<f64> = records
            .iter()
            .filter(|r| r.planner == name && r.solved)
            .filter_map(|r| refs.get(&(r.workspace, r.scenario)).map(|c| r.cost / c))
            .filter(|x| x.is_finite())
            .collect();
        let st = silrrt::eval::Stats::of(&r);
        s.push_str(&format!(
            "| {} | {} | {:.3} ± {:.3}, {:.3}, {:.3} |\n",
            name,
            r.len(),
            st.mean,
            st.std,
            st.median,
            st.p90
        ));
    }
    s
}

/// One environment's records as an OMPL benchmark log. The total time is
/// this run's wall time for the environment (records resumed from an
/// earlier run took theirs then).
fn ompl_log_of(
    a: &BenchArgs,
    draws: &silrrt::planner::DrawOptions,
    env: Env,
    planners: &[Combination],
    records: &[PlanRecord],
    problems: usize,
    (started, date): (Instant, std::time::SystemTime),
) -> String {
    use silrrt::eval::ompl_log::{OmplExperiment, OmplPlanner, ompl_log};
    let robot = env.robot();
    let stops = if let Some(ms) = a.time_limit_ms {
        format!("each run stops at its first solution or after {ms} ms (max samples 0: no cap)")
    } else if a.anytime {
        "the anytime planners refine to their sample cap, the others stop at their first solution"
            .into()
    } else {
        "each run stops at its first solution or its sample cap".into()
    };
    let experiment = OmplExperiment {
        name: format!("silrrt-{}-{}", env.name(), a.set.name()),
        version: env!("CARGO_PKG_VERSION").into(),
        properties: vec![
            (
                "environment".into(),
                "VARCHAR(16)".into(),
                env.name().into(),
            ),
            (
                "problem_set".into(),
                "VARCHAR(32)".into(),
                a.set.name().into(),
            ),
            ("problems".into(), "INTEGER".into(), problems.to_string()),
            ("seeds".into(), "INTEGER".into(), a.trials.to_string()),
        ],
        hostname: std::fs::read_to_string("/proc/sys/kernel/hostname")
            .map(|h| h.trim().to_string())
            .unwrap_or_else(|_| "unknown".into()),
        date: httpdate::fmt_http_date(date),
        setup: format!(
            "{}\n{} set of {}: {problems} problems, seeds 0 to {}; {stops} (docs/protocol.md \
             section 3); time in seconds, solution length in the robot's metric; correct solution \
             is silrrt's independent path validator",
            super::common::command_line(),
            a.set.name(),
            env.name(),
            a.trials - 1
        ),
        cpuinfo: machine(),
        seed: 0,
        total_time_s: started.elapsed().as_secs_f64(),
        time_limit_s: a.time_limit_ms.map_or(0.0, |ms| ms / 1e3),
    };
    let ompl_planners: Vec<OmplPlanner> = planners
        .iter()
        .map(|p| {
            let cap = match (a.max_samples, a.time_limit_ms) {
                (Some(n), _) => n.to_string(),
                (None, Some(_)) => "0".into(),
                (None, None) => p.protocol_cap(&robot).to_string(),
            };
            let mut settings = vec![("max samples INTEGER".to_string(), cap)];
            if let Some(role) = p.model {
                let folder = a.models.join(model_folder(env, role));
                settings.push(("model VARCHAR".into(), folder.display().to_string()));
                if role != ModelRole::Mpnet {
                    let d = draws;
                    settings.push(("draws VARCHAR".into(), a.draws.preset.name().into()));
                    settings.push(("uniform mix REAL".into(), d.uniform_mix.to_string()));
                    settings.push(("stall growth REAL".into(), d.stall_growth.to_string()));
                    settings.push(("max widening REAL".into(), d.max_widening.to_string()));
                    settings.push((
                        "free draw tries INTEGER".into(),
                        d.free_draw_tries.to_string(),
                    ));
                    settings.push(("mixture draws INTEGER".into(), d.mixture_draws.to_string()));
                }
            }
            settings.push(("anytime BOOLEAN".into(), (a.anytime as u8).to_string()));
            if let Some(ms) = a.time_limit_ms {
                settings.push(("time limit REAL".into(), (ms / 1e3).to_string()));
                settings.push(("query VARCHAR".into(), a.query_mode().name().into()));
            }
            let name = p.name();
            OmplPlanner {
                runs: records.iter().filter(|r| r.planner == name).collect(),
                name,
                settings,
                progress: a.anytime,
            }
        })
        .collect();
    ompl_log(&experiment, &ompl_planners)
}

/// The machine in words: cores and CPU model.
fn machine() -> String {
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|t| {
            t.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split(':').nth(1))
                .map(|s| s.trim().to_string())
        })
        .unwrap_or_else(|| "unknown CPU".into());
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    format!("{cores} cores, {cpu}")
}

/// Writes `text` to `path` through a temporary file, so that a killed run
/// leaves the last complete file; the error names the path.
fn write_text(path: &Path, text: &str) -> Result<()> {
    silrrt::io::write_atomic(path, text.as_bytes())
        .with_context(|| format!("writing {}", path.display()))
}

//! `silrrt plan` and `silrrt check`.

use super::args::named;
use anyhow::{Context, Result};
use burn::tensor::Device;
use silrrt::model::BackendKind;
use silrrt::planner::{PlanOutcome, PlanRequest, PlanSettings, ResolvedPlan};
use silrrt::registry::{self, Learned, ModelRole, load_mpnet, load_sampler};
use silrrt::scene::Scene;
use std::path::PathBuf;

/// Which backend runs a learned planner's model.
#[derive(clap::Args, Debug, Clone)]
pub struct BackendArgs {
    /// Backend that runs the model.
    #[arg(long, value_parser = named::<BackendKind>(), default_value = "auto")]
    pub backend: BackendKind,
}

impl BackendArgs {
    /// The device of a plan that runs a model (a probe picks it for
    /// `auto`), or burn's CPU device for one that runs none.
    pub fn device_for(&self, resolved: &ResolvedPlan) -> Device {
        if resolved.combination.model.is_some() {
            super::common::log_backend(self.backend, silrrt::model::probe::Workload::Planning);
            self.backend.device()
        } else {
            Device::flex()
        }
    }
}

/// Plans on `scene` as a resolved request asks, loading its model when it
/// runs one; `settings` is the resolved request's, possibly with a seed or
/// the event log changed.
pub fn run_request(
    scene: &Scene,
    resolved: &ResolvedPlan,
    settings: &PlanSettings,
    device: &Device,
) -> Result<PlanOutcome> {
    let mut learned = Learned::for_plan(device, resolved);
    let (sampler, mpnet);
    match (resolved.combination.model, &resolved.model_dir) {
        (Some(ModelRole::Mpnet), Some(dir)) => {
            mpnet = load_mpnet(dir, device, &scene.robot)?;
            learned.mpnet = Some(&mpnet);
        }
        (Some(_), Some(dir)) => {
            sampler = load_sampler(dir, device, &scene.robot)?;
            registry::warm_up_sampler(&sampler, device, None);
            learned = learned.with_every_sampler(&sampler);
        }
        _ => {}
    }
    Ok(registry::plan_combination(scene, &resolved.combination, settings, Some(&learned))?.0)
}

/// Arguments of `silrrt plan`.
#[derive(clap::Args, Debug)]
pub struct PlanArgs {
    /// The scene file.
    #[arg(long)]
    scene: PathBuf,
    #[command(flatten)]
    request: PlanRequest,
    #[command(flatten)]
    backend: BackendArgs,
    /// Print exactly one JSON object on stdout.
    #[arg(long)]
    json: bool,
    /// Also write the search's event log as JSON to this file.
    #[arg(long)]
    events: Option<PathBuf>,
    /// Plan this many times in one process, with seeds seed, seed+1, ...
    /// (one output line, or one JSON object per line, each); for timing
    /// without process start-up, as in-process benchmarks measure.
    #[arg(long, default_value_t = 1)]
    trials: u64,
}

pub fn run(a: PlanArgs) -> Result<()> {
    let scene = Scene::load(&a.scene)?;
    let resolved = a.request.resolve(&scene.robot)?;
    anyhow::ensure!(a.trials >= 1, "--trials must be at least 1");
    let device = a.backend.device_for(&resolved);
    for k in 0..a.trials {
        let last = k + 1 == a.trials;
        let settings = PlanSettings {
            seed: resolved.settings.seed + k,
            record_events: last && a.events.is_some(),
            ..resolved.settings.clone()
        };
        let out = run_request(&scene, &resolved, &settings, &device)?;
        if last && let Some(path) = &a.events {
            silrrt::io::write_json_atomic(path, &out.events)
                .with_context(|| format!("writing the event log to {}", path.display()))?;
        }
        print_outcome(&out, &scene, a.json)?;
    }
    Ok(())
}

/// Prints one plan: a JSON object on one line, or a sentence.
fn print_outcome(out: &PlanOutcome, scene: &Scene, json: bool) -> Result<()> {
    if json {
        println!("{}", serde_json::to_string(out)?);
    } else {
        println!(
            "{} on {}: {} after {} samples, {} collision checks, {} nodes, {:.3} ms",
            out.planner,
            scene.name,
            match out.cost {
                Some(c) => format!("solved, cost {c:.3}, {} waypoints", out.path.len()),
                None => "not solved".to_string(),
            },
            out.samples,
            out.collision_checks,
            out.nodes,
            out.time_ms
        );
    }
    Ok(())
}

/// Arguments of `silrrt check`.
#[derive(clap::Args, Debug)]
pub struct CheckArgs {
    /// Scene files to validate.
    #[arg(required = true)]
    scenes: Vec<PathBuf>,
    /// Also validate paths on the (single) scene: a file of JSON lines, each
    /// an array of waypoints, as another planner (e.g. `bench/ompl/`) wrote
    /// them. Each is checked by the independent audit (obstacle by obstacle)
    /// at the planners' own motion resolution.
    #[arg(long, value_name = "FILE")]
    paths: Option<PathBuf>,
}

pub fn check(a: CheckArgs) -> Result<()> {
    let mut bad = 0;
    for p in &a.scenes {
        match Scene::load(p) {
            Ok(s) => println!(
                "{}: ok ({}, {} obstacles)",
                p.display(),
                s.robot.kind_name(),
                s.obstacles.len()
            ),
            Err(e) => {
                eprintln!("{e}");
                bad += 1;
            }
        }
    }
    anyhow::ensure!(
        bad == 0,
        "{bad} of {} scene files are invalid",
        a.scenes.len()
    );
    if let Some(paths) = &a.paths {
        anyhow::ensure!(
            a.scenes.len() == 1,
            "--paths checks the paths of one scene; {} were given",
            a.scenes.len()
        );
        check_paths(&a.scenes[0], paths)?;
    }
    Ok(())
}

/// Validates every path of a JSON-lines file against one scene and reports
/// the invalid ones; an error when any is invalid.
fn check_paths(scene_file: &std::path::Path, paths: &std::path::Path) -> Result<()> {
    use silrrt::config::Config;
    use silrrt::planner::validate::{planner_resolution, validate_path};
    let scene = Scene::load(scene_file)?;
    let text = std::fs::read_to_string(paths)
        .with_context(|| format!("{}: cannot read", paths.display()))?;
    let resolution = planner_resolution(&scene);
    let dims = scene.robot.dims();
    let (mut total, mut invalid) = (0usize, 0usize);
    for (line_no, line) in text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty())
    {
        let at = || format!("{}: line {}", paths.display(), line_no + 1);
        let waypoints: Vec<Vec<f64>> = serde_json::from_str(line)
            .with_context(|| format!("{}: not an array of waypoints", at()))?;
        let mut path = Vec::with_capacity(waypoints.len());
        for (i, w) in waypoints.iter().enumerate() {
            anyhow::ensure!(
                w.len() == dims,
                "{}: waypoint {i}: expected {dims} coordinates for {}, got {}",
                at(),
                scene.robot.kind_name(),
                w.len()
            );
            path.push(Config::from_slice(w).context("empty waypoint")?);
        }
        total += 1;
        if let Err(e) = validate_path(&scene, &path, resolution) {
            invalid += 1;
            eprintln!("{}: {e}", at());
        }
    }
    println!(
        "{}: {} of {total} paths valid on {}",
        paths.display(),
        total - invalid,
        scene_file.display()
    );
    anyhow::ensure!(invalid == 0, "{invalid} of {total} paths are invalid");
    Ok(())
}

//! `silrrt plan` and `silrrt check`.

use super::args::{DrawArgs, FallbackArgs, named};
use anyhow::{Context, Result};
use burn::tensor::Device;
use silrrt::generate::Env;
use silrrt::model::{BackendKind, Models};
use silrrt::planner::{PlanOutcome, PlanSettings};
use silrrt::registry::{
    self, Learned, ModelRole, MpnetLimits, PlannerKind, default_model_dir, load_mpnet, load_sampler,
};
use silrrt::robot::Robot;
use silrrt::scene::Scene;
use std::path::PathBuf;

/// The options that pick and load a learned model.
#[derive(clap::Args, Debug, Clone)]
pub struct ModelArgs {
    /// Model folder (default: the shipped one for the scene's robot:
    /// assets/models/<env>, <env>-paper for sil-rrt-star-paper, <env>-wsil
    /// for sil-rrt-star-wsil, <env>-mpnet for mpnet-nr).
    #[arg(long)]
    pub model: Option<PathBuf>,
    /// Backend that runs the model.
    #[arg(long, value_parser = named::<BackendKind>(), default_value = "auto")]
    pub backend: BackendKind,
    /// SIL-RRT*'s uniform mix and stall widening.
    #[command(flatten)]
    pub draws: DrawArgs,
    /// MPNetNR: network steps per bidirectional planning call.
    #[arg(long, default_value_t = MpnetLimits::default().step_limit)]
    pub step_limit: usize,
    /// MPNetNR: rounds of replanning infeasible segments.
    #[arg(long, default_value_t = MpnetLimits::default().replan_limit)]
    pub replan_limit: usize,
}

impl ModelArgs {
    /// The model folder for `role` on `robot`: `--model`, or the shipped one.
    pub fn dir(&self, robot: &Robot, role: ModelRole) -> PathBuf {
        self.model
            .clone()
            .unwrap_or_else(|| default_model_dir(Env::of_robot(robot), role))
    }

    /// Loads the sampler model for a robot onto `device` and checks that it fits.
    pub fn load(&self, robot: &Robot, role: ModelRole, device: &Device) -> Result<Models> {
        self.draws.options()?;
        Ok(load_sampler(&self.dir(robot, role), device, robot)?)
    }
}

/// Plans on `scene` with `planner`, loading the model when it needs one.
pub fn run_planner(
    scene: &Scene,
    planner: PlannerKind,
    model: &ModelArgs,
    settings: &PlanSettings,
) -> Result<PlanOutcome> {
    // Only a learned planner needs a device for its model (and a probe).
    let device = if planner.model().is_some() {
        super::common::log_backend(model.backend, silrrt::model::probe::Workload::Planning);
        model.backend.device()
    } else {
        burn::tensor::Device::flex()
    };
    let mut learned = Learned::none(&device);
    learned.draws = model.draws.options()?;
    learned.mpnet_limits = MpnetLimits {
        step_limit: model.step_limit,
        replan_limit: model.replan_limit,
    };
    let (sampler, mpnet);
    match planner.model() {
        None => {}
        Some(ModelRole::Mpnet) => {
            mpnet = load_mpnet(
                &model.dir(&scene.robot, ModelRole::Mpnet),
                &device,
                &scene.robot,
            )?;
            learned.mpnet = Some(&mpnet);
        }
        Some(role) => {
            sampler = model.load(&scene.robot, role, &device)?;
            learned = learned.with_every_sampler(&sampler);
        }
    }
    Ok(registry::plan(scene, planner, settings, Some(&learned))?.0)
}

/// Arguments of `silrrt plan`.
#[derive(clap::Args, Debug)]
pub struct PlanArgs {
    /// The scene file.
    #[arg(long)]
    scene: PathBuf,
    /// The planner.
    #[arg(long, value_parser = named::<PlannerKind>(), default_value = "birrt-star")]
    planner: PlannerKind,
    #[command(flatten)]
    model: ModelArgs,
    /// Seed of the plan's random generator.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// The sample cap (default: docs/protocol.md §3's cap for the robot and planner).
    #[arg(long)]
    max_samples: Option<usize>,
    /// Keep refining until the cap instead of stopping at the first solution.
    #[arg(long)]
    anytime: bool,
    /// Maximum extension per step, in the metric d.
    #[arg(long, default_value_t = PlanSettings::default().step_size)]
    step_size: f64,
    /// Goal-sampling probability for RRT and RRT*.
    #[arg(long, default_value_t = PlanSettings::default().goal_bias)]
    goal_bias: f64,
    /// Steps a draw may extend a bidirectional tree towards it (default:
    /// the planner's own, 2 for SIL-RRT* and 1 for BiRRT* and RRT-Connect).
    #[arg(long)]
    extend_steps: Option<usize>,
    /// Bidirectional planners: try the straight motion from the start to
    /// the goal first, as VAMP's RRTC does (off in the benchmark).
    #[arg(long)]
    straight_line_first: bool,
    #[command(flatten)]
    fallback: FallbackArgs,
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
    anyhow::ensure!(
        a.step_size.is_finite() && a.step_size > 0.0,
        "--step-size must be a positive number, got {}",
        a.step_size
    );
    anyhow::ensure!(
        (0.0..=1.0).contains(&a.goal_bias),
        "--goal-bias must be in [0, 1], got {}",
        a.goal_bias
    );
    super::common::check_at_least_one("--extend-steps", a.extend_steps)?;
    let settings = PlanSettings {
        step_size: a.step_size,
        goal_bias: a.goal_bias,
        max_samples: a
            .max_samples
            .unwrap_or_else(|| a.planner.protocol_cap(&scene.robot)),
        anytime: a.anytime,
        seed: a.seed,
        record_events: a.events.is_some(),
        extend_steps: a.extend_steps,
        straight_line_first: a.straight_line_first,
        fallback: a.fallback.fallback()?,
    };
    anyhow::ensure!(a.trials >= 1, "--trials must be at least 1");
    for k in 1..a.trials {
        let s = PlanSettings {
            seed: a.seed + k - 1,
            ..settings.clone()
        };
        print_outcome(
            &run_planner(&scene, a.planner, &a.model, &s)?,
            &scene,
            a.json,
        )?;
    }
    let settings = PlanSettings {
        seed: a.seed + a.trials - 1,
        ..settings
    };
    let out = run_planner(&scene, a.planner, &a.model, &settings)?;
    if let Some(path) = &a.events {
        silrrt::io::write_json_atomic(path, &out.events)
            .with_context(|| format!("writing the event log to {}", path.display()))?;
    }
    print_outcome(&out, &scene, a.json)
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

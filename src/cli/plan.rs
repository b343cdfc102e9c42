//! `silrrt plan` and `silrrt check`.

use anyhow::{Context, Result};
use silrrt::planner::{PlanSettings, PlannerKind, plan_uniform};
use silrrt::scene::Scene;
use std::path::PathBuf;

/// Arguments of `silrrt plan`.
#[derive(clap::Args, Debug)]
pub struct PlanArgs {
    /// The scene file.
    #[arg(long)]
    scene: PathBuf,
    /// The planner.
    #[arg(long, value_enum, default_value = "birrt-star")]
    planner: PlannerKind,
    /// Seed of the plan's random generator.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// The sample cap (default: PROTOCOL §3's cap for the robot and planner).
    #[arg(long)]
    max_samples: Option<usize>,
    /// Keep refining until the cap instead of stopping at the first solution.
    #[arg(long)]
    anytime: bool,
    /// Maximum extension per step, in the metric d.
    #[arg(long, default_value_t = 2.0)]
    step_size: f64,
    /// Goal-sampling probability for RRT and RRT*.
    #[arg(long, default_value_t = 0.05)]
    goal_bias: f64,
    /// Print exactly one JSON object on stdout.
    #[arg(long)]
    json: bool,
    /// Also write the search's event log as JSON to this file.
    #[arg(long)]
    events: Option<PathBuf>,
}

/// The sample caps of PROTOCOL §3.
pub fn default_cap(robot: &silrrt::robot::Robot, planner: PlannerKind) -> usize {
    use silrrt::robot::Robot;
    match robot {
        Robot::Snake2d(_) => 500,
        Robot::Point3d if planner == PlannerKind::RrtStar => 400,
        _ => 200,
    }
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
    let settings = PlanSettings {
        step_size: a.step_size,
        goal_bias: a.goal_bias,
        max_samples: a
            .max_samples
            .unwrap_or_else(|| default_cap(&scene.robot, a.planner)),
        anytime: a.anytime,
        seed: a.seed,
        record_events: a.events.is_some(),
    };
    let out = plan_uniform(&scene, a.planner, &settings);
    if let Some(path) = &a.events {
        silrrt::io::write_json_atomic(path, &out.events)
            .with_context(|| format!("writing the event log to {}", path.display()))?;
    }
    if a.json {
        println!("{}", serde_json::to_string(&out)?);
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
    Ok(())
}

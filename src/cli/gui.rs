//! `silrrt gui`: the workbench window, interactive or scripted.

use super::args::named;
use anyhow::{Context, Result};
use silrrt::app::window::{self, ScriptOptions};
use silrrt::app::{App, Workbench};
use silrrt::model::BackendKind;
use silrrt::registry::{Combination, PlannerKind};
use silrrt::scene::Scene;
use std::path::PathBuf;

/// The scene opened when none is given.
const DEFAULT_SCENE: &str = "scenes/2d-two-rooms.json";

/// Arguments of `silrrt gui`.
#[derive(clap::Args, Debug, Default)]
pub struct GuiArgs {
    /// The scene to open (default: scenes/2d-two-rooms.json).
    #[arg(long)]
    scene: Option<PathBuf>,
    /// The planner selected at start: a preset (rrt, rrt-star, birrt-star,
    /// rrt-connect, sil-connect, sil-rrt-star, sil-rrt-star-paper,
    /// sil-rrt-star-wsil, mpnet-nr) or ALGORITHM+SAMPLER (birrt-star+bridge).
    #[arg(long)]
    planner: Option<Combination>,
    /// Model folder for the learned planners.
    #[arg(long)]
    model: Option<PathBuf>,
    /// Backend for the models.
    #[arg(long, value_parser = named::<BackendKind>())]
    backend: Option<BackendKind>,
    /// Seed of the plan.
    #[arg(long)]
    seed: Option<u64>,
    /// Plan and replay as soon as the window opens.
    #[arg(long)]
    autorun: bool,
    /// Write a screenshot of the window here before exiting (needs
    /// --exit-after-frames).
    #[arg(long, value_name = "OUT.png")]
    screenshot: Option<PathBuf>,
    /// Close the window after this many frames (the replay is finished first).
    #[arg(long, value_name = "N")]
    exit_after_frames: Option<u64>,
}

pub fn run(a: GuiArgs) -> Result<()> {
    anyhow::ensure!(
        a.screenshot.is_none() || a.exit_after_frames.is_some(),
        "--screenshot is written when the window closes: give --exit-after-frames N too"
    );
    let bench = match &a.scene {
        Some(p) => Workbench::open(p)?,
        None => {
            let scene = Scene::load(DEFAULT_SCENE)
                .with_context(|| format!("the default scene {DEFAULT_SCENE} (run from the repository root, or pass --scene)"))?;
            Workbench::new(&scene, Some(PathBuf::from(DEFAULT_SCENE)))
        }
    };
    let mut app = App::new(bench);
    if let Some(c) = a.planner {
        // A combination outside the presets: its algorithm's classic preset
        // with the sampler in place of the preset's own.
        let base = PlannerKind::ALL
            .into_iter()
            .find(|p| p.combination().algorithm == c.algorithm)
            .unwrap_or(PlannerKind::BirrtStar);
        app.workbench.run.planner = c.preset().unwrap_or(base);
        app.workbench.run.sampler = c.preset().is_none().then_some(c.sampler);
    }
    if let Some(m) = &a.model {
        app.workbench.run.model = Some(m.clone());
        app.model_field = m.display().to_string();
    }
    if let Some(b) = a.backend {
        app.workbench.run.backend = b;
    }
    if let Some(s) = a.seed {
        app.workbench.run.seed = s;
    }
    let script = ScriptOptions {
        autorun: a.autorun,
        screenshot: a.screenshot.clone(),
        exit_after_frames: a.exit_after_frames,
    };
    window::run(app, script)?;
    if let Some(p) = &a.screenshot {
        println!("wrote {}", p.display());
    }
    Ok(())
}

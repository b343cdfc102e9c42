//! `silrrt record`: plan, replay the search, and stream rendered frames and
//! structured layers to a Rerun `.rrd` file; also write the last frame as PNG.

use super::plan::{BackendArgs, run_request};
use anyhow::{Context, Result};
use silrrt::planner::{PlanRequest, PlanSettings};
use silrrt::record::session::record_plan;
use silrrt::record::{Recorder, Sink, readback};
use silrrt::render::{Offscreen, Style};
use silrrt::scene::Scene;
use std::path::PathBuf;

/// Arguments of `silrrt record` (the planner defaults to SIL-RRT\*).
#[derive(clap::Args, Debug)]
#[command(mut_arg("planner", |a| a.default_value("sil-rrt-star")))]
pub struct RecordArgs {
    /// The scene file.
    #[arg(long)]
    scene: PathBuf,
    #[command(flatten)]
    request: PlanRequest,
    #[command(flatten)]
    backend: BackendArgs,
    /// Render a frame every N samples (and one at the end).
    #[arg(long, default_value_t = 5)]
    every: u32,
    /// The Rerun recording to write (`.rrd`).
    #[arg(long)]
    out: PathBuf,
    /// The last frame as PNG (default: the `.rrd` path with `.png`).
    #[arg(long)]
    png: Option<PathBuf>,
    /// Frame width and height in pixels.
    #[arg(long, default_value_t = 640)]
    size: u32,
    /// Turn multisample anti-aliasing off.
    #[arg(long)]
    no_msaa: bool,
}

pub fn run(a: RecordArgs) -> Result<()> {
    anyhow::ensure!(a.every > 0, "--every must be at least 1");
    let scene = Scene::load(&a.scene)?;
    let resolved = a.request.resolve(&scene.robot)?;
    let settings = PlanSettings {
        record_events: true,
        ..resolved.settings.clone()
    };
    let device = a.backend.device_for(&resolved);
    let outcome = run_request(&scene, &resolved, &settings, &device)?;
    let mut renderer = Offscreen::headless()?;
    let rec = Recorder::open("silrrt", Some(&Sink::File(a.out.clone())))?;
    let style = Style {
        width: a.size,
        height: a.size,
        msaa: !a.no_msaa,
        ..Default::default()
    };
    let summary = record_plan(&rec, &mut renderer, &scene, &outcome, a.every, &style)?;
    let rrd = rec.finish()?.unwrap_or(a.out.clone());
    let png = a.png.unwrap_or_else(|| a.out.with_extension("png"));
    silrrt::render::save_png(&summary.last_frame, &png)
        .with_context(|| format!("writing {}", png.display()))?;
    let stats = readback::read_rrd(&rrd)?;
    println!(
        "{} on {}: {} after {} samples; {} frames on {} ({}); wrote {} and {}",
        outcome.planner,
        scene.name,
        match outcome.cost {
            Some(c) => format!("solved, cost {c:.3}"),
            None => "not solved".into(),
        },
        outcome.samples,
        stats.rows(silrrt::record::paths::FRAME),
        renderer.gpu().describe(),
        if renderer.gpu().is_software() {
            "software"
        } else {
            "hardware"
        },
        rrd.display(),
        png.display()
    );
    Ok(())
}

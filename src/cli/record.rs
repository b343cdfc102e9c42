//! `silrrt record`: plan, replay the search, and stream rendered frames and
//! structured layers to a Rerun `.rrd` file; also write the last frame as PNG.

use super::args::named;
use super::plan::{ModelArgs, run_planner};
use anyhow::{Context, Result};
use silrrt::planner::PlanSettings;
use silrrt::record::session::record_plan;
use silrrt::record::{Recorder, Sink, readback};
use silrrt::registry::PlannerKind;
use silrrt::render::{Offscreen, Style};
use silrrt::scene::Scene;
use std::path::PathBuf;

/// Arguments of `silrrt record`.
#[derive(clap::Args, Debug)]
pub struct RecordArgs {
    /// The scene file.
    #[arg(long)]
    scene: PathBuf,
    /// The planner.
    #[arg(long, value_parser = named::<PlannerKind>(), default_value = "sil-rrt-star")]
    planner: PlannerKind,
    #[command(flatten)]
    model: ModelArgs,
    /// Render a frame every N samples (and one at the end).
    #[arg(long, default_value_t = 5)]
    every: u32,
    /// The Rerun recording to write (`.rrd`).
    #[arg(long)]
    out: PathBuf,
    /// The last frame as PNG (default: the `.rrd` path with `.png`).
    #[arg(long)]
    png: Option<PathBuf>,
    /// Seed of the plan's random generator.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// The sample cap (default: docs/protocol.md §3's cap for the robot and planner).
    #[arg(long)]
    max_samples: Option<usize>,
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
    let settings = PlanSettings {
        max_samples: a
            .max_samples
            .unwrap_or_else(|| a.planner.protocol_cap(&scene.robot)),
        seed: a.seed,
        record_events: true,
        ..Default::default()
    };
    let outcome = run_planner(&scene, a.planner, &a.model, &settings)?;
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

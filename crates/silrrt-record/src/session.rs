//! `silrrt record`'s work, minus the command line: replay a finished plan's
//! event log, render a frame every N samples, and stream frames and
//! structured layers to a [`Recorder`] on the `sample` timeline.

use super::{Recorder, paths, search};
use crate::rerun;
use silrrt_core::planner::PlanOutcome;
use silrrt_core::planner::replay::{SearchSnapshot, snapshots_every};
use silrrt_core::scene::Scene;
use silrrt_render::frame::{Frame, Layers, Style, bodies_along};
use silrrt_render::{Offscreen, RenderError};

/// The timeline frames are placed on.
pub const SAMPLE_TIMELINE: &str = "sample";

/// What a recording run produced.
#[derive(Clone, Debug)]
pub struct RecordSummary {
    /// Frames rendered and logged.
    pub frames: usize,
    /// The last frame (the search at its end, with the path), as RGBA.
    pub last_frame: image::RgbaImage,
}

/// Bodies to draw for a frame: the start and goal, plus poses along the path
/// once there is one.
fn frame_bodies(
    scene: &Scene,
    path: &[silrrt_core::config::Config],
) -> Vec<silrrt_core::config::Config> {
    if path.is_empty() {
        vec![scene.start, scene.goal]
    } else {
        bodies_along(path, 6)
    }
}

/// Replays `outcome` (planned with `record_events`) and logs a frame every
/// `every` samples, plus one at the end.
pub fn record_plan(
    rec: &Recorder,
    renderer: &mut Offscreen,
    scene: &Scene,
    outcome: &PlanOutcome,
    every: u32,
    style: &Style,
) -> Result<RecordSummary, RenderError> {
    search::log_scene(rec, paths::SCENE, scene, true);
    let mut snaps = snapshots_every(scene.start, scene.goal, &outcome.events, every);
    if snaps.is_empty() {
        snaps.push(SearchSnapshot::new(scene.start, scene.goal));
    }
    let n = snaps.len();
    let mut last = None;
    for (i, snap) in snaps.iter().enumerate() {
        let is_last = i + 1 == n;
        let path: &[silrrt_core::config::Config] = if is_last { &outcome.path } else { &[] };
        let bodies = frame_bodies(scene, path);
        let frame = Frame {
            scene,
            search: Some(snap),
            path,
            bodies: &bodies,
            layers: Layers::default(),
        };
        rec.set_step(SAMPLE_TIMELINE, u64::from(snap.samples));
        search::log_snapshot(rec, paths::SEARCH, scene, snap);
        let m = paths::METRICS;
        rec.scalar(&format!("{m}/nodes/forward"), snap.forward.len() as f64);
        rec.scalar(&format!("{m}/nodes/backward"), snap.backward.len() as f64);
        if let Some(c) = snap.best_cost {
            rec.scalar(&format!("{m}/best_cost"), c);
        }
        if is_last {
            search::log_path(rec, paths::SEARCH, scene, path);
        }
        // Render only when someone will see it: the recording, or the final PNG.
        if rec.is_enabled() || is_last {
            let img = renderer.render(&frame, style)?;
            if rec.is_enabled() {
                let png = silrrt_render::encode_png(&img)
                    .map_err(|e| RenderError::Readback(format!("PNG encoding: {e}")))?;
                rec.log(
                    paths::FRAME,
                    &rerun::EncodedImage::new(png).with_media_type(rerun::MediaType::PNG),
                );
            }
            if is_last {
                last = Some(img);
            }
        }
    }
    let last_frame = last.ok_or_else(|| RenderError::Readback("no frame rendered".into()))?;
    Ok(RecordSummary {
        frames: n,
        last_frame,
    })
}

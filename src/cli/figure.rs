//! `silrrt figure`: the paper's trajectory grid (Fig. 4). Each row is a
//! scenario; the columns are the bare scene, then each planner's trees and path.

use super::args::named;
use super::plan::{ModelArgs, run_planner};
use anyhow::{Context, Result, bail};
use silrrt::generate::Env;
use silrrt::model::BackendKind;
use silrrt::model::learned_sampler::DEFAULT_UNIFORM_MIX;
use silrrt::named::Named;
use silrrt::planner::PlanSettings;
use silrrt::planner::replay::SearchSnapshot;
use silrrt::registry::{ModelRole, MpnetLimits, PlannerKind, default_model_dir};
use silrrt::render::Offscreen;
use silrrt::render::frame::{Frame, Layers, Style, bodies_along};
use silrrt::render::grid::{Cell, compose};
use silrrt::scene::Scene;
use std::path::PathBuf;

/// Arguments of `silrrt figure`.
#[derive(clap::Args, Debug)]
pub struct FigureArgs {
    /// Scene files, comma-separated: one row each.
    #[arg(long, value_delimiter = ',', required = true)]
    scenes: Vec<PathBuf>,
    /// Planners, comma-separated: one column each. `sil-rrt-star-wsil` uses
    /// the WSIL-tuned model in `assets/models/<env>-wsil`.
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "rrt-star,sil-rrt-star,sil-rrt-star-wsil"
    )]
    planners: Vec<String>,
    /// The PNG to write.
    #[arg(long, default_value = "screenshots/trajectory-grid.png")]
    out: PathBuf,
    /// Side of each cell in pixels.
    #[arg(long, default_value_t = 300)]
    size: u32,
    /// Seed of every plan.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Backend that runs the models.
    #[arg(long, value_parser = named::<BackendKind>(), default_value = "auto")]
    backend: BackendKind,
    /// Probability of a uniform draw in SIL-RRT*.
    #[arg(long, default_value_t = DEFAULT_UNIFORM_MIX)]
    uniform_mix: f64,
}

fn parse_column(name: &str) -> Result<PlannerKind> {
    PlannerKind::from_name(name).ok_or_else(|| {
        anyhow::anyhow!(
            "--planners: unknown planner `{name}` ({})",
            <PlannerKind as Named>::names().join(", ")
        )
    })
}

fn title(name: &str) -> String {
    name.replace("-star", "*").to_uppercase()
}

pub fn run(a: FigureArgs) -> Result<()> {
    let columns: Vec<PlannerKind> = a
        .planners
        .iter()
        .map(|p| parse_column(p))
        .collect::<Result<_>>()?;
    let mut renderer = Offscreen::headless()?;
    let style = Style {
        width: a.size,
        height: a.size,
        ..Default::default()
    };
    let mut rows = Vec::new();
    for path in &a.scenes {
        let scene = Scene::load(path)?;
        let env = Env::of_robot(&scene.robot);
        let ends = [scene.start, scene.goal];
        let mut cells = vec![Cell {
            image: renderer.render(&Frame::scene_only(&scene, &ends), &style)?,
            caption: format!("{} OBSTACLES", scene.obstacles.len()),
        }];
        for col in &columns {
            let role = col.model();
            if let Some(role @ (ModelRole::Pretrained | ModelRole::Paper | ModelRole::Wsil)) = role
            {
                let model_dir = default_model_dir(env, role);
                if !model_dir.join("model.json").exists() {
                    bail!(
                        "{}: no model for column `{}`{}",
                        model_dir.display(),
                        col.name(),
                        if role == ModelRole::Wsil {
                            " (train one with `silrrt wsil`)"
                        } else {
                            ""
                        }
                    );
                }
            }
            let model = ModelArgs {
                model: None,
                backend: a.backend,
                uniform_mix: a.uniform_mix,
                step_limit: MpnetLimits::default().step_limit,
                replan_limit: MpnetLimits::default().replan_limit,
            };
            let settings = PlanSettings {
                max_samples: col.protocol_cap(&scene.robot),
                seed: a.seed,
                record_events: true,
                ..Default::default()
            };
            let out = run_planner(&scene, *col, &model, &settings)
                .with_context(|| format!("{}: planning with {}", path.display(), col.name()))?;
            let snap = SearchSnapshot::after_all(scene.start, scene.goal, &out.events);
            let bodies = if out.path.is_empty() {
                ends.to_vec()
            } else {
                bodies_along(&out.path, 5)
            };
            let frame = Frame {
                scene: &scene,
                search: Some(&snap),
                path: &out.path,
                bodies: &bodies,
                layers: Layers {
                    sample: false,
                    gaussian: false,
                    ..Layers::default()
                },
            };
            cells.push(Cell {
                image: renderer.render(&frame, &style)?,
                caption: match out.cost {
                    Some(c) => format!("{} SAMPLES, LENGTH {c:.1}", out.samples),
                    None => format!("FAILED AFTER {}", out.samples),
                },
            });
        }
        rows.push((format!("{} ({})", scene.name, env.name()), cells));
    }
    let titles: Vec<String> = std::iter::once("SCENE".to_string())
        .chain(columns.iter().map(|c| title(c.name())))
        .collect();
    let img = compose(&titles, &rows);
    silrrt::render::save_png(&img, &a.out)
        .with_context(|| format!("writing {}", a.out.display()))?;
    println!(
        "wrote {} ({}×{}, {} rows, {} columns)",
        a.out.display(),
        img.width(),
        img.height(),
        rows.len(),
        titles.len()
    );
    Ok(())
}

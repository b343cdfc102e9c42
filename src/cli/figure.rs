//! `silrrt figure`: the paper's trajectory grid (Fig. 4). Each row is a
//! scenario; the columns are the bare scene, then each planner's trees and path.
//! As PNG, every cell is the wgpu renderer's frame; as SVG, 2D cells are
//! vector shapes from the same frame data and 3D cells embedded images.

use super::args::named;
use super::plan::{BackendArgs, run_request};
use anyhow::{Context, Result, bail};
use silrrt::generate::Env;
use silrrt::named::Named;
use silrrt::planner::draws::DrawChoice;
use silrrt::planner::replay::SearchSnapshot;
use silrrt::planner::{Combination, PlanRequest, PlanSettings};
use silrrt::registry::{ModelRole, default_model_dir};
use silrrt::render::frame::{Frame, Layers, Style, bodies_along};
use silrrt::render::grid::{Cell, Picture, compose, compose_svg};
use silrrt::render::{Format, Offscreen};
use silrrt::scene::Scene;
use std::path::PathBuf;

/// Arguments of `silrrt figure`.
#[derive(clap::Args, Debug)]
pub struct FigureArgs {
    /// Scene files, comma-separated: one row each.
    #[arg(long, value_delimiter = ',', required = true)]
    scenes: Vec<PathBuf>,
    /// Planners, comma-separated: one column each, a preset or
    /// ALGORITHM+SAMPLER. `sil-rrt-star-wsil` uses the WSIL-tuned model in
    /// `assets/models/<env>-wsil`.
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "rrt-star,sil-rrt-star,sil-rrt-star-wsil"
    )]
    planners: Vec<Combination>,
    /// The file to write.
    #[arg(long, default_value = "screenshots/trajectory-grid.png")]
    out: PathBuf,
    /// `png` or `svg` (vector 2D cells, text as text). Without it, the
    /// extension of --out decides, and a name without one gets `.png`.
    #[arg(long, value_parser = named::<Format>())]
    format: Option<Format>,
    /// Side of each cell in pixels.
    #[arg(long, default_value_t = 300)]
    size: u32,
    /// Seed of every plan.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// The sample cap of every plan (default: the protocol's, per planner
    /// and robot).
    #[arg(long)]
    max_samples: Option<usize>,
    #[command(flatten)]
    backend: BackendArgs,
    #[command(flatten)]
    draws: DrawChoice,
}

/// The output file and its format: `--format` wins, then the extension.
pub fn output(out: &std::path::Path, format: Option<Format>) -> Result<(PathBuf, Format)> {
    match (format, Format::of_path(out)) {
        (Some(f), Some(e)) if f != e => bail!(
            "--out {} names a .{} file, but --format is {}",
            out.display(),
            e.name(),
            f.name()
        ),
        (Some(f), _) => Ok((f.apply(out), f)),
        (None, Some(e)) => Ok((out.to_path_buf(), e)),
        (None, None) => Ok((Format::Png.apply(out), Format::Png)),
    }
}

/// Draws cells: through wgpu for PNGs and 3D scenes, as vector shapes for
/// 2D scenes in an SVG. The GPU is opened only when a cell needs it.
struct CellPainter {
    format: Format,
    style: Style,
    renderer: Option<Offscreen>,
    cells: usize,
}

impl CellPainter {
    fn raster(&mut self, frame: &Frame) -> Result<image::RgbaImage> {
        if self.renderer.is_none() {
            self.renderer = Some(Offscreen::headless()?);
        }
        let r = self.renderer.as_mut().expect("opened above");
        Ok(r.render(frame, &self.style)?)
    }

    fn paint(&mut self, frame: &Frame) -> Result<Picture> {
        self.cells += 1;
        if frame.scene.robot.workspace_dims() == 2 && self.format == Format::Svg {
            let id = format!("cell{}", self.cells);
            return Ok(Picture::Vector(silrrt::render::svg::frame(
                frame,
                &self.style,
                0.0,
                0.0,
                &id,
            )));
        }
        Ok(Picture::Raster(self.raster(frame)?))
    }
}

/// A PNG grid's cell, which the painter drew as an image.
fn image_of(p: Picture) -> Result<image::RgbaImage> {
    match p {
        Picture::Raster(img) => Ok(img),
        Picture::Vector(_) => bail!("a vector cell in a PNG grid"),
    }
}

pub fn run(a: FigureArgs) -> Result<()> {
    let columns = &a.planners;
    let (out, format) = output(&a.out, a.format)?;
    let style = Style {
        width: a.size,
        height: a.size,
        ..Default::default()
    };
    let mut painter = CellPainter {
        format,
        style,
        renderer: None,
        cells: 0,
    };
    let mut rows = Vec::new();
    for path in &a.scenes {
        let scene = Scene::load(path)?;
        let env = Env::of_robot(&scene.robot);
        let ends = [scene.start, scene.goal];
        let n = scene.obstacles.len();
        let mut cells = vec![Cell {
            picture: painter.paint(&Frame::scene_only(&scene, &ends))?,
            caption: format!("{n} obstacle{}", if n == 1 { "" } else { "s" }),
        }];
        for col in columns {
            let role = col.model;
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
            let request = PlanRequest {
                draws: a.draws.clone(),
                seed: a.seed,
                max_samples: a.max_samples,
                ..PlanRequest::new(*col)
            };
            let resolved = request.resolve(&scene.robot)?;
            let settings = PlanSettings {
                record_events: true,
                ..resolved.settings.clone()
            };
            let device = a.backend.device_for(&resolved);
            let out = run_request(&scene, &resolved, &settings, &device)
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
                picture: painter.paint(&frame)?,
                caption: match out.cost {
                    Some(c) => format!("{} samples, length {c:.1}", out.samples),
                    None => format!("failed after {} samples", out.samples),
                },
            });
        }
        rows.push((format!("{} ({})", scene.name, env.label()), cells));
    }
    let titles: Vec<String> = std::iter::once("Scene".to_string())
        .chain(columns.iter().map(|c| c.label()))
        .collect();
    let nrows = rows.len();
    let (width, height) = match format {
        Format::Png => {
            let rows = rows
                .into_iter()
                .map(|(t, cells)| {
                    let cells = cells
                        .into_iter()
                        .map(|c| {
                            Ok(Cell {
                                picture: image_of(c.picture)?,
                                caption: c.caption,
                            })
                        })
                        .collect::<Result<Vec<_>>>()?;
                    Ok((t, cells))
                })
                .collect::<Result<Vec<_>>>()?;
            let img = compose(&titles, &rows);
            silrrt::render::save_png(&img, &out)
                .with_context(|| format!("writing {}", out.display()))?;
            img.dimensions()
        }
        Format::Svg => {
            let doc = compose_svg((a.size, a.size), &titles, rows)
                .with_context(|| format!("embedding a 3D cell in {}", out.display()))?;
            let size =
                silrrt::render::grid::Layout::new((a.size, a.size), titles.len(), nrows).size();
            silrrt::render::format::save_svg(&doc.to_string(), &out)
                .with_context(|| format!("writing {}", out.display()))?;
            size
        }
    };
    println!(
        "wrote {} ({width}×{height}, {nrows} rows, {} columns)",
        out.display(),
        titles.len()
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_format_comes_from_the_flag_then_the_extension() {
        let p = std::path::Path::new;
        assert_eq!(
            output(p("a/g.svg"), None).unwrap(),
            (p("a/g.svg").into(), Format::Svg)
        );
        assert_eq!(
            output(p("a/g"), None).unwrap(),
            (p("a/g.png").into(), Format::Png)
        );
        assert_eq!(
            output(p("a/g"), Some(Format::Svg)).unwrap(),
            (p("a/g.svg").into(), Format::Svg)
        );
        let e = output(p("a/g.png"), Some(Format::Svg))
            .unwrap_err()
            .to_string();
        assert!(e.contains("a/g.png") && e.contains("svg"), "{e}");
    }
}

//! ROS occupancy maps: a `map.yaml` (the map server's format: image,
//! resolution, origin, thresholds) beside a PGM or PNG, as a 2D scene whose
//! obstacles are the occupied cells merged into boxes ([`crate::grid`]),
//! exactly: no free cell becomes occupied and no occupied cell free.
//!
//! A pixel's occupancy is the map server's: `p = (255 - v) / 255` for the
//! mean `v` of its colour channels (`v / 255` with `negate: 1`; `mode: raw`
//! reads `v` as a percentage). A cell is occupied above `occupied_thresh`,
//! free below `free_thresh`, and unknown between; unknown cells are
//! obstacles unless the caller says otherwise.

use crate::grid::merge_cells;
use crate::{ImportError, Imported};
use serde::Deserialize;
use silrrt_core::config::Config;
use silrrt_core::geometry::{Bounds, Obstacle};
use silrrt_core::robot::Robot;
use silrrt_core::scene::{Scene, SceneLengths, SceneParts};
use std::path::Path;

/// The largest map side, in cells, that an import reads.
pub const MAX_MAP_SIDE: u32 = 8192;

/// The fields of a `map.yaml` that the map server reads.
#[derive(Clone, Debug, Deserialize)]
pub struct MapYaml {
    /// The image, relative to the YAML file.
    pub image: String,
    /// Metres per cell.
    pub resolution: f64,
    /// The pose `[x, y, yaw]` of the lower-left cell's corner.
    pub origin: Vec<f64>,
    /// 1 reads white as occupied.
    #[serde(default)]
    pub negate: u8,
    /// Cells whose occupancy is above this are obstacles.
    pub occupied_thresh: f64,
    /// Cells whose occupancy is below this are free.
    pub free_thresh: f64,
    /// `trinary` (the default), `scale` or `raw`.
    #[serde(default)]
    pub mode: Option<String>,
}

/// What the map does not say: the robot and, optionally, its endpoints.
#[derive(Clone, Debug)]
pub struct RosMapOptions {
    /// The robot (2D: a point, the rigid body or the snake).
    pub robot: Robot,
    /// The start configuration; `None` picks one (see [`import`]).
    pub start: Option<Vec<f64>>,
    /// The goal configuration; `None` picks one.
    pub goal: Option<Vec<f64>>,
    /// Whether unknown cells are free (they are obstacles by default).
    pub unknown_is_free: bool,
}

/// How a map cell reads.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Cell {
    Free,
    Occupied,
    Unknown,
}

/// Imports the map at `yaml`. Without endpoints in `options`, the start is
/// the valid cell centre nearest the map's lower-left corner and the goal
/// the valid one farthest from it through free cells (heading and joints
/// zero), so the two are connected in the grid.
pub fn import(yaml: &Path, options: &RosMapOptions) -> Result<Imported, ImportError> {
    let file = yaml.display().to_string();
    let text = crate::read_text(yaml)?;
    let map: MapYaml = serde_saphyr::from_str(&text)
        .map_err(|e| ImportError::field(&file, "map.yaml", e.to_string()))?;
    let mut notes = Vec::new();
    check_map(&file, &map)?;
    if options.robot.workspace_dims() != 2 {
        return Err(ImportError::field(
            &file,
            "robot",
            "a map is 2D; the point3d robot needs a 3D scene",
        ));
    }
    let image_path = yaml.parent().unwrap_or(Path::new(".")).join(&map.image);
    let bytes = std::fs::read(&image_path).map_err(|e| {
        ImportError::field(
            &file,
            "image",
            format!("cannot read {}: {e}", image_path.display()),
        )
    })?;
    let mut reader = image::ImageReader::new(std::io::Cursor::new(&bytes))
        .with_guessed_format()
        .map_err(|e| ImportError::field(&file, "image", e.to_string()))?;
    let mut limits = image::Limits::default();
    limits.max_image_width = Some(MAX_MAP_SIDE);
    limits.max_image_height = Some(MAX_MAP_SIDE);
    reader.limits(limits);
    let image = reader
        .decode()
        .map_err(|e| {
            ImportError::field(
                &file,
                "image",
                format!("{} is not a readable image: {e}", image_path.display()),
            )
        })?
        .to_rgb8();
    let (w, h) = (image.width() as usize, image.height() as usize);
    let cells: Vec<Cell> = image.pixels().map(|p| classify(&map, p.0)).collect();
    let unknown = cells.iter().filter(|c| **c == Cell::Unknown).count();
    if unknown > 0 {
        let as_what = if options.unknown_is_free {
            "free"
        } else {
            "obstacles"
        };
        notes.push(format!("{unknown} unknown cells are {as_what}"));
    }
    let occupied: Vec<bool> = cells
        .iter()
        .map(|c| match c {
            Cell::Occupied => true,
            Cell::Unknown => !options.unknown_is_free,
            Cell::Free => false,
        })
        .collect();
    let rects = merge_cells(&occupied, w, h);
    let filled = occupied.iter().filter(|o| **o).count();
    notes.push(format!(
        "{filled} occupied cells merged exactly into {} boxes",
        rects.len()
    ));
    if map.origin[2] != 0.0 {
        notes.push(format!(
            "origin yaw {} dropped: the scene is in the map's own frame",
            map.origin[2]
        ));
    }
    let (res, ox, oy) = (map.resolution, map.origin[0], map.origin[1]);
    let obstacles = rects
        .iter()
        .map(|r| {
            let half = [0.5 * r.width as f64 * res, 0.5 * r.height as f64 * res];
            // Row 0 is the image's top: the map's highest y.
            let bottom = (h - r.row - r.height) as f64;
            Obstacle::Box2d {
                center: [
                    ox + r.col as f64 * res + half[0],
                    oy + bottom * res + half[1],
                ],
                half_extents: half,
                angle: 0.0,
            }
        })
        .collect();
    let bounds = Bounds::new(&[ox, oy], &[ox + w as f64 * res, oy + h as f64 * res]);
    let lengths = SceneLengths::default_for(&bounds);
    let name = Path::new(&map.image)
        .file_stem()
        .map_or("map".into(), |s| s.to_string_lossy().into_owned());
    let mut parts = SceneParts {
        name: format!("ROS map {name}"),
        robot: options.robot,
        bounds,
        obstacles,
        start: Config::zeros(options.robot.dims()),
        goal: Config::zeros(options.robot.dims()),
        goal_radius: lengths.goal_radius,
        collision_resolution: lengths.collision_resolution,
        step_size: lengths.step_size,
    };
    let draft = Scene::draft(parts.clone()).map_err(|error| ImportError::Scene {
        file: file.clone(),
        error,
    })?;
    let (start, goal) = match (&options.start, &options.goal) {
        (Some(s), Some(g)) => (config(&file, "start", s)?, config(&file, "goal", g)?),
        _ => {
            let (s, g) = pick_endpoints(&draft, &occupied, w, h, res, ox, oy)
                .ok_or_else(|| ImportError::field(&file, "image", "no free cell fits the robot"))?;
            notes.push(format!(
                "start {:?} and goal {:?} picked: the valid cells nearest the lower-left corner and farthest from it through free cells",
                s.as_slice(),
                g.as_slice()
            ));
            (
                options
                    .start
                    .as_ref()
                    .map_or(Ok(s), |v| config(&file, "start", v))?,
                options
                    .goal
                    .as_ref()
                    .map_or(Ok(g), |v| config(&file, "goal", v))?,
            )
        }
    };
    parts.start = start;
    parts.goal = goal;
    let scene = Scene::new(parts).map_err(|error| ImportError::Scene { file, error })?;
    Ok(Imported { scene, notes })
}

fn check_map(file: &str, map: &MapYaml) -> Result<(), ImportError> {
    let bad = |field: &str, problem: String| Err(ImportError::field(file, field, problem));
    if !(map.resolution.is_finite() && map.resolution > 0.0) {
        return bad(
            "resolution",
            format!("must be a positive number, got {}", map.resolution),
        );
    }
    if map.origin.len() != 3 || map.origin.iter().any(|v| !v.is_finite()) {
        return bad(
            "origin",
            format!(
                "must be three finite numbers [x, y, yaw], got {:?}",
                map.origin
            ),
        );
    }
    for (field, t) in [
        ("occupied_thresh", map.occupied_thresh),
        ("free_thresh", map.free_thresh),
    ] {
        if !(0.0..=1.0).contains(&t) {
            return bad(field, format!("must be in [0, 1], got {t}"));
        }
    }
    if map.free_thresh > map.occupied_thresh {
        return bad(
            "free_thresh",
            format!(
                "must not exceed occupied_thresh ({}), got {}",
                map.occupied_thresh, map.free_thresh
            ),
        );
    }
    if map.negate > 1 {
        return bad("negate", format!("must be 0 or 1, got {}", map.negate));
    }
    match map.mode.as_deref() {
        None | Some("trinary" | "scale" | "raw") => Ok(()),
        Some(other) => bad(
            "mode",
            format!("must be trinary, scale or raw, got {other:?}"),
        ),
    }
}

/// A pixel's cell, by the map server's rule.
fn classify(map: &MapYaml, rgb: [u8; 3]) -> Cell {
    let v = (rgb[0] as f64 + rgb[1] as f64 + rgb[2] as f64) / 3.0;
    let p = if map.mode.as_deref() == Some("raw") {
        if v > 100.0 {
            return Cell::Unknown;
        }
        v / 100.0
    } else if map.negate == 1 {
        v / 255.0
    } else {
        (255.0 - v) / 255.0
    };
    if p > map.occupied_thresh {
        Cell::Occupied
    } else if p < map.free_thresh {
        Cell::Free
    } else {
        Cell::Unknown
    }
}

fn config(file: &str, field: &str, v: &[f64]) -> Result<Config, ImportError> {
    Config::from_slice(v).ok_or_else(|| ImportError::field(file, field, "needs numbers"))
}

/// The valid cell centre nearest the lower-left corner, and the valid one
/// farthest from it by a breadth-first walk over free cells.
fn pick_endpoints(
    scene: &Scene,
    occupied: &[bool],
    w: usize,
    h: usize,
    res: f64,
    ox: f64,
    oy: f64,
) -> Option<(Config, Config)> {
    let at = |i: usize| {
        let (c, r) = (i % w, i / w);
        let mut q = vec![0.0; scene.robot.dims()];
        q[0] = ox + (c as f64 + 0.5) * res;
        q[1] = oy + ((h - 1 - r) as f64 + 0.5) * res;
        Config::from_slice(&q)
    };
    let valid = |i: usize| !occupied[i] && at(i).is_some_and(|q| scene.diagnose(&q).is_ok());
    // Cells in order of their distance (in cells) from the lower-left
    // corner, so that the robot is fitted only until one fits: diagonal
    // `d` holds column `c` of row `h - 1 - (d - c)`.
    let first = (0..w + h - 1)
        .flat_map(|d| {
            // Right to left, so that a tie goes to the upper cell, the first
            // in the image's order.
            (d.saturating_sub(h - 1)..=d.min(w - 1))
                .rev()
                .map(move |c| (h - 1 - (d - c)) * w + c)
        })
        .find(|&i| valid(i))?;
    let mut seen = vec![false; w * h];
    let mut order = vec![first];
    seen[first] = true;
    let mut head = 0;
    while let Some(&i) = order.get(head) {
        head += 1;
        let (c, r) = (i % w, i / w);
        let neighbours = [
            (c > 0).then(|| i - 1),
            (c + 1 < w).then(|| i + 1),
            (r > 0).then(|| i - w),
            (r + 1 < h).then(|| i + w),
        ];
        for j in neighbours.into_iter().flatten() {
            if !seen[j] && !occupied[j] {
                seen[j] = true;
                order.push(j);
            }
        }
    }
    // The last reached cell the robot fits in.
    let last_valid = order
        .iter()
        .rev()
        .copied()
        .find(|&i| valid(i))
        .unwrap_or(first);
    Some((at(first)?, at(last_valid)?))
}

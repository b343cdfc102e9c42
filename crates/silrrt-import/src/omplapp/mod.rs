//! OMPL.app's planar problems (`resources/2D/*.cfg`): the `[problem]`
//! section names a robot and a world mesh (COLLADA), the start and goal
//! poses and the volume; the scene is planned at its own scale.
//!
//! The projection is OMPL.app's: a mesh's centre is the mean of its
//! vertices, the robot moves in the plane `z = 0` with its centre at the
//! pose, and collisions are between the meshes in 3D, so a world triangle
//! counts where its heights overlap the robot's (centred) heights, as its
//! shadow on the plane. The world's shadows are merged into convex polygons
//! ([`convex`]); the robot becomes the smallest rectangle about its centre
//! that contains its shadow, with a note when that rectangle is larger
//! than the robot. OMPL's SE(2) metric weighs the heading by 0.5, so the
//! rigid body's angle weight is 0.5.

pub mod collada;
pub mod convex;

use crate::{ImportError, Imported};
use silrrt_core::config::Config;
use silrrt_core::geometry::polygon::signed_area;
use silrrt_core::geometry::{Bounds, Obstacle};
use silrrt_core::robot::{Rigid2d, Robot};
use silrrt_core::scene::{Scene, SceneLengths, SceneParts};
use std::path::Path;

/// The heading's weight in OMPL's SE(2) distance.
pub const OMPL_SE2_ANGLE_WEIGHT: f64 = 0.5;

/// The `[problem]` section of a problem file.
#[derive(Clone, Debug, PartialEq)]
pub struct Problem {
    /// `name`, else the file's stem.
    pub name: String,
    /// The robot mesh, relative to the `.cfg`.
    pub robot: String,
    /// The world mesh, relative to the `.cfg`.
    pub world: String,
    /// `start.x`, `start.y`, `start.theta`.
    pub start: [f64; 3],
    /// `goal.x`, `goal.y`, `goal.theta`.
    pub goal: [f64; 3],
    /// `volume.min.x`, `volume.min.y`.
    pub volume_min: [f64; 2],
    /// `volume.max.x`, `volume.max.y`.
    pub volume_max: [f64; 2],
}

/// Reads the `[problem]` section of `file`'s text.
pub fn read_problem(file: &str, text: &str) -> Result<Problem, ImportError> {
    let ini = ini::Ini::load_from_str(text)
        .map_err(|e| ImportError::field(file, format!("line {}", e.line), e.msg.to_string()))?;
    let section = ini.section(Some("problem")).ok_or_else(|| {
        ImportError::field(file, "[problem]", "the file has no [problem] section")
    })?;
    let text_of = |key: &str| {
        section
            .get(key)
            .map(str::trim)
            .filter(|v| !v.is_empty())
            .ok_or_else(|| ImportError::field(file, format!("problem.{key}"), "is missing"))
    };
    let number = |key: &str| -> Result<f64, ImportError> {
        let v = text_of(key)?;
        match v.parse::<f64>() {
            Ok(x) if x.is_finite() => Ok(x),
            _ => Err(ImportError::field(
                file,
                format!("problem.{key}"),
                format!("{v:?} is not a finite number"),
            )),
        }
    };
    if section.get("start.z").is_some() || section.get("goal.z").is_some() {
        return Err(ImportError::field(
            file,
            "problem.start.z",
            "a 3D problem; silrrt imports OMPL.app's planar (SE(2)) problems",
        ));
    }
    let stem = Path::new(file)
        .file_stem()
        .map_or(String::new(), |s| s.to_string_lossy().into_owned());
    Ok(Problem {
        name: section.get("name").map_or(stem, |s| s.trim().to_string()),
        robot: text_of("robot")?.to_string(),
        world: text_of("world")?.to_string(),
        start: [
            number("start.x")?,
            number("start.y")?,
            number("start.theta")?,
        ],
        goal: [number("goal.x")?, number("goal.y")?, number("goal.theta")?],
        volume_min: [number("volume.min.x")?, number("volume.min.y")?],
        volume_max: [number("volume.max.x")?, number("volume.max.y")?],
    })
}

/// Imports the problem file at `cfg` and its two meshes.
pub fn import(cfg: &Path) -> Result<Imported, ImportError> {
    let file = cfg.display().to_string();
    let problem = read_problem(&file, &crate::read_text(cfg)?)?;
    let dir = cfg.parent().unwrap_or(Path::new("."));
    let mesh_of = |name: &str| -> Result<collada::Mesh, ImportError> {
        let path = dir.join(name);
        let text = crate::read_text(&path)?;
        collada::read_mesh(&path.display().to_string(), &text)
    };
    let robot_mesh = mesh_of(&problem.robot)?;
    let world_mesh = mesh_of(&problem.world)?;
    let mut notes = Vec::new();

    let centre = mean(&robot_mesh.positions);
    let (zlo, zhi) = heights(robot_mesh.triangles.iter().flatten(), centre[2]);
    let robot_shadow: Vec<[[f64; 2]; 3]> = robot_mesh
        .triangles
        .iter()
        .map(|t| t.map(|p| [p[0] - centre[0], p[1] - centre[1]]))
        .collect();
    let (lo, hi) = robot_shadow.iter().flatten().fold(
        ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]),
        |(lo, hi), p| {
            (
                [lo[0].min(p[0]), lo[1].min(p[1])],
                [hi[0].max(p[0]), hi[1].max(p[1])],
            )
        },
    );
    let half = [0.5 * (hi[0] - lo[0]), 0.5 * (hi[1] - lo[1])];
    let offset = [0.5 * (hi[0] + lo[0]), 0.5 * (hi[1] + lo[1])];
    if !(half[0] > 0.0 && half[1] > 0.0) {
        return Err(ImportError::field(
            &file,
            "problem.robot",
            format!(
                "{}: the robot's shadow on the plane has no area",
                problem.robot
            ),
        ));
    }
    let filled = coverage(&robot_shadow, lo, hi);
    if filled.is_none() {
        notes.push(format!(
            "the robot {} has more than {MAX_COVERAGE_TRIANGLES} triangles: how much of its rectangle it fills is not measured",
            problem.robot
        ));
    }
    if let Some(filled) = filled.filter(|f| *f < 0.98) {
        notes.push(format!(
            "the robot {} is not a rectangle: its shadow fills {:.0}% of the {:.3} × {:.3} rectangle silrrt plans for (a pose valid for silrrt is valid for OMPL.app, not always the reverse)",
            problem.robot,
            100.0 * filled,
            2.0 * half[0],
            2.0 * half[1],
        ));
    }
    if offset != [0.0, 0.0] {
        notes.push(format!(
            "the middle of the robot's rectangle is ({:.3}, {:.3}) from its centre (the mean of its vertices, which OMPL.app places at the pose), in the robot's frame",
            offset[0], offset[1]
        ));
    }
    let size = (problem.volume_max[0] - problem.volume_min[0])
        .max(problem.volume_max[1] - problem.volume_min[1]);

    let mut above = 0;
    let world_shadow: Vec<[[f64; 2]; 3]> = world_mesh
        .triangles
        .iter()
        .filter(|t| {
            let (lo, hi) = heights(t.iter(), 0.0);
            let meets = lo <= zhi && hi >= zlo;
            above += usize::from(!meets);
            meets
        })
        .map(|t| t.map(|p| [p[0], p[1]]))
        .collect();
    if above > 0 {
        notes.push(format!(
            "{above} world triangles lie above or below the robot's heights and are left out"
        ));
    }
    let cover = convex::convex_cover(&world_shadow, size);
    notes.push(format!(
        "{} world triangles ({} repeated, {} upright) merged into {} convex polygons",
        world_mesh.triangles.len(),
        cover.duplicates,
        cover.degenerate,
        cover.polygons.len()
    ));
    let thickness = WALL_THICKNESS * size;
    if !cover.walls.is_empty() {
        notes.push(format!(
            "{} upright faces with no solid under them became walls {thickness:.2e} thick",
            cover.walls.len()
        ));
    }
    for (name, m) in [(&problem.robot, &robot_mesh), (&problem.world, &world_mesh)] {
        if m.skipped_lines > 0 {
            notes.push(format!(
                "{name}: {} line primitives skipped",
                m.skipped_lines
            ));
        }
    }
    notes.push(format!(
        "the heading weighs {OMPL_SE2_ANGLE_WEIGHT} in the metric, as in OMPL's SE(2) space (silrrt's metric is Euclidean, OMPL's a weighted sum)"
    ));

    let bounds = Bounds::new(&problem.volume_min, &problem.volume_max);
    let lengths = SceneLengths::default_for(&bounds);
    let parts = SceneParts {
        name: format!("OMPL.app {}", problem.name),
        robot: Robot::Rigid2d(Rigid2d {
            half_extents: half,
            angle_weight: OMPL_SE2_ANGLE_WEIGHT,
            offset,
        }),
        bounds,
        obstacles: cover
            .polygons
            .into_iter()
            .chain(cover.walls.iter().map(|w| wall(*w, thickness)))
            .map(|vertices| Obstacle::Polygon2d { vertices })
            .collect(),
        start: Config::from_slice(&problem.start).unwrap_or_else(|| Config::zeros(3)),
        goal: Config::from_slice(&problem.goal).unwrap_or_else(|| Config::zeros(3)),
        goal_radius: lengths.goal_radius,
        collision_resolution: lengths.collision_resolution,
        step_size: lengths.step_size,
    };
    let scene = Scene::new(parts).map_err(|error| ImportError::Scene { file, error })?;
    Ok(Imported { scene, notes })
}

/// How thick an upright face with no solid under it becomes, against the
/// scene's size: it blocks the robot as the face does in 3D.
pub const WALL_THICKNESS: f64 = 1e-4;

/// The rectangle `thickness` wide about the segment `a`–`b`,
/// counter-clockwise.
fn wall([a, b]: [[f64; 2]; 2], thickness: f64) -> Vec<[f64; 2]> {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let len = dx.hypot(dy);
    let (nx, ny) = (-dy / len * 0.5 * thickness, dx / len * 0.5 * thickness);
    vec![
        [a[0] - nx, a[1] - ny],
        [b[0] - nx, b[1] - ny],
        [b[0] + nx, b[1] + ny],
        [a[0] + nx, a[1] + ny],
    ]
}

/// Cells along each side of the grid that [`coverage`] counts on.
const COVERAGE_CELLS: usize = 200;

/// Robots with more triangles than this are not measured by [`coverage`].
pub const MAX_COVERAGE_TRIANGLES: usize = 5000;

/// The share of the box `lo`–`hi` that the triangles cover, counted on a
/// grid of cell centres; `None` for more than [`MAX_COVERAGE_TRIANGLES`].
fn coverage(triangles: &[[[f64; 2]; 3]], lo: [f64; 2], hi: [f64; 2]) -> Option<f64> {
    use silrrt_core::geometry::polygon::cross;
    if triangles.len() > MAX_COVERAGE_TRIANGLES {
        return None;
    }
    let n = COVERAGE_CELLS;
    let inside = |t: &[[f64; 2]; 3], p: [f64; 2]| {
        let (a, b, c) = (
            cross(t[0], t[1], p),
            cross(t[1], t[2], p),
            cross(t[2], t[0], p),
        );
        (a >= 0.0 && b >= 0.0 && c >= 0.0) || (a <= 0.0 && b <= 0.0 && c <= 0.0)
    };
    let solid: Vec<&[[f64; 2]; 3]> = triangles
        .iter()
        .filter(|t| signed_area(*t) != 0.0)
        .collect();
    let mut covered = 0;
    for i in 0..n {
        for j in 0..n {
            let p = [
                lo[0] + (i as f64 + 0.5) / n as f64 * (hi[0] - lo[0]),
                lo[1] + (j as f64 + 0.5) / n as f64 * (hi[1] - lo[1]),
            ];
            covered += usize::from(solid.iter().any(|t| inside(t, p)));
        }
    }
    Some(covered as f64 / (n * n) as f64)
}

fn mean(points: &[[f64; 3]]) -> [f64; 3] {
    let n = points.len().max(1) as f64;
    let mut m = [0.0; 3];
    for p in points {
        for i in 0..3 {
            m[i] += p[i] / n;
        }
    }
    m
}

/// The lowest and highest `z - centre` over the points.
fn heights<'a>(points: impl Iterator<Item = &'a [f64; 3]>, centre: f64) -> (f64, f64) {
    points.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
        (lo.min(p[2] - centre), hi.max(p[2] - centre))
    })
}

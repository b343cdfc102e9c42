//! Logs a scene and a search snapshot as Rerun archetypes, one entity per
//! layer, so that a viewer user can toggle obstacles, trees, the sample, the
//! Gaussian and the path independently of the rendered frame.

use super::Recorder;
use crate::rerun;
use silrrt_core::config::Config;
use silrrt_core::geometry::obstacle::{Obstacle, box3d_rotation, rect_corners};
use silrrt_core::planner::replay::{SearchSnapshot, TreeSnapshot};
use silrrt_core::scene::Scene;
use silrrt_render::palette::{self, Rgba};

fn color(c: Rgba) -> rerun::Color {
    rerun::Color::from_unmultiplied_rgba(c[0], c[1], c[2], c[3])
}

fn p2(robot: &silrrt_core::robot::Robot, q: &Config) -> [f32; 2] {
    let p = robot.position(q);
    [p[0] as f32, p[1] as f32]
}

fn p3(robot: &silrrt_core::robot::Robot, q: &Config) -> [f32; 3] {
    let p = robot.position(q);
    [
        p[0] as f32,
        p[1] as f32,
        p.get(2).copied().unwrap_or(0.0) as f32,
    ]
}

/// Whether the scene's workspace is 3D.
fn is_3d(scene: &Scene) -> bool {
    scene.robot.workspace_dims() == 3
}

/// Logs a scene (bounds, obstacles, start, goal) under `base` (e.g.
/// `scene`): on no timeline when `timeless`, else at the current time (WSIL
/// episodes, whose scene changes).
pub fn log_scene(rec: &Recorder, base: &str, scene: &Scene, timeless: bool) {
    if !rec.is_enabled() {
        return;
    }
    let log = |path: &str, what: &dyn rerun::AsComponents| {
        let path = format!("{base}/{path}");
        let r = if timeless {
            rec.stream().log_static(path.as_str(), what)
        } else {
            rec.stream().log(path.as_str(), what)
        };
        if let Err(e) = r {
            eprintln!("warning: rerun: {path}: {e}");
        }
    };
    let b = &scene.bounds;
    if is_3d(scene) {
        log_scene_3d(&log, scene);
    } else {
        let (mut bc, mut br) = (vec![], vec![]);
        for o in &scene.obstacles {
            if let Obstacle::Ball2d { center, radius } = *o {
                bc.push([center[0] as f32, center[1] as f32]);
                br.push([radius as f32, radius as f32]);
            }
        }
        // Rerun's Boxes2D are axis-aligned: rotated boxes go in as closed
        // strips, and so do polygons.
        let strips: Vec<Vec<[f32; 2]>> = scene
            .obstacles
            .iter()
            .filter_map(|o| match *o {
                Obstacle::Box2d {
                    center,
                    half_extents,
                    angle,
                } => {
                    let c = rect_corners(center, half_extents, angle);
                    Some(closed_strip(&c))
                }
                _ => None,
            })
            .collect();
        let polygons: Vec<Vec<[f32; 2]>> = scene
            .obstacles
            .iter()
            .filter_map(|o| match o {
                Obstacle::Polygon2d { vertices } => Some(closed_strip(vertices)),
                _ => None,
            })
            .collect();
        if !polygons.is_empty() {
            log(
                "obstacles/polygons",
                &rerun::LineStrips2D::new(polygons).with_colors([color(palette::OBSTACLE)]),
            );
        }
        log(
            "bounds",
            &rerun::Boxes2D::from_mins_and_sizes(
                [[b.min[0] as f32, b.min[1] as f32]],
                [[b.extent(0) as f32, b.extent(1) as f32]],
            )
            .with_colors([color(palette::BOUNDS)]),
        );
        log(
            "obstacles/boxes",
            &rerun::LineStrips2D::new(strips).with_colors([color(palette::OBSTACLE)]),
        );
        log(
            "obstacles/balls",
            &rerun::Ellipses2D::from_centers_and_half_sizes(bc, br)
                .with_colors([color(palette::OBSTACLE)]),
        );
        let r = scene.goal_radius as f32;
        log(
            "goal",
            &rerun::Ellipses2D::from_centers_and_half_sizes(
                [p2(&scene.robot, &scene.goal)],
                [[r, r]],
            )
            .with_colors([color(palette::START)]),
        );
        log(
            "start",
            &rerun::Points2D::new([p2(&scene.robot, &scene.start)])
                .with_radii([0.3])
                .with_colors([color(palette::START)]),
        );
    }
}

fn log_scene_3d(log: &dyn Fn(&str, &dyn rerun::AsComponents), scene: &Scene) {
    let b = &scene.bounds;
    let (mut centers, mut halves, mut quats) = (vec![], vec![], vec![]);
    let (mut bc, mut br) = (vec![], vec![]);
    for o in &scene.obstacles {
        match *o {
            Obstacle::Box3d {
                center,
                half_extents,
                rotation,
            } => {
                centers.push(center.map(|v| v as f32));
                halves.push(half_extents.map(|v| v as f32));
                let q = box3d_rotation(rotation).as_quat();
                quats.push(rerun::Quaternion::from_xyzw(q.to_array()));
            }
            Obstacle::Ball3d { center, radius } => {
                bc.push(center.map(|v| v as f32));
                br.push(radius as f32);
            }
            _ => {}
        }
    }
    log(
        "bounds",
        &rerun::Boxes3D::from_mins_and_sizes(
            [[b.min[0] as f32, b.min[1] as f32, b.min[2] as f32]],
            [[b.extent(0) as f32, b.extent(1) as f32, b.extent(2) as f32]],
        )
        .with_colors([color(palette::BOUNDS)]),
    );
    log(
        "obstacles/boxes",
        &rerun::Boxes3D::from_centers_and_half_sizes(centers, halves)
            .with_quaternions(quats)
            .with_fill_mode(rerun::FillMode::Solid)
            .with_colors([color(palette::OBSTACLE)]),
    );
    log(
        "obstacles/balls",
        &rerun::Ellipsoids3D::from_centers_and_radii(bc, br)
            .with_fill_mode(rerun::FillMode::Solid)
            .with_colors([color(palette::OBSTACLE)]),
    );
    log(
        "goal",
        &rerun::Ellipsoids3D::from_centers_and_radii(
            [p3(&scene.robot, &scene.goal)],
            [scene.goal_radius as f32],
        )
        .with_colors([color(palette::START)]),
    );
    log(
        "start",
        &rerun::Points3D::new([p3(&scene.robot, &scene.start)])
            .with_radii([0.3])
            .with_colors([color(palette::START)]),
    );
}

fn tree_strips_2d(scene: &Scene, t: &TreeSnapshot) -> Vec<[[f32; 2]; 2]> {
    t.edges()
        .map(|(a, b)| [p2(&scene.robot, a), p2(&scene.robot, b)])
        .collect()
}

fn tree_strips_3d(scene: &Scene, t: &TreeSnapshot) -> Vec<[[f32; 3]; 2]> {
    t.edges()
        .map(|(a, b)| [p3(&scene.robot, a), p3(&scene.robot, b)])
        .collect()
}

/// Logs the trees, the latest sample and its Gaussian under `base` (e.g.
/// `search`), at the recorder's current time.
pub fn log_snapshot(rec: &Recorder, base: &str, scene: &Scene, snap: &SearchSnapshot) {
    if !rec.is_enabled() {
        return;
    }
    let s = base;
    let trees = [
        ("forward_tree", &snap.forward, palette::FORWARD_TREE),
        ("backward_tree", &snap.backward, palette::BACKWARD_TREE),
    ];
    for (name, tree, c) in trees {
        let path = format!("{s}/{name}");
        if is_3d(scene) {
            rec.log(
                &path,
                &rerun::LineStrips3D::new(tree_strips_3d(scene, tree)).with_colors([color(c)]),
            );
        } else {
            rec.log(
                &path,
                &rerun::LineStrips2D::new(tree_strips_2d(scene, tree)).with_colors([color(c)]),
            );
        }
    }
    if let Some(last) = &snap.last_sample {
        let g = last.gaussian;
        if is_3d(scene) {
            rec.log(
                &format!("{s}/sample"),
                &rerun::Points3D::new([p3(&scene.robot, &last.config)])
                    .with_radii([0.2])
                    .with_colors([color(palette::SAMPLE)]),
            );
            if let Some(g) = g {
                let c = p3(&scene.robot, &g.mean);
                let h = p3(&scene.robot, &g.std);
                rec.log(
                    &format!("{s}/gaussian"),
                    &rerun::Ellipsoids3D::from_centers_and_half_sizes(
                        [c, c],
                        [h, h.map(|v| 2.0 * v)],
                    )
                    .with_colors([color(palette::GAUSSIAN)]),
                );
            }
        } else {
            rec.log(
                &format!("{s}/sample"),
                &rerun::Points2D::new([p2(&scene.robot, &last.config)])
                    .with_radii([0.2])
                    .with_colors([color(palette::SAMPLE)]),
            );
            if let Some(g) = g {
                let c = p2(&scene.robot, &g.mean);
                let h = p2(&scene.robot, &g.std);
                rec.log(
                    &format!("{s}/gaussian"),
                    &rerun::Ellipses2D::from_centers_and_half_sizes(
                        [c, c],
                        [h, h.map(|v| 2.0 * v)],
                    )
                    .with_colors([color(palette::GAUSSIAN)]),
                );
            }
        }
    }
}

/// Logs the final path under `base/path`.
pub fn log_path(rec: &Recorder, base: &str, scene: &Scene, path: &[Config]) {
    if !rec.is_enabled() || path.is_empty() {
        return;
    }
    let p = format!("{base}/path");
    if is_3d(scene) {
        let pts: Vec<[f32; 3]> = path.iter().map(|q| p3(&scene.robot, q)).collect();
        rec.log(
            &p,
            &rerun::LineStrips3D::new([pts])
                .with_radii([0.08])
                .with_colors([color(palette::PATH)]),
        );
    } else {
        let pts: Vec<[f32; 2]> = path.iter().map(|q| p2(&scene.robot, q)).collect();
        rec.log(
            &p,
            &rerun::LineStrips2D::new([pts])
                .with_radii([0.08])
                .with_colors([color(palette::PATH)]),
        );
    }
}

/// A closed outline as a line strip: the corners, then the first again.
fn closed_strip(corners: &[[f64; 2]]) -> Vec<[f32; 2]> {
    corners
        .iter()
        .chain(corners.first())
        .map(|p| [p[0] as f32, p[1] as f32])
        .collect()
}

//! Tessellates a 2D frame, painted back to front: the workspace, the goal
//! region, obstacles, trees, the Gaussian, bodies, the path, then markers.

use super::frame::Frame;
use super::mesh::Mesh;
use super::palette;
use super::view::View2;
use glam::Vec2;
use silrrt_core::config::Config;
use silrrt_core::geometry::obstacle::{Obstacle, rect_corners};
use silrrt_core::planner::replay::TreeSnapshot;
use silrrt_core::robot::Robot;

/// Line widths and marker sizes, in pixels.
mod px {
    pub const BOUNDS: f32 = 1.5;
    pub const TREE: f32 = 1.4;
    pub const NODE: f32 = 3.0;
    pub const GAUSSIAN: f32 = 2.0;
    pub const BODY_EDGE: f32 = 1.4;
    pub const PATH: f32 = 5.0;
    pub const START: f32 = 6.0;
    pub const SAMPLE: f32 = 4.0;
}

fn pos(robot: &Robot, q: &Config) -> Vec2 {
    let p = robot.position(q);
    Vec2::new(p[0] as f32, p[1] as f32)
}

fn v2(p: [f64; 2]) -> Vec2 {
    Vec2::new(p[0] as f32, p[1] as f32)
}

fn tree(m: &mut Mesh, robot: &Robot, t: &TreeSnapshot, k: f32, color: palette::Rgba) {
    for (a, b) in t.edges() {
        m.line2(pos(robot, a), pos(robot, b), px::TREE * k, color);
    }
    for q in &t.configs {
        m.disc2(pos(robot, q), px::NODE * 0.5 * k, color);
    }
}

/// The mesh of a 2D frame seen through `view`.
pub fn mesh(frame: &Frame, view: &View2) -> Mesh {
    let k = view.world_per_px();
    let scene = frame.scene;
    let robot = &scene.robot;
    let mut m = Mesh::default();
    let b = &scene.bounds;
    let (lo, hi) = (
        Vec2::new(b.min[0] as f32, b.min[1] as f32),
        Vec2::new(b.max[0] as f32, b.max[1] as f32),
    );
    let corners = [lo, Vec2::new(hi.x, lo.y), hi, Vec2::new(lo.x, hi.y)];
    m.quad2(corners, palette::BACKGROUND);
    m.outline2(&corners, px::BOUNDS * k, palette::BOUNDS);
    let goal = pos(robot, &scene.goal);
    m.disc2(goal, scene.goal_radius as f32, palette::GOAL);
    for o in &scene.obstacles {
        match *o {
            Obstacle::Box2d {
                center,
                half_extents,
                angle,
            } => {
                m.quad2(
                    rect_corners(center, half_extents, angle).map(v2),
                    palette::OBSTACLE,
                );
            }
            Obstacle::Ball2d { center, radius } => {
                m.disc2(v2(center), radius as f32, palette::OBSTACLE)
            }
            _ => {}
        }
    }
    let layers = frame.layers;
    if let Some(s) = frame.search {
        if layers.trees {
            tree(&mut m, robot, &s.backward, k, palette::BACKWARD_TREE);
            tree(&mut m, robot, &s.forward, k, palette::FORWARD_TREE);
        }
        if let (true, Some(g)) = (
            layers.gaussian,
            s.last_sample.as_ref().and_then(|l| l.gaussian),
        ) {
            let c = pos(robot, &g.mean);
            let h = pos(robot, &g.std);
            for sigma in [1.0, 2.0] {
                m.ellipse_ring2(c, h * sigma, px::GAUSSIAN * k, palette::GAUSSIAN);
            }
        }
    }
    if layers.bodies {
        for q in frame.bodies {
            if let Some(body) = robot.body(q) {
                for r in body.rects() {
                    let c = r.corners().map(v2);
                    m.quad2(c, palette::BODY_FILL);
                    m.outline2(&c, px::BODY_EDGE * k, palette::BODY_EDGE);
                }
            }
        }
    }
    if layers.path && frame.path.len() >= 2 {
        let pts: Vec<Vec2> = frame.path.iter().map(|q| pos(robot, q)).collect();
        m.polyline2(&pts, px::PATH * k, palette::PATH);
    }
    m.disc2(pos(robot, &scene.start), px::START * k, palette::START);
    m.disc2(goal, px::START * 0.6 * k, palette::START);
    if let (true, Some(l)) = (layers.sample, frame.search.and_then(|s| s.last_sample)) {
        m.disc2(pos(robot, &l.config), px::SAMPLE * k, palette::SAMPLE);
    }
    m
}

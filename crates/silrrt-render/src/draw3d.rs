//! Tessellates a 3D frame: shaded boxes and balls, the bounds as a wire box,
//! trees as eye-facing lines, the Gaussian as 1σ/2σ rings in the three axis
//! planes, and the path and markers on top of everything.

use super::frame::Frame;
use super::mesh::{Layer, Mesh};
use super::palette;
use super::view::View3;
use glam::Vec3;
use silrrt_core::config::Config;
use silrrt_core::geometry::obstacle::{Obstacle, box3d_rotation};
use silrrt_core::planner::replay::TreeSnapshot;
use silrrt_core::robot::Robot;

mod px {
    pub const BOUNDS: f32 = 1.2;
    pub const TREE: f32 = 1.4;
    pub const NODE: f32 = 3.0;
    pub const GAUSSIAN: f32 = 2.0;
    pub const GOAL: f32 = 1.5;
    pub const PATH: f32 = 5.0;
    pub const START: f32 = 10.0;
    pub const SAMPLE: f32 = 7.0;
}

fn pos(robot: &Robot, q: &Config) -> Vec3 {
    let p = robot.position(q);
    Vec3::new(
        p[0] as f32,
        p[1] as f32,
        p.get(2).copied().unwrap_or(0.0) as f32,
    )
}

fn tree(m: &mut Mesh, robot: &Robot, t: &TreeSnapshot, view: &View3, color: palette::Rgba) {
    let k = view.world_per_px;
    for (a, b) in t.edges() {
        m.line3(
            Layer::Scene,
            pos(robot, a),
            pos(robot, b),
            px::TREE * k,
            view.eye,
            color,
        );
    }
    for q in &t.configs {
        m.dot3(Layer::Scene, pos(robot, q), px::NODE * k, view.eye, color);
    }
}

/// Rings in the XY, XZ and YZ planes of an axis-aligned ellipsoid.
fn axis_rings(
    m: &mut Mesh,
    layer: Layer,
    c: Vec3,
    h: Vec3,
    w: f32,
    view: &View3,
    color: palette::Rgba,
) {
    let (x, y, z) = (Vec3::X * h.x, Vec3::Y * h.y, Vec3::Z * h.z);
    for axes in [(x, y), (x, z), (y, z)] {
        m.ellipse_ring3(layer, c, axes, w, view.eye, color);
    }
}

/// The mesh of a 3D frame seen from `view`.
pub fn mesh(frame: &Frame, view: &View3) -> Mesh {
    let k = view.world_per_px;
    let scene = frame.scene;
    let robot = &scene.robot;
    let mut m = Mesh::default();
    let b = &scene.bounds;
    let lo = Vec3::new(b.min[0] as f32, b.min[1] as f32, b.min[2] as f32);
    let hi = Vec3::new(b.max[0] as f32, b.max[1] as f32, b.max[2] as f32);
    let corner = |i: usize| {
        Vec3::new(
            if i & 1 == 0 { lo.x } else { hi.x },
            if i & 2 == 0 { lo.y } else { hi.y },
            if i & 4 == 0 { lo.z } else { hi.z },
        )
    };
    for i in 0..8usize {
        for bit in [1usize, 2, 4] {
            if i & bit == 0 {
                m.line3(
                    Layer::Scene,
                    corner(i),
                    corner(i | bit),
                    px::BOUNDS * k,
                    view.eye,
                    palette::BOUNDS,
                );
            }
        }
    }
    for o in &scene.obstacles {
        match *o {
            Obstacle::Box3d {
                center,
                half_extents,
                rotation,
            } => {
                let q = box3d_rotation(rotation);
                m.cuboid(
                    Vec3::from_array(center.map(|v| v as f32)),
                    Vec3::from_array(half_extents.map(|v| v as f32)),
                    q.as_quat(),
                    palette::OBSTACLE,
                );
            }
            Obstacle::Ball3d { center, radius } => m.sphere(
                Vec3::from_array(center.map(|v| v as f32)),
                radius as f32,
                palette::OBSTACLE,
            ),
            _ => {}
        }
    }
    let goal = pos(robot, &scene.goal);
    let mut goal_color = palette::START;
    goal_color[3] = 200;
    axis_rings(
        &mut m,
        Layer::Scene,
        goal,
        Vec3::splat(scene.goal_radius as f32),
        px::GOAL * k,
        view,
        goal_color,
    );
    let layers = frame.layers;
    if let Some(s) = frame.search {
        if layers.trees {
            tree(&mut m, robot, &s.backward, view, palette::BACKWARD_TREE);
            tree(&mut m, robot, &s.forward, view, palette::FORWARD_TREE);
        }
        if let (true, Some(g)) = (
            layers.gaussian,
            s.last_sample.as_ref().and_then(|l| l.gaussian),
        ) {
            let c = pos(robot, &g.mean);
            let h = pos(robot, &g.std);
            for sigma in [1.0, 2.0] {
                axis_rings(
                    &mut m,
                    Layer::Overlay,
                    c,
                    h * sigma,
                    px::GAUSSIAN * k,
                    view,
                    palette::GAUSSIAN,
                );
            }
        }
    }
    if layers.path && frame.path.len() >= 2 {
        let pts: Vec<Vec3> = frame.path.iter().map(|q| pos(robot, q)).collect();
        m.polyline3(Layer::Overlay, &pts, px::PATH * k, view.eye, palette::PATH);
    }
    m.dot3(
        Layer::Overlay,
        pos(robot, &scene.start),
        px::START * k,
        view.eye,
        palette::START,
    );
    m.dot3(
        Layer::Overlay,
        goal,
        px::START * 0.6 * k,
        view.eye,
        palette::START,
    );
    if let (true, Some(l)) = (layers.sample, frame.search.and_then(|s| s.last_sample)) {
        m.dot3(
            Layer::Overlay,
            pos(robot, &l.config),
            px::SAMPLE * k,
            view.eye,
            palette::SAMPLE,
        );
    }
    m
}

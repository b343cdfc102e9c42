//! What a 2D frame paints, back to front: the workspace, the goal region,
//! obstacles, trees, the Gaussian, bodies, the path, then markers.
//!
//! [`shapes`] lists it as plain [`Shape2`]s in world coordinates. The GPU
//! path tessellates that list into a [`Mesh`] ([`mesh`]) and the SVG figures
//! write it as vector elements ([`crate::svg`]), so both show the same thing.

use super::frame::Frame;
use super::mesh::Mesh;
use super::palette::{self, Rgba};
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
    pub const POLYGON_EDGE: f32 = 1.5;
    pub const PATH: f32 = 5.0;
    pub const START: f32 = 6.0;
    pub const SAMPLE: f32 = 4.0;
}

/// Which layer of the picture a shape belongs to (an SVG figure's class).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Part {
    /// The workspace's bounds.
    Workspace,
    /// The goal region.
    Goal,
    /// A box, a ball or a polygon.
    Obstacle,
    /// The forward tree (rooted at the start).
    ForwardTree,
    /// The backward tree (rooted at the goal).
    BackwardTree,
    /// The learned sampler's ellipses.
    Gaussian,
    /// A robot body.
    Body,
    /// The path.
    Path,
    /// The start and goal markers.
    Marker,
    /// The latest sample.
    Sample,
}

impl Part {
    /// The name an SVG figure gives this layer's elements.
    pub fn name(self) -> &'static str {
        match self {
            Part::Workspace => "workspace",
            Part::Goal => "goal",
            Part::Obstacle => "obstacle",
            Part::ForwardTree => "forward-tree",
            Part::BackwardTree => "backward-tree",
            Part::Gaussian => "gaussian",
            Part::Body => "body",
            Part::Path => "path",
            Part::Marker => "marker",
            Part::Sample => "sample",
        }
    }
}

/// One painted shape, in world coordinates; widths are in world units.
#[derive(Clone, Debug, PartialEq)]
pub enum Shape2 {
    /// A filled convex polygon (a box, a body's rectangle, a polygon
    /// obstacle).
    Convex {
        /// Corners, in order.
        corners: Vec<Vec2>,
        /// Fill.
        fill: Rgba,
    },
    /// Filled discs of one radius.
    Discs {
        /// Centres.
        centers: Vec<Vec2>,
        /// Radius.
        radius: f32,
        /// Fill.
        fill: Rgba,
    },
    /// A closed outline.
    Outline {
        /// Corners, in order (the last joins the first).
        corners: Vec<Vec2>,
        /// Line width.
        width: f32,
        /// Colour.
        color: Rgba,
    },
    /// An open line with round joins.
    Polyline {
        /// Vertices.
        points: Vec<Vec2>,
        /// Line width.
        width: f32,
        /// Colour.
        color: Rgba,
    },
    /// Separate segments of one width (a tree's edges).
    Segments {
        /// End points.
        segments: Vec<[Vec2; 2]>,
        /// Line width.
        width: f32,
        /// Colour.
        color: Rgba,
    },
    /// The outline of an axis-aligned ellipse.
    EllipseRing {
        /// Centre.
        center: Vec2,
        /// Half axes.
        half_axes: Vec2,
        /// Line width.
        width: f32,
        /// Colour.
        color: Rgba,
    },
}

fn pos(robot: &Robot, q: &Config) -> Vec2 {
    let p = robot.position(q);
    Vec2::new(p[0] as f32, p[1] as f32)
}

fn v2(p: [f64; 2]) -> Vec2 {
    Vec2::new(p[0] as f32, p[1] as f32)
}

fn tree(out: &mut Vec<(Part, Shape2)>, part: Part, robot: &Robot, t: &TreeSnapshot, k: f32) {
    let color = match part {
        Part::BackwardTree => palette::BACKWARD_TREE,
        _ => palette::FORWARD_TREE,
    };
    let segments = t
        .edges()
        .map(|(a, b)| [pos(robot, a), pos(robot, b)])
        .collect();
    out.push((
        part,
        Shape2::Segments {
            segments,
            width: px::TREE * k,
            color,
        },
    ));
    out.push((
        part,
        Shape2::Discs {
            centers: t.configs.iter().map(|q| pos(robot, q)).collect(),
            radius: px::NODE * 0.5 * k,
            fill: color,
        },
    ));
}

fn disc(center: Vec2, radius: f32, fill: Rgba) -> Shape2 {
    Shape2::Discs {
        centers: vec![center],
        radius,
        fill,
    }
}

/// What a 2D frame paints, back to front, with line widths for
/// `world_per_px` world units per pixel.
pub fn shapes(frame: &Frame, world_per_px: f32) -> Vec<(Part, Shape2)> {
    let k = world_per_px;
    let scene = frame.scene;
    let robot = &scene.robot;
    let mut out = Vec::new();
    let b = &scene.bounds;
    let (lo, hi) = (
        Vec2::new(b.min[0] as f32, b.min[1] as f32),
        Vec2::new(b.max[0] as f32, b.max[1] as f32),
    );
    let corners = [lo, Vec2::new(hi.x, lo.y), hi, Vec2::new(lo.x, hi.y)];
    out.push((
        Part::Workspace,
        Shape2::Convex {
            corners: corners.to_vec(),
            fill: palette::BACKGROUND,
        },
    ));
    out.push((
        Part::Workspace,
        Shape2::Outline {
            corners: corners.to_vec(),
            width: px::BOUNDS * k,
            color: palette::BOUNDS,
        },
    ));
    let goal = pos(robot, &scene.goal);
    out.push((
        Part::Goal,
        disc(goal, scene.goal_radius as f32, palette::GOAL),
    ));
    for o in &scene.obstacles {
        // A polygon also gets an outline a pixel and a half wide, so that
        // an imported wall thinner than a pixel still shows.
        if let Obstacle::Polygon2d { vertices } = o {
            out.push((
                Part::Obstacle,
                Shape2::Outline {
                    corners: vertices.iter().map(|&v| v2(v)).collect(),
                    width: px::POLYGON_EDGE * k,
                    color: palette::OBSTACLE,
                },
            ));
        }
        let shape = match *o {
            Obstacle::Box2d {
                center,
                half_extents,
                angle,
            } => Shape2::Convex {
                corners: rect_corners(center, half_extents, angle).map(v2).to_vec(),
                fill: palette::OBSTACLE,
            },
            Obstacle::Ball2d { center, radius } => {
                disc(v2(center), radius as f32, palette::OBSTACLE)
            }
            Obstacle::Polygon2d { ref vertices } => Shape2::Convex {
                corners: vertices.iter().map(|&v| v2(v)).collect(),
                fill: palette::OBSTACLE,
            },
            _ => continue,
        };
        out.push((Part::Obstacle, shape));
    }
    let layers = frame.layers;
    if let Some(s) = frame.search {
        if layers.trees {
            tree(&mut out, Part::BackwardTree, robot, &s.backward, k);
            tree(&mut out, Part::ForwardTree, robot, &s.forward, k);
        }
        if let (true, Some(g)) = (
            layers.gaussian,
            s.last_sample.as_ref().and_then(|l| l.gaussian),
        ) {
            let center = pos(robot, &g.mean);
            let h = pos(robot, &g.std);
            for sigma in [1.0, 2.0] {
                out.push((
                    Part::Gaussian,
                    Shape2::EllipseRing {
                        center,
                        half_axes: h * sigma,
                        width: px::GAUSSIAN * k,
                        color: palette::GAUSSIAN,
                    },
                ));
            }
        }
    }
    if layers.bodies {
        for q in frame.bodies {
            if let Some(body) = robot.body(q) {
                for r in body.rects() {
                    let c = r.corners().map(v2);
                    out.push((
                        Part::Body,
                        Shape2::Convex {
                            corners: c.to_vec(),
                            fill: palette::BODY_FILL,
                        },
                    ));
                    out.push((
                        Part::Body,
                        Shape2::Outline {
                            corners: c.to_vec(),
                            width: px::BODY_EDGE * k,
                            color: palette::BODY_EDGE,
                        },
                    ));
                }
            }
        }
    }
    if layers.path && frame.path.len() >= 2 {
        out.push((
            Part::Path,
            Shape2::Polyline {
                points: frame.path.iter().map(|q| pos(robot, q)).collect(),
                width: px::PATH * k,
                color: palette::PATH,
            },
        ));
    }
    out.push((
        Part::Marker,
        disc(pos(robot, &scene.start), px::START * k, palette::START),
    ));
    out.push((
        Part::Marker,
        disc(goal, px::START * 0.6 * k, palette::START),
    ));
    if let (true, Some(l)) = (layers.sample, frame.search.and_then(|s| s.last_sample)) {
        out.push((
            Part::Sample,
            disc(pos(robot, &l.config), px::SAMPLE * k, palette::SAMPLE),
        ));
    }
    out
}

/// Tessellates one shape into `m`.
fn tessellate(m: &mut Mesh, shape: &Shape2) {
    match shape {
        Shape2::Convex { corners, fill } => m.convex2(corners, *fill),
        Shape2::Discs {
            centers,
            radius,
            fill,
        } => {
            for c in centers {
                m.disc2(*c, *radius, *fill);
            }
        }
        Shape2::Outline {
            corners,
            width,
            color,
        } => m.outline2(corners, *width, *color),
        Shape2::Polyline {
            points,
            width,
            color,
        } => m.polyline2(points, *width, *color),
        Shape2::Segments {
            segments,
            width,
            color,
        } => {
            for [a, b] in segments {
                m.line2(*a, *b, *width, *color);
            }
        }
        Shape2::EllipseRing {
            center,
            half_axes,
            width,
            color,
        } => m.ellipse_ring2(*center, *half_axes, *width, *color),
    }
}

/// The mesh of a 2D frame seen through `view`.
pub fn mesh(frame: &Frame, view: &View2) -> Mesh {
    let mut m = Mesh::default();
    for (_, shape) in shapes(frame, view.world_per_px()) {
        tessellate(&mut m, &shape);
    }
    m
}

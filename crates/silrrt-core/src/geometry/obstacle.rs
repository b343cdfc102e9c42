//! Obstacles and workspace bounds, as validated from a scene file.

use serde::{Deserialize, Serialize};

/// An axis-aligned workspace box in 2 or 3 dimensions.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Bounds {
    /// Lower corner; only the first `dims` entries are used.
    pub min: [f64; 3],
    /// Upper corner; only the first `dims` entries are used.
    pub max: [f64; 3],
    /// 2 or 3.
    pub dims: usize,
}

impl Bounds {
    /// Builds bounds from slices of equal length 2 or 3 (checked by the scene loader).
    pub fn new(min: &[f64], max: &[f64]) -> Self {
        let mut b = Bounds {
            min: [0.0; 3],
            max: [0.0; 3],
            dims: min.len(),
        };
        b.min[..min.len()].copy_from_slice(min);
        b.max[..max.len()].copy_from_slice(max);
        b
    }

    /// The cube `[lo, hi]^dims`.
    pub fn cube(dims: usize, lo: f64, hi: f64) -> Self {
        Bounds {
            min: [lo; 3],
            max: [hi; 3],
            dims,
        }
    }

    /// Whether the point (of `dims` coordinates) lies inside, boundary included.
    pub fn contains(&self, p: &[f64]) -> bool {
        (0..self.dims).all(|i| p[i] >= self.min[i] && p[i] <= self.max[i])
    }

    /// Whether a 2D point lies inside, boundary included.
    pub fn contains2(&self, x: f64, y: f64) -> bool {
        x >= self.min[0] && x <= self.max[0] && y >= self.min[1] && y <= self.max[1]
    }

    /// The side length along axis `i`.
    pub fn extent(&self, i: usize) -> f64 {
        self.max[i] - self.min[i]
    }
}

/// A box, ball or (in 2D) convex polygon obstacle. Boxes rotate about
/// their centre.
#[derive(Clone, Debug, PartialEq)]
pub enum Obstacle {
    /// A rectangle rotated by `angle` radians.
    Box2d {
        /// Centre.
        center: [f64; 2],
        /// Half side lengths, each > 0.
        half_extents: [f64; 2],
        /// Rotation about the centre, radians.
        angle: f64,
    },
    /// A disc.
    Ball2d {
        /// Centre.
        center: [f64; 2],
        /// Radius, > 0.
        radius: f64,
    },
    /// A strictly convex polygon, its vertices counter-clockwise
    /// ([`super::polygon::check_convex`] holds).
    Polygon2d {
        /// The corners, counter-clockwise; the last joins the first.
        vertices: Vec<[f64; 2]>,
    },
    /// A cuboid rotated by XYZ Euler angles.
    Box3d {
        /// Centre.
        center: [f64; 3],
        /// Half side lengths, each > 0.
        half_extents: [f64; 3],
        /// XYZ Euler angles in radians (glam's `EulerRot::XYZ`).
        rotation: [f64; 3],
    },
    /// A sphere.
    Ball3d {
        /// Centre.
        center: [f64; 3],
        /// Radius, > 0.
        radius: f64,
    },
}

/// The orientation of a 3D box from its XYZ Euler angles (glam's
/// `EulerRot::XYZ`), as the collision world and the renderers use it.
pub fn box3d_rotation(euler: [f64; 3]) -> glam::DQuat {
    glam::DQuat::from_euler(glam::EulerRot::XYZ, euler[0], euler[1], euler[2])
}

/// The corners of a rectangle (centre, half extents, heading), counter-clockwise.
pub fn rect_corners(center: [f64; 2], half: [f64; 2], angle: f64) -> [[f64; 2]; 4] {
    rect_corners_turned(center, half, angle.sin_cos())
}

/// [`rect_corners`] for a heading given by its `(sine, cosine)`, for
/// callers that already have them (a robot body tested at every pose).
pub fn rect_corners_turned(center: [f64; 2], half: [f64; 2], (s, c): (f64, f64)) -> [[f64; 2]; 4] {
    let (ux, uy) = (c * half[0], s * half[0]);
    let (vx, vy) = (-s * half[1], c * half[1]);
    let [cx, cy] = center;
    [
        [cx - ux - vx, cy - uy - vy],
        [cx + ux - vx, cy + uy - vy],
        [cx + ux + vx, cy + uy + vy],
        [cx - ux + vx, cy - uy + vy],
    ]
}

impl Obstacle {
    /// The obstacle `k` times larger about the origin (angles kept).
    pub fn scaled(&self, k: f64) -> Obstacle {
        match self.clone() {
            Obstacle::Box2d {
                center,
                half_extents,
                angle,
            } => Obstacle::Box2d {
                center: center.map(|x| x * k),
                half_extents: half_extents.map(|x| x * k),
                angle,
            },
            Obstacle::Ball2d { center, radius } => Obstacle::Ball2d {
                center: center.map(|x| x * k),
                radius: radius * k,
            },
            Obstacle::Polygon2d { vertices } => Obstacle::Polygon2d {
                vertices: vertices.iter().map(|v| [v[0] * k, v[1] * k]).collect(),
            },
            Obstacle::Box3d {
                center,
                half_extents,
                rotation,
            } => Obstacle::Box3d {
                center: center.map(|x| x * k),
                half_extents: half_extents.map(|x| x * k),
                rotation,
            },
            Obstacle::Ball3d { center, radius } => Obstacle::Ball3d {
                center: center.map(|x| x * k),
                radius: radius * k,
            },
        }
    }

    /// The workspace dimension this obstacle lives in.
    pub fn dims(&self) -> usize {
        match self {
            Obstacle::Box2d { .. } | Obstacle::Ball2d { .. } | Obstacle::Polygon2d { .. } => 2,
            Obstacle::Box3d { .. } | Obstacle::Ball3d { .. } => 3,
        }
    }
}

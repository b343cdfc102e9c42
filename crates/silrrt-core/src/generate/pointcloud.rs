//! Obstacle point clouds: points uniform by length/area on the obstacles'
//! surfaces (the SIL-RRT* input) and by area/volume in their interiors (the
//! MPNet input). Trigonometry goes through `libm`, so the points are the same
//! on every machine.

use crate::geometry::Obstacle;
use crate::geometry::polygon;
use rand::RngExt;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use std::f64::consts::{PI, TAU};

/// Surface and interior points of one workspace's obstacles, flat
/// (`[x0, y0, x1, y1, ...]` in 2D, `[x0, y0, z0, ...]` in 3D).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PointCloud {
    /// 2 or 3.
    pub dims: usize,
    /// Points on the obstacles' boundaries.
    pub surface: Vec<f64>,
    /// Points inside the obstacles.
    pub interior: Vec<f64>,
}

impl PointCloud {
    /// Samples `n` surface and `n` interior points. Overlapping obstacles are
    /// each sampled whole; with no obstacles both clouds are empty.
    pub fn sample(dims: usize, obstacles: &[Obstacle], n: usize, rng: &mut ChaCha8Rng) -> Self {
        let mut cloud = PointCloud::sample_surface(dims, obstacles, n, rng);
        if obstacles.is_empty() {
            return cloud;
        }
        cloud.interior.reserve(n * dims);
        let inside: Vec<f64> = obstacles.iter().map(interior_measure).collect();
        for _ in 0..n {
            let o = &obstacles[pick(&inside, rng)];
            cloud
                .interior
                .extend_from_slice(&interior_point(o, rng)[..dims]);
        }
        cloud
    }

    /// The surface points of [`PointCloud::sample`] alone, the same points
    /// from the same generator, with no interior: what the learned sampler
    /// reads, at half the cost.
    pub fn sample_surface(
        dims: usize,
        obstacles: &[Obstacle],
        n: usize,
        rng: &mut ChaCha8Rng,
    ) -> Self {
        let mut cloud = PointCloud {
            dims,
            surface: Vec::with_capacity(n * dims),
            interior: Vec::new(),
        };
        if obstacles.is_empty() {
            return cloud;
        }
        let boundary: Vec<f64> = obstacles.iter().map(boundary_measure).collect();
        for _ in 0..n {
            let o = &obstacles[pick(&boundary, rng)];
            cloud
                .surface
                .extend_from_slice(&surface_point(o, rng)[..dims]);
        }
        cloud
    }

    /// The number of surface points.
    pub fn surface_len(&self) -> usize {
        self.surface.len() / self.dims.max(1)
    }

    /// The number of interior points.
    pub fn interior_len(&self) -> usize {
        self.interior.len() / self.dims.max(1)
    }
}

fn pick(weights: &[f64], rng: &mut ChaCha8Rng) -> usize {
    let total: f64 = weights.iter().sum();
    let mut t = rng.random::<f64>() * total;
    for (i, w) in weights.iter().enumerate() {
        if t < *w {
            return i;
        }
        t -= w;
    }
    weights.len() - 1
}

fn boundary_measure(o: &Obstacle) -> f64 {
    match *o {
        Obstacle::Box2d {
            half_extents: h, ..
        } => 4.0 * (h[0] + h[1]),
        Obstacle::Ball2d { radius, .. } => TAU * radius,
        Obstacle::Polygon2d { ref vertices } => polygon::perimeter(vertices),
        Obstacle::Box3d {
            half_extents: h, ..
        } => 8.0 * (h[0] * h[1] + h[1] * h[2] + h[0] * h[2]),
        Obstacle::Ball3d { radius, .. } => 4.0 * PI * radius * radius,
    }
}

fn interior_measure(o: &Obstacle) -> f64 {
    match *o {
        Obstacle::Box2d {
            half_extents: h, ..
        } => 4.0 * h[0] * h[1],
        Obstacle::Ball2d { radius, .. } => PI * radius * radius,
        Obstacle::Polygon2d { ref vertices } => polygon::signed_area(vertices),
        Obstacle::Box3d {
            half_extents: h, ..
        } => 8.0 * h[0] * h[1] * h[2],
        Obstacle::Ball3d { radius, .. } => 4.0 / 3.0 * PI * radius.powi(3),
    }
}

/// Rotates a local 2D offset by `angle` and adds the centre.
fn place2(center: [f64; 2], angle: f64, x: f64, y: f64) -> [f64; 3] {
    let (s, c) = (libm::sin(angle), libm::cos(angle));
    [center[0] + c * x - s * y, center[1] + s * x + c * y, 0.0]
}

/// Applies XYZ Euler rotation (intrinsic, as glam's `EulerRot::XYZ`:
/// `R = Rx · Ry · Rz`) to a local offset and adds the centre.
fn place3(center: [f64; 3], r: [f64; 3], p: [f64; 3]) -> [f64; 3] {
    let (sz, cz) = (libm::sin(r[2]), libm::cos(r[2]));
    let (x, y, z) = (cz * p[0] - sz * p[1], sz * p[0] + cz * p[1], p[2]);
    let (sy, cy) = (libm::sin(r[1]), libm::cos(r[1]));
    let (x, y, z) = (cy * x + sy * z, y, -sy * x + cy * z);
    let (sx, cx) = (libm::sin(r[0]), libm::cos(r[0]));
    let (x, y, z) = (x, cx * y - sx * z, sx * y + cx * z);
    [center[0] + x, center[1] + y, center[2] + z]
}

/// The point at arc length `t` along a rectangle's boundary, walking bottom,
/// right, top, left from the corner `(-hx, -hy)`.
fn perimeter_point(hx: f64, hy: f64, mut t: f64) -> (f64, f64) {
    if t < 2.0 * hx {
        return (-hx + t, -hy);
    }
    t -= 2.0 * hx;
    if t < 2.0 * hy {
        return (hx, -hy + t);
    }
    t -= 2.0 * hy;
    if t < 2.0 * hx {
        return (hx - t, hy);
    }
    t -= 2.0 * hx;
    (-hx, hy - t)
}

fn surface_point(o: &Obstacle, rng: &mut ChaCha8Rng) -> [f64; 3] {
    let mut u = || rng.random::<f64>();
    match *o {
        Obstacle::Box2d {
            center,
            half_extents: [hx, hy],
            angle,
        } => {
            let (x, y) = perimeter_point(hx, hy, u() * 4.0 * (hx + hy));
            place2(center, angle, x, y)
        }
        Obstacle::Ball2d { center, radius } => {
            let a = u() * TAU;
            [
                center[0] + radius * libm::cos(a),
                center[1] + radius * libm::sin(a),
                0.0,
            ]
        }
        Obstacle::Polygon2d { ref vertices } => {
            let [x, y] = polygon::boundary_point(vertices, u() * polygon::perimeter(vertices));
            [x, y, 0.0]
        }
        Obstacle::Box3d {
            center,
            half_extents: h,
            rotation,
        } => {
            // Choose a face pair by area, then a side, then a point on it.
            let areas = [h[1] * h[2], h[0] * h[2], h[0] * h[1]];
            let total: f64 = areas.iter().sum();
            let mut t = u() * total;
            let mut axis = 2;
            for (i, a) in areas.iter().enumerate() {
                if t < *a {
                    axis = i;
                    break;
                }
                t -= a;
            }
            let side = if u() < 0.5 { -1.0 } else { 1.0 };
            let mut p = [0.0; 3];
            for (i, pi) in p.iter_mut().enumerate() {
                *pi = if i == axis {
                    side * h[i]
                } else {
                    (2.0 * u() - 1.0) * h[i]
                };
            }
            place3(center, rotation, p)
        }
        Obstacle::Ball3d { center, radius } => {
            let z = 2.0 * u() - 1.0;
            let a = u() * TAU;
            let r = libm::sqrt((1.0 - z * z).max(0.0));
            [
                center[0] + radius * r * libm::cos(a),
                center[1] + radius * r * libm::sin(a),
                center[2] + radius * z,
            ]
        }
    }
}

fn interior_point(o: &Obstacle, rng: &mut ChaCha8Rng) -> [f64; 3] {
    let mut u = || rng.random::<f64>();
    match *o {
        Obstacle::Box2d {
            center,
            half_extents: [hx, hy],
            angle,
        } => {
            let (x, y) = ((2.0 * u() - 1.0) * hx, (2.0 * u() - 1.0) * hy);
            place2(center, angle, x, y)
        }
        Obstacle::Ball2d { center, radius } => {
            let r = radius * libm::sqrt(u());
            let a = u() * TAU;
            [
                center[0] + r * libm::cos(a),
                center[1] + r * libm::sin(a),
                0.0,
            ]
        }
        Obstacle::Polygon2d { ref vertices } => {
            let [x, y] = polygon::interior_point(vertices, u(), u(), u());
            [x, y, 0.0]
        }
        Obstacle::Box3d {
            center,
            half_extents: h,
            rotation,
        } => {
            let p = [
                (2.0 * u() - 1.0) * h[0],
                (2.0 * u() - 1.0) * h[1],
                (2.0 * u() - 1.0) * h[2],
            ];
            place3(center, rotation, p)
        }
        Obstacle::Ball3d { center, radius } => loop {
            let p = [2.0 * u() - 1.0, 2.0 * u() - 1.0, 2.0 * u() - 1.0];
            if p[0] * p[0] + p[1] * p[1] + p[2] * p[2] <= 1.0 {
                break [
                    center[0] + radius * p[0],
                    center[1] + radius * p[1],
                    center[2] + radius * p[2],
                ];
            }
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::CollisionWorld;
    use rand::SeedableRng;

    #[test]
    fn surface_points_lie_on_boundaries_and_interior_points_inside() {
        let obstacles = [
            Obstacle::Box2d {
                center: [10.0, 10.0],
                half_extents: [3.0, 1.0],
                angle: 0.7,
            },
            Obstacle::Ball2d {
                center: [20.0, 20.0],
                radius: 2.0,
            },
            Obstacle::Polygon2d {
                vertices: vec![[25.0, 2.0], [30.0, 3.0], [28.0, 7.0]],
            },
        ];
        let world = CollisionWorld::build(2, &obstacles);
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let cloud = PointCloud::sample(2, &obstacles, 500, &mut rng);
        use crate::geometry::world::Vec2;
        // The polygon, a sixth of the boundary, gets its share of points.
        let on_polygon = cloud
            .surface
            .chunks(2)
            .filter(|p| p[0] > 24.0 && p[1] < 8.0);
        assert!(on_polygon.count() > 20);
        for p in cloud.interior.chunks(2) {
            assert!(!world.point2_free(Vec2::new(p[0], p[1])));
        }
        for p in cloud.surface.chunks(2) {
            // On a boundary: inside a slightly grown copy, outside a shrunk one.
            let d_ball = ((p[0] - 20.0).powi(2) + (p[1] - 20.0).powi(2)).sqrt();
            let (s, c) = (0.7f64.sin(), 0.7f64.cos());
            let (dx, dy) = (p[0] - 10.0, p[1] - 10.0);
            let (lx, ly) = (c * dx + s * dy, -s * dx + c * dy);
            let on_box = ((lx.abs() - 3.0).abs() < 1e-9 && ly.abs() <= 1.0 + 1e-9)
                || ((ly.abs() - 1.0).abs() < 1e-9 && lx.abs() <= 3.0 + 1e-9);
            let Obstacle::Polygon2d { vertices } = &obstacles[2] else {
                unreachable!()
            };
            let on_polygon = polygon::edges(vertices).any(|(a, b)| {
                let len = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt();
                polygon::cross(a, b, [p[0], p[1]]).abs() < 1e-9 * len
                    && p[0] >= a[0].min(b[0]) - 1e-9
                    && p[0] <= a[0].max(b[0]) + 1e-9
            });
            assert!(on_box || on_polygon || (d_ball - 2.0).abs() < 1e-9, "{p:?}");
        }
        // The surface alone is the same points from the same generator.
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let surface = PointCloud::sample_surface(2, &obstacles, 500, &mut rng);
        assert_eq!(surface.surface, cloud.surface);
        assert!(surface.interior.is_empty());
    }

    #[test]
    fn euler_placement_matches_glam() {
        let r = [0.3, -0.8, 1.9];
        let p = [1.0, 2.0, -0.5];
        let got = place3([0.0; 3], r, p);
        let q = glam::DQuat::from_euler(glam::EulerRot::XYZ, r[0], r[1], r[2]);
        let want = q * glam::DVec3::from_array(p);
        for (g, w) in got.iter().zip(want.to_array()) {
            assert!((g - w).abs() < 1e-12);
        }
    }
}

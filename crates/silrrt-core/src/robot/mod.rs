//! The four robots: their configuration spaces, metric, interpolation,
//! uniform sampling and bodies. Collision checking is in [`checker`];
//! the independent audit used by the path validator is in [`audit`].

pub mod audit;
pub mod body;
pub mod checker;

use crate::config::{Config, MAX_DIMS};
use crate::geometry::Bounds;
use crate::geometry::angle::{shortest_diff, wrap};
use rand::RngExt;
use serde::{Deserialize, Serialize};

pub use body::Rect;
pub use checker::{CollisionChecker, ProvenFree};

/// A rectangle robot that translates and rotates in the plane.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Rigid2d {
    /// Half side lengths of the rectangle.
    pub half_extents: [f64; 2],
    /// Weight of the heading in the metric.
    pub angle_weight: f64,
    /// The rectangle's centre in the robot's frame, from the point the
    /// configuration places (zero by default): an imported robot whose
    /// reference point is not the middle of its outline.
    #[serde(default)]
    pub offset: [f64; 2],
}

impl Default for Rigid2d {
    fn default() -> Self {
        Rigid2d {
            half_extents: [1.5, 0.5],
            angle_weight: 1.0,
            offset: [0.0, 0.0],
        }
    }
}

/// A planar snake of three rectangular links joined by two revolute joints.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Snake2d {
    /// Length of each link.
    pub link_length: f64,
    /// Width of each link.
    pub link_width: f64,
    /// |q1|, |q2| must not exceed this (radians).
    pub joint_limit: f64,
    /// Weight of every angle (heading and joints) in the metric.
    pub angle_weight: f64,
}

impl Default for Snake2d {
    fn default() -> Self {
        Snake2d {
            link_length: 2.0,
            link_width: 0.4,
            joint_limit: std::f64::consts::FRAC_PI_4,
            angle_weight: 1.0,
        }
    }
}

/// One of the project's robots.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Robot {
    /// A point in the plane: `[x, y]`.
    Point2d,
    /// A point in space: `[x, y, z]`.
    Point3d,
    /// A rectangle: `[x, y, theta]`.
    Rigid2d(Rigid2d),
    /// A 3-link snake: `[x, y, theta, q1, q2]`.
    Snake2d(Snake2d),
}

/// How one configuration coordinate enters the metric.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum CoordKind {
    /// A position coordinate: plain difference, weight 1.
    Linear,
    /// A heading on the circle: shortest-arc difference, times the weight.
    Circular(f64),
    /// A joint angle within limits: plain difference, times the weight.
    Joint(f64),
}

impl Robot {
    /// The robot `k` times larger: its sizes and its angle weight (a length
    /// per radian) times `k`, its joint limit kept.
    pub fn scaled(&self, k: f64) -> Robot {
        match *self {
            Robot::Rigid2d(r) => Robot::Rigid2d(Rigid2d {
                half_extents: r.half_extents.map(|h| h * k),
                angle_weight: r.angle_weight * k,
                offset: r.offset.map(|o| o * k),
            }),
            Robot::Snake2d(s) => Robot::Snake2d(Snake2d {
                link_length: s.link_length * k,
                link_width: s.link_width * k,
                angle_weight: s.angle_weight * k,
                ..s
            }),
            point => point,
        }
    }

    /// The scene-file name of the robot kind.
    pub fn kind_name(&self) -> &'static str {
        match self {
            Robot::Point2d => "point2d",
            Robot::Point3d => "point3d",
            Robot::Rigid2d(_) => "rigid2d",
            Robot::Snake2d(_) => "snake2d",
        }
    }

    /// Configuration-space dimension.
    pub fn dims(&self) -> usize {
        match self {
            Robot::Point2d => 2,
            Robot::Point3d | Robot::Rigid2d(_) => 3,
            Robot::Snake2d(_) => 5,
        }
    }

    /// Workspace dimension (2 or 3).
    pub fn workspace_dims(&self) -> usize {
        match self {
            Robot::Point3d => 3,
            _ => 2,
        }
    }

    /// How each coordinate enters the metric.
    pub fn coord_kinds(&self) -> [CoordKind; MAX_DIMS] {
        use CoordKind::*;
        match *self {
            Robot::Point2d | Robot::Point3d => [Linear; MAX_DIMS],
            Robot::Rigid2d(r) => [Linear, Linear, Circular(r.angle_weight), Linear, Linear],
            Robot::Snake2d(s) => {
                let w = s.angle_weight;
                [Linear, Linear, Circular(w), Joint(w), Joint(w)]
            }
        }
    }

    /// The protocol's distance `d(a, b)`.
    pub fn distance(&self, a: &Config, b: &Config) -> f64 {
        self.distance_sq(a, b).sqrt()
    }

    /// `d(a, b)²`, cheaper for comparisons.
    pub fn distance_sq(&self, a: &Config, b: &Config) -> f64 {
        let kinds = self.coord_kinds();
        let mut s = 0.0;
        for i in 0..self.dims() {
            let d = coord_delta(kinds[i], a[i], b[i]);
            s += d * d;
        }
        s
    }

    /// The configuration a fraction `t` of the way from `a` to `b`
    /// (heading along the shorter arc, wrapped to `[-pi, pi)`).
    pub fn interpolate(&self, a: &Config, b: &Config, t: f64) -> Config {
        let kinds = self.coord_kinds();
        let mut q = *a;
        for i in 0..self.dims() {
            q[i] = match kinds[i] {
                CoordKind::Circular(_) => wrap(a[i] + t * shortest_diff(a[i], b[i])),
                _ => a[i] + t * (b[i] - a[i]),
            };
        }
        q
    }

    /// Moves from `from` towards `to` by at most `step` in `d`.
    pub fn steer(&self, from: &Config, to: &Config, step: f64) -> Config {
        let d = self.distance(from, to);
        if d <= step {
            *to
        } else {
            self.interpolate(from, to, step / d)
        }
    }

    /// Wraps the heading to `[-pi, pi)`; other coordinates are unchanged.
    pub fn normalize(&self, q: &Config) -> Config {
        let kinds = self.coord_kinds();
        let mut out = *q;
        for i in 0..self.dims() {
            if let CoordKind::Circular(_) = kinds[i] {
                out[i] = wrap(q[i]);
            }
        }
        out
    }

    /// A configuration drawn uniformly: position in `bounds`, heading in
    /// `[-pi, pi)`, joints within their limits. It may be invalid.
    pub fn sample_uniform<R: rand::Rng + ?Sized>(&self, bounds: &Bounds, rng: &mut R) -> Config {
        let mut q = Config::zeros(self.dims());
        for i in 0..self.workspace_dims() {
            q[i] = bounds.min[i] + rng.random::<f64>() * bounds.extent(i);
        }
        match self {
            Robot::Point2d | Robot::Point3d => {}
            Robot::Rigid2d(_) => q[2] = uniform_angle(rng),
            Robot::Snake2d(s) => {
                q[2] = uniform_angle(rng);
                for j in 3..5 {
                    q[j] = (rng.random::<f64>() * 2.0 - 1.0) * s.joint_limit;
                }
            }
        }
        q
    }

    /// `q` moved into the configuration space: its position into `bounds`,
    /// its joints into their limits (a heading is left as it is). A draw
    /// from a learned Gaussian can fall outside, where it is wasted: no
    /// valid configuration is there, and extending towards it pulls the
    /// tree to the workspace's border.
    pub fn clamp_into(&self, bounds: &Bounds, q: &Config) -> Config {
        let mut out = *q;
        for i in 0..self.workspace_dims() {
            out[i] = q[i].clamp(bounds.min[i], bounds.max[i]);
        }
        if let Robot::Snake2d(s) = self {
            for j in 3..5 {
                out[j] = q[j].clamp(-s.joint_limit, s.joint_limit);
            }
        }
        out
    }

    /// The workspace position of a configuration (its first 2 or 3 coordinates).
    pub fn position<'a>(&self, q: &'a Config) -> &'a [f64] {
        &q.as_slice()[..self.workspace_dims()]
    }
}

fn uniform_angle<R: rand::Rng + ?Sized>(rng: &mut R) -> f64 {
    wrap(-std::f64::consts::PI + rng.random::<f64>() * std::f64::consts::TAU)
}

/// The weighted difference along one coordinate.
pub fn coord_delta(kind: CoordKind, a: f64, b: f64) -> f64 {
    match kind {
        CoordKind::Linear => b - a,
        CoordKind::Circular(w) => w * shortest_diff(a, b),
        CoordKind::Joint(w) => w * (b - a),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    fn c(v: &[f64]) -> Config {
        Config::from_slice(v).unwrap()
    }

    #[test]
    fn clamping_moves_positions_and_joints_into_the_space_and_keeps_headings() {
        let bounds = Bounds::new(&[0.0, 0.0], &[32.0, 32.0]);
        let snake = Robot::Snake2d(Snake2d::default());
        let limit = Snake2d::default().joint_limit;
        let q = c(&[-3.0, 40.0, 3.0, 2.0 * limit, -9.0]);
        let got = snake.clamp_into(&bounds, &q);
        assert_eq!(got.as_slice(), &[0.0, 32.0, 3.0, limit, -limit]);
        let inside = c(&[5.0, 6.0, -1.0, 0.1, -0.2]);
        assert_eq!(snake.clamp_into(&bounds, &inside), inside);
        let cube = Bounds::new(&[0.0, 0.0, 0.0], &[32.0, 32.0, 32.0]);
        let p = Robot::Point3d.clamp_into(&cube, &c(&[1.0, -2.0, 33.0]));
        assert_eq!(p.as_slice(), &[1.0, 0.0, 32.0]);
    }

    #[test]
    fn distance_uses_shorter_arc_and_weights() {
        let r = Robot::Rigid2d(Rigid2d {
            half_extents: [1.0, 1.0],
            angle_weight: 2.0,
            ..Rigid2d::default()
        });
        let a = c(&[0.0, 0.0, 3.0]);
        let b = c(&[3.0, 4.0, -3.0]);
        let dtheta = std::f64::consts::TAU - 6.0;
        let expect = (25.0 + (2.0 * dtheta).powi(2)).sqrt();
        assert!((r.distance(&a, &b) - expect).abs() < 1e-12);
    }

    #[test]
    fn snake_joints_are_plain_differences() {
        let r = Robot::Snake2d(Snake2d::default());
        let a = c(&[0.0, 0.0, 0.0, -0.7, 0.0]);
        let b = c(&[0.0, 0.0, 0.0, 0.7, 0.0]);
        assert!((r.distance(&a, &b) - 1.4).abs() < 1e-12);
    }

    #[test]
    fn interpolation_crosses_the_seam() {
        let r = Robot::Rigid2d(Rigid2d::default());
        let a = c(&[0.0, 0.0, 3.0]);
        let b = c(&[2.0, 0.0, -3.0]);
        let m = r.interpolate(&a, &b, 0.5);
        assert!((m[0] - 1.0).abs() < 1e-12);
        assert!((m[2].abs() - std::f64::consts::PI).abs() < 1e-9);
        let s = r.steer(&a, &b, 0.5);
        assert!((r.distance(&a, &s) - 0.5).abs() < 1e-9);
    }

    #[test]
    fn uniform_samples_respect_limits() {
        let r = Robot::Snake2d(Snake2d::default());
        let b = Bounds::cube(2, 0.0, 32.0);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        for _ in 0..1000 {
            let q = r.sample_uniform(&b, &mut rng);
            assert!(b.contains(&q.as_slice()[..2]));
            assert!((-std::f64::consts::PI..std::f64::consts::PI).contains(&q[2]));
            assert!(q[3].abs() <= std::f64::consts::FRAC_PI_4);
            assert!(q[4].abs() <= std::f64::consts::FRAC_PI_4);
        }
    }
}

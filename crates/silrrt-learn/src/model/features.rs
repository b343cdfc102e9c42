//! How configurations and workspace points become network inputs and
//! outputs (docs/protocol.md §5): positions normalised to `[-1, 1]` by the bounds,
//! angles fed as `(sin, cos)`, and the sampler's output expressed as an
//! offset from the tree's newest node, scaled per coordinate.

use silrrt_core::config::Config;
use silrrt_core::geometry::Bounds;
use silrrt_core::robot::Robot;

/// Converts between configurations and the networks' feature vectors.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Features {
    robot: Robot,
    bounds: Bounds,
}

impl Features {
    /// Features for a robot in a workspace.
    pub fn new(robot: Robot, bounds: Bounds) -> Self {
        Features { robot, bounds }
    }

    /// The workspace the positions are normalised by.
    pub fn bounds(&self) -> Bounds {
        self.bounds
    }

    /// The length of one configuration token.
    pub fn token_dim(robot: &Robot) -> usize {
        match robot {
            Robot::Point2d => 2,
            Robot::Point3d => 3,
            Robot::Rigid2d(_) => 4,
            Robot::Snake2d(_) => 8,
        }
    }

    /// The length of one workspace point.
    pub fn point_dim(robot: &Robot) -> usize {
        robot.workspace_dims()
    }

    /// Coordinates per workspace point of this mapping's robot.
    pub fn point_dim_of_robot(&self) -> usize {
        self.robot.workspace_dims()
    }

    /// The sampler's output dimension (one per configuration coordinate).
    pub fn out_dim(robot: &Robot) -> usize {
        robot.dims()
    }

    fn normalize_position(&self, i: usize, v: f64) -> f32 {
        let (lo, hi) = (self.bounds.min[i], self.bounds.max[i]);
        ((v - lo) / (hi - lo) * 2.0 - 1.0) as f32
    }

    /// Appends the token of `q`.
    pub fn push_token(&self, q: &Config, out: &mut Vec<f32>) {
        let wd = self.robot.workspace_dims();
        for i in 0..wd {
            out.push(self.normalize_position(i, q[i]));
        }
        for i in wd..self.robot.dims() {
            out.push(q[i].sin() as f32);
            out.push(q[i].cos() as f32);
        }
    }

    /// Appends a workspace point (2 or 3 coordinates), normalised.
    pub fn push_point(&self, p: &[f64], out: &mut Vec<f32>) {
        for (i, v) in p.iter().enumerate().take(self.robot.workspace_dims()) {
            out.push(self.normalize_position(i, *v));
        }
    }

    /// The scale of coordinate `i` of an offset: half the workspace extent
    /// for positions, pi for the heading, the joint limit for joints.
    pub fn offset_scale(&self, i: usize) -> f64 {
        let wd = self.robot.workspace_dims();
        if i < wd {
            return self.bounds.extent(i) / 2.0;
        }
        match self.robot {
            Robot::Snake2d(s) if i >= 3 => s.joint_limit,
            _ => std::f64::consts::PI,
        }
    }

    /// The scaled offset from `from` to `to` (heading along the shorter arc).
    pub fn offset(&self, from: &Config, to: &Config) -> Vec<f32> {
        let kinds = self.robot.coord_kinds();
        (0..self.robot.dims())
            .map(|i| {
                let d = match kinds[i] {
                    silrrt_core::robot::CoordKind::Circular(_) => {
                        silrrt_core::geometry::angle::shortest_diff(from[i], to[i])
                    }
                    _ => to[i] - from[i],
                };
                (d / self.offset_scale(i)) as f32
            })
            .collect()
    }

    /// The configuration at scaled offset `offset` from `from` (heading wrapped).
    pub fn apply_offset(&self, from: &Config, offset: &[f32]) -> Config {
        let mut q = *from;
        for i in 0..self.robot.dims() {
            q[i] = from[i] + offset[i] as f64 * self.offset_scale(i);
        }
        self.robot.normalize(&q)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use silrrt_core::robot::Snake2d;

    #[test]
    fn offsets_round_trip_and_wrap() {
        let f = Features::new(
            Robot::Snake2d(Snake2d::default()),
            Bounds::cube(2, 0.0, 32.0),
        );
        let a = Config::from_slice(&[4.0, 5.0, 3.0, 0.1, -0.2]).unwrap();
        let b = Config::from_slice(&[6.0, 1.0, -3.0, 0.5, 0.3]).unwrap();
        let o = f.offset(&a, &b);
        assert!((o[0] - 2.0 / 16.0).abs() < 1e-6);
        // 3 -> -3 the short way is +0.28 rad, not -6.
        assert!(o[2] > 0.0 && o[2] < 0.1);
        let back = f.apply_offset(&a, &o);
        assert!(Robot::Snake2d(Snake2d::default()).distance(&back, &b) < 1e-5);
        let mut t = Vec::new();
        f.push_token(&a, &mut t);
        assert_eq!(
            t.len(),
            Features::token_dim(&Robot::Snake2d(Snake2d::default()))
        );
        assert!((t[0] + 0.75).abs() < 1e-6);
    }
}

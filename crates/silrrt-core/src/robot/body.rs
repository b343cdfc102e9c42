//! The bodies of the planar robots as rectangles in the workspace.

use super::Robot;
use crate::config::Config;
use crate::geometry::world::{Pose2, Vec2};

/// A rectangle in the plane: centre, heading and half extents.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rect {
    /// Centre x.
    pub cx: f64,
    /// Centre y.
    pub cy: f64,
    /// Heading (radians) of the rectangle's local x axis.
    pub angle: f64,
    /// Half extent along the local x axis.
    pub hx: f64,
    /// Half extent along the local y axis.
    pub hy: f64,
}

impl Rect {
    /// The four corners, counter-clockwise.
    pub fn corners(&self) -> [[f64; 2]; 4] {
        crate::geometry::obstacle::rect_corners([self.cx, self.cy], [self.hx, self.hy], self.angle)
    }

    /// The parry pose of the rectangle.
    pub fn pose(&self) -> Pose2 {
        Pose2::new(Vec2::new(self.cx, self.cy), self.angle)
    }

    /// The parry half extents.
    pub fn half(&self) -> Vec2 {
        Vec2::new(self.hx, self.hy)
    }
}

/// Up to three rectangles: a robot's body at one configuration.
#[derive(Clone, Copy, Debug)]
pub struct Body {
    rects: [Rect; 3],
    len: usize,
}

impl Body {
    /// The rectangles of the body.
    pub fn rects(&self) -> &[Rect] {
        &self.rects[..self.len]
    }
}

impl Robot {
    /// The body of a planar rectangle robot or snake at `q`; `None` for the
    /// point robots, whose body is their position.
    pub fn body(&self, q: &Config) -> Option<Body> {
        let empty = Rect {
            cx: 0.0,
            cy: 0.0,
            angle: 0.0,
            hx: 0.0,
            hy: 0.0,
        };
        match *self {
            Robot::Point2d | Robot::Point3d => None,
            Robot::Rigid2d(r) => Some(Body {
                rects: [
                    Rect {
                        cx: q[0],
                        cy: q[1],
                        angle: q[2],
                        hx: r.half_extents[0],
                        hy: r.half_extents[1],
                    },
                    empty,
                    empty,
                ],
                len: 1,
            }),
            Robot::Snake2d(s) => {
                let mut rects = [empty; 3];
                let (mut x, mut y) = (q[0], q[1]);
                let mut phi = q[2];
                let half_len = s.link_length * 0.5;
                for (i, rect) in rects.iter_mut().enumerate() {
                    if i > 0 {
                        phi += q[2 + i];
                    }
                    let (sn, cs) = phi.sin_cos();
                    *rect = Rect {
                        cx: x + half_len * cs,
                        cy: y + half_len * sn,
                        angle: phi,
                        hx: half_len,
                        hy: s.link_width * 0.5,
                    };
                    x += s.link_length * cs;
                    y += s.link_length * sn;
                }
                Some(Body { rects, len: 3 })
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::Snake2d;

    #[test]
    fn straight_snake_links_are_end_to_end() {
        let r = Robot::Snake2d(Snake2d::default());
        let q = Config::from_slice(&[1.0, 5.0, 0.0, 0.0, 0.0]).unwrap();
        let b = r.body(&q).unwrap();
        let xs: Vec<f64> = b.rects().iter().map(|r| r.cx).collect();
        assert_eq!(xs, vec![2.0, 4.0, 6.0]);
        let c = b.rects()[2].corners();
        let max_x = c.iter().map(|p| p[0]).fold(f64::MIN, f64::max);
        assert!((max_x - 7.0).abs() < 1e-12);
    }

    #[test]
    fn bent_snake_follows_joint_angles() {
        let r = Robot::Snake2d(Snake2d::default());
        let q = Config::from_slice(&[0.0, 0.0, 0.0, std::f64::consts::FRAC_PI_2, 0.0]).unwrap();
        let b = r.body(&q).unwrap();
        let l2 = b.rects()[1];
        assert!((l2.cx - 2.0).abs() < 1e-12 && (l2.cy - 1.0).abs() < 1e-12);
    }
}

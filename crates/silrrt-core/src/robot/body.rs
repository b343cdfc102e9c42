//! The bodies of the planar robots as rectangles in the workspace.

use super::Robot;
use crate::config::Config;
use crate::geometry::world::{Pose2, Vec2};
use parry2d::math::Rotation;

/// A rectangle in the plane: centre, heading and half extents.
///
/// Its fields are read through methods, so that nothing changes the heading
/// without its sine and cosine, which it keeps, computed once by [`Rect::new`]:
/// a snake pose's collision test needs them for the corners, for each
/// link's pose and for the self-collision test, and computing them there
/// each time was a third of a snake plan's time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rect {
    /// Centre x.
    cx: f64,
    /// Centre y.
    cy: f64,
    /// Heading (radians) of the rectangle's local x axis.
    angle: f64,
    /// Half extent along the local x axis.
    hx: f64,
    /// Half extent along the local y axis.
    hy: f64,
    /// `angle.sin_cos()`.
    turn: (f64, f64),
}

impl Rect {
    /// A rectangle centred at `(cx, cy)` with heading `angle` and half
    /// extents `hx`, `hy`.
    pub fn new(cx: f64, cy: f64, angle: f64, hx: f64, hy: f64) -> Rect {
        Rect::turned(cx, cy, angle, angle.sin_cos(), hx, hy)
    }

    /// [`Rect::new`] given the heading's `angle.sin_cos()` too.
    fn turned(cx: f64, cy: f64, angle: f64, turn: (f64, f64), hx: f64, hy: f64) -> Rect {
        Rect {
            cx,
            cy,
            angle,
            hx,
            hy,
            turn,
        }
    }

    /// The centre.
    pub fn center(&self) -> [f64; 2] {
        [self.cx, self.cy]
    }

    /// The heading (radians) of the local x axis.
    pub fn angle(&self) -> f64 {
        self.angle
    }

    /// The half extents along the local x and y axes.
    pub fn half_extents(&self) -> [f64; 2] {
        [self.hx, self.hy]
    }

    /// The heading's `(sine, cosine)`, as kept.
    pub fn turn(&self) -> (f64, f64) {
        self.turn
    }

    /// The four corners, counter-clockwise.
    pub fn corners(&self) -> [[f64; 2]; 4] {
        crate::geometry::obstacle::rect_corners_turned(
            [self.cx, self.cy],
            [self.hx, self.hy],
            self.turn,
        )
    }

    /// The parry pose of the rectangle (the same as `Pose2::new` from its
    /// centre and angle, without computing the sine and cosine again).
    pub fn pose(&self) -> Pose2 {
        let (sin, cos) = self.turn;
        Pose2::from_parts(
            Vec2::new(self.cx, self.cy),
            Rotation::from_cos_sin_unchecked(cos, sin),
        )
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

    /// No rectangles: what [`Robot::fill_body`] starts from. All zeros
    /// (the unused slots are never read), which the compiler sets with a few
    /// stores where any other constant is copied in by a call.
    pub const EMPTY: Body = Body {
        rects: [Rect {
            cx: 0.0,
            cy: 0.0,
            angle: 0.0,
            hx: 0.0,
            hy: 0.0,
            turn: (0.0, 0.0),
        }; 3],
        len: 0,
    };
}

impl Robot {
    /// The body of a planar rectangle robot or snake at `q`; `None` for the
    /// point robots, whose body is their position.
    pub fn body(&self, q: &Config) -> Option<Body> {
        let mut body = Body::EMPTY;
        self.fill_body(q, &mut body).then_some(body)
    }

    /// [`Robot::body`] written into `body`, which a collision check keeps
    /// on its stack: returning the 200-byte body cost a copy per pose
    /// checked. False (and `body` left empty) for the point robots.
    #[inline]
    pub fn fill_body(&self, q: &Config, body: &mut Body) -> bool {
        match *self {
            Robot::Point2d | Robot::Point3d => {
                body.len = 0;
                false
            }
            Robot::Rigid2d(r) => {
                let [hx, hy] = r.half_extents;
                body.rects[0] = if r.offset == [0.0, 0.0] {
                    Rect::new(q[0], q[1], q[2], hx, hy)
                } else {
                    let (sn, cs) = q[2].sin_cos();
                    let [ox, oy] = r.offset;
                    let (x, y) = (q[0] + cs * ox - sn * oy, q[1] + sn * ox + cs * oy);
                    Rect::turned(x, y, q[2], (sn, cs), hx, hy)
                };
                body.len = 1;
                true
            }
            Robot::Snake2d(s) => {
                let (mut x, mut y) = (q[0], q[1]);
                let mut phi = q[2];
                let half_len = s.link_length * 0.5;
                for (i, rect) in body.rects.iter_mut().enumerate() {
                    if i > 0 {
                        phi += q[2 + i];
                    }
                    let (sn, cs) = phi.sin_cos();
                    *rect = Rect::turned(
                        x + half_len * cs,
                        y + half_len * sn,
                        phi,
                        (sn, cs),
                        half_len,
                        s.link_width * 0.5,
                    );
                    x += s.link_length * cs;
                    y += s.link_length * sn;
                }
                body.len = 3;
                true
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
    fn a_rects_pose_and_corners_are_those_of_its_angle_to_the_bit() {
        use crate::geometry::obstacle::rect_corners;
        for angle in [0.0, 0.3, -1.2, 2.9, -3.1, std::f64::consts::PI, 7.5, 1e-9] {
            let r = Rect::new(1.5, -2.25, angle, 0.75, 0.2);
            let from_angle = Pose2::new(Vec2::new(1.5, -2.25), angle);
            assert_eq!(r.pose(), from_angle, "angle {angle}");
            assert_eq!(r.corners(), rect_corners([1.5, -2.25], [0.75, 0.2], angle));
        }
        // A snake's links: the same as rectangles built from their angles.
        let snake = Robot::Snake2d(Snake2d::default());
        let q = Config::from_slice(&[3.0, 4.0, 0.7, -0.9, 1.1]).unwrap();
        for l in snake.body(&q).unwrap().rects() {
            let ([cx, cy], [hx, hy]) = (l.center(), l.half_extents());
            assert_eq!(*l, Rect::new(cx, cy, l.angle(), hx, hy));
        }
    }

    #[test]
    fn an_offset_rectangle_turns_about_the_configurations_point() {
        use crate::robot::Rigid2d;
        let r = Robot::Rigid2d(Rigid2d {
            offset: [2.0, 0.0],
            ..Rigid2d::default()
        });
        let q = Config::from_slice(&[1.0, 1.0, std::f64::consts::FRAC_PI_2]).unwrap();
        let rect = r.body(&q).unwrap().rects()[0];
        assert!((rect.cx - 1.0).abs() < 1e-12 && (rect.cy - 3.0).abs() < 1e-12);
        assert!((rect.angle() - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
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

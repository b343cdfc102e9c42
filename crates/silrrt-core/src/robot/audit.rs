//! An independent audit of configurations and paths.
//!
//! This code shares the robot's kinematics with the planners but none of
//! their collision queries: it tests obstacles one at a time (see
//! [`CollisionWorld`]'s audit path) and says *why* something is invalid, so
//! the scene loader can report it and the tests can re-check every path.

use super::Robot;
use super::checker::rects_meet_by_parry;
use crate::config::Config;
use crate::geometry::world::{Vec2, Vec3};
use crate::geometry::{Bounds, CollisionWorld};

/// Why a configuration is invalid.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum Invalidity {
    /// A coordinate is NaN or infinite.
    #[error("coordinate {0} is not finite")]
    NonFinite(usize),
    /// The wrong number of coordinates.
    #[error("has {got} coordinates, the {robot} robot needs {want}")]
    WrongDims {
        /// The robot kind.
        robot: &'static str,
        /// Its dimension.
        want: usize,
        /// What was given.
        got: usize,
    },
    /// A snake joint is past its limit.
    #[error("joint q{joint} = {value} is past the joint limit {limit}")]
    JointLimit {
        /// 1 or 2.
        joint: usize,
        /// The joint angle.
        value: f64,
        /// The limit.
        limit: f64,
    },
    /// Part of the body lies outside the bounds.
    #[error("the robot's body is out of bounds")]
    OutOfBounds,
    /// The body intersects an obstacle.
    #[error("in collision with obstacles[{0}]")]
    Collision(usize),
    /// The snake's links 1 and 3 overlap.
    #[error("links 1 and 3 of the snake overlap (self-collision)")]
    SelfCollision,
}

/// Checks one configuration and says why it is invalid.
pub fn diagnose(
    robot: &Robot,
    bounds: &Bounds,
    world: &CollisionWorld,
    q: &Config,
) -> Result<(), Invalidity> {
    if q.dims() != robot.dims() {
        return Err(Invalidity::WrongDims {
            robot: robot.kind_name(),
            want: robot.dims(),
            got: q.dims(),
        });
    }
    if let Some(i) = q.as_slice().iter().position(|v| !v.is_finite()) {
        return Err(Invalidity::NonFinite(i));
    }
    match robot {
        Robot::Point2d | Robot::Point3d => {
            if !bounds.contains(q.as_slice()) {
                return Err(Invalidity::OutOfBounds);
            }
            let hit = if robot.workspace_dims() == 2 {
                world.first_hit_point2(Vec2::new(q[0], q[1]))
            } else {
                world.first_hit_point3(Vec3::new(q[0], q[1], q[2]))
            };
            hit.map_or(Ok(()), |i| Err(Invalidity::Collision(i)))
        }
        Robot::Rigid2d(_) | Robot::Snake2d(_) => {
            if let Robot::Snake2d(s) = robot {
                for joint in 1..=2 {
                    let value = q[2 + joint];
                    if value.abs() > s.joint_limit {
                        return Err(Invalidity::JointLimit {
                            joint,
                            value,
                            limit: s.joint_limit,
                        });
                    }
                }
            }
            let body = robot.body(q).ok_or(Invalidity::OutOfBounds)?;
            for rect in body.rects() {
                if !rect.corners().iter().all(|c| bounds.contains2(c[0], c[1])) {
                    return Err(Invalidity::OutOfBounds);
                }
            }
            for rect in body.rects() {
                if let Some(i) = world.first_hit_cuboid2(&rect.pose(), rect.half()) {
                    return Err(Invalidity::Collision(i));
                }
            }
            if let [first, _, last] = body.rects()
                && rects_meet_by_parry(first, last)
            {
                return Err(Invalidity::SelfCollision);
            }
            Ok(())
        }
    }
}

/// Checks the motion `a`–`b`, endpoints included. Point robots get an exact
/// segment test; the others are sampled at steps of at most `resolution`.
/// On failure, returns the fraction along the edge and the reason.
pub fn diagnose_edge(
    robot: &Robot,
    bounds: &Bounds,
    world: &CollisionWorld,
    a: &Config,
    b: &Config,
    resolution: f64,
) -> Result<(), (f64, Invalidity)> {
    diagnose(robot, bounds, world, a).map_err(|e| (0.0, e))?;
    diagnose(robot, bounds, world, b).map_err(|e| (1.0, e))?;
    match robot {
        Robot::Point2d => world
            .first_hit_segment2(Vec2::new(a[0], a[1]), Vec2::new(b[0], b[1]))
            .map_or(Ok(()), |i| Err((f64::NAN, Invalidity::Collision(i)))),
        Robot::Point3d => world
            .first_hit_segment3(Vec3::new(a[0], a[1], a[2]), Vec3::new(b[0], b[1], b[2]))
            .map_or(Ok(()), |i| Err((f64::NAN, Invalidity::Collision(i)))),
        Robot::Rigid2d(_) | Robot::Snake2d(_) => {
            let steps = (robot.distance(a, b) / resolution).ceil().max(1.0) as usize;
            for i in 1..steps {
                let t = i as f64 / steps as f64;
                diagnose(robot, bounds, world, &robot.interpolate(a, b, t)).map_err(|e| (t, e))?;
            }
            Ok(())
        }
    }
}

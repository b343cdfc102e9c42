//! The path validator: re-checks a returned path with the independent audit
//! (obstacle by obstacle, no BVH), at a resolution of the caller's choosing.

use crate::config::Config;
use crate::robot::audit::{self, Invalidity};
use crate::robot::checker::MOTION_SUBDIVISION;
use crate::scene::Scene;

/// Why a path is invalid.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum PathError {
    /// The path has no waypoints.
    #[error("the path is empty")]
    Empty,
    /// The first waypoint is not the start.
    #[error("the path starts at {got:?}, not at the start {start:?}")]
    WrongStart {
        /// The first waypoint.
        got: Config,
        /// The scene's start.
        start: Config,
    },
    /// The last waypoint is outside the goal region.
    #[error("the path ends {distance} from the goal, beyond the goal radius {radius}")]
    MissesGoal {
        /// Distance from the goal.
        distance: f64,
        /// The goal radius.
        radius: f64,
    },
    /// An edge is invalid.
    #[error("edge {edge} is invalid{}: {reason}", where_along(*.t))]
    InvalidEdge {
        /// The edge index (waypoint `edge` to `edge + 1`).
        edge: usize,
        /// Where along it; NaN for the point robots, whose edges are tested
        /// as whole segments.
        t: f64,
        /// Why.
        reason: Invalidity,
    },
    /// A single-waypoint path whose waypoint is invalid.
    #[error("waypoint 0 is invalid: {0}")]
    InvalidWaypoint(Invalidity),
}

/// " at t = …" for a sampled edge, nothing for a whole-segment test.
fn where_along(t: f64) -> String {
    if t.is_nan() {
        String::new()
    } else {
        format!(" at t = {t}")
    }
}

/// The step at which the planners check a motion (the scene's collision
/// resolution over [`MOTION_SUBDIVISION`]): the resolution an audit of
/// their paths uses.
pub fn planner_resolution(scene: &Scene) -> f64 {
    scene.collision_resolution / MOTION_SUBDIVISION
}

/// Checks that `path` starts at the start, ends in the goal region, and that
/// every edge is valid when sampled at `resolution` (point robots: exact).
pub fn validate_path(scene: &Scene, path: &[Config], resolution: f64) -> Result<(), PathError> {
    let first = path.first().ok_or(PathError::Empty)?;
    let robot = &scene.robot;
    if robot.distance(first, &scene.start) > 1e-9 {
        return Err(PathError::WrongStart {
            got: *first,
            start: scene.start,
        });
    }
    let last = path.last().ok_or(PathError::Empty)?;
    let distance = robot.distance(last, &scene.goal);
    if distance > scene.goal_radius + 1e-9 {
        return Err(PathError::MissesGoal {
            distance,
            radius: scene.goal_radius,
        });
    }
    if path.len() == 1 {
        return scene.diagnose(first).map_err(PathError::InvalidWaypoint);
    }
    for (edge, w) in path.windows(2).enumerate() {
        audit::diagnose_edge(
            robot,
            &scene.bounds,
            scene.world(),
            &w[0],
            &w[1],
            resolution,
        )
        .map_err(|(t, reason)| PathError::InvalidEdge { edge, t, reason })?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_edge_error_says_where_along_only_for_sampled_edges() {
        let at = |t| {
            PathError::InvalidEdge {
                edge: 3,
                t,
                reason: Invalidity::NonFinite(1),
            }
            .to_string()
        };
        assert_eq!(
            at(0.25),
            "edge 3 is invalid at t = 0.25: coordinate 1 is not finite"
        );
        assert_eq!(
            at(f64::NAN),
            "edge 3 is invalid: coordinate 1 is not finite"
        );
    }
}

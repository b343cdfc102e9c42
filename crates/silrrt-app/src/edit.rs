//! Scene edits and their undo/redo history: the workbench's editing logic,
//! free of any GUI type so that it is tested headlessly.

use silrrt_core::config::Config;
use silrrt_core::geometry::{Bounds, Obstacle};
use silrrt_core::robot::Robot;
use silrrt_core::scene::SceneParts;

/// Smallest half extent or radius an edit can give an obstacle.
pub const MIN_SIZE: f64 = 0.05;

/// Most snapshots kept for undo.
pub const HISTORY_LIMIT: usize = 200;

/// What is selected on the canvas and in the panel.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Selection {
    /// Nothing.
    #[default]
    None,
    /// An obstacle, by index.
    Obstacle(usize),
    /// The start configuration.
    Start,
    /// The goal configuration.
    Goal,
}

/// One change to the scene being edited.
#[derive(Clone, Debug, PartialEq)]
pub enum Edit {
    /// A new box at a workspace point.
    AddBox([f64; 3]),
    /// A new ball at a workspace point.
    AddBall([f64; 3]),
    /// A new convex polygon (a hexagon) around a workspace point, 2D only.
    AddPolygon([f64; 3]),
    /// Moves one vertex of a polygon: obstacle index, vertex index, the
    /// vertex's new position. Refused when the polygon would stop being
    /// convex.
    MoveVertex(usize, usize, [f64; 2]),
    /// Removes an obstacle.
    Delete(usize),
    /// Moves an obstacle's centre.
    MoveObstacle(usize, [f64; 3]),
    /// Replaces an obstacle (numeric edits, resize, rotate).
    SetObstacle(usize, Obstacle),
    /// A new start configuration.
    SetStart(Config),
    /// A new goal configuration.
    SetGoal(Config),
    /// Another robot (kind or parameters); configurations, bounds and
    /// obstacles are carried over to its workspace.
    SetRobot(Robot),
    /// New workspace bounds.
    SetBounds(Bounds),
    /// A new goal radius.
    SetGoalRadius(f64),
    /// A whole new scene (loaded or generated).
    Replace(SceneParts),
}

/// Why an edit was refused.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum EditError {
    /// The obstacle index does not exist.
    #[error("there is no obstacle {0}")]
    NoObstacle(usize),
    /// A replacement obstacle lives in the other workspace dimension.
    #[error("obstacle {index} is {got}D in a {want}D workspace")]
    WrongDims {
        /// The obstacle.
        index: usize,
        /// Its dimension.
        got: usize,
        /// The workspace's.
        want: usize,
    },
    /// A configuration of the wrong length.
    #[error("the {what} needs {want} coordinates, got {got}")]
    WrongConfig {
        /// `start` or `goal`.
        what: &'static str,
        /// Coordinates given.
        got: usize,
        /// Coordinates the robot has.
        want: usize,
    },
    /// The obstacle is not a polygon, or has no such vertex.
    #[error("obstacle {0} has no vertex {1}")]
    NoVertex(usize, usize),
    /// Polygons are 2D obstacles.
    #[error("polygons are for 2D workspaces")]
    PolygonIn3d,
    /// The edit would leave a polygon that is not strictly convex.
    #[error("obstacle {0}: {1}")]
    NotConvex(usize, silrrt_core::geometry::polygon::PolygonFault),
    /// A number that must be positive and finite is not.
    #[error("the {0} must be a positive number, got {1}")]
    NotPositive(&'static str, f64),
}

/// Applies `edit` to `parts`; on error `parts` is unchanged.
pub fn apply(parts: &mut SceneParts, edit: &Edit) -> Result<(), EditError> {
    let dims = parts.robot.workspace_dims();
    match edit {
        Edit::AddBox(c) => parts.obstacles.push(new_box(dims, *c)),
        Edit::AddBall(c) => parts.obstacles.push(new_ball(dims, *c)),
        Edit::AddPolygon(c) => {
            if dims != 2 {
                return Err(EditError::PolygonIn3d);
            }
            parts.obstacles.push(new_polygon(*c));
        }
        Edit::MoveVertex(i, k, to) => {
            check_index(parts, *i)?;
            let Obstacle::Polygon2d { vertices } = &parts.obstacles[*i] else {
                return Err(EditError::NoVertex(*i, *k));
            };
            let mut moved = vertices.clone();
            let v = moved.get_mut(*k).ok_or(EditError::NoVertex(*i, *k))?;
            *v = *to;
            silrrt_core::geometry::polygon::check_convex(&moved)
                .map_err(|fault| EditError::NotConvex(*i, fault))?;
            parts.obstacles[*i] = Obstacle::Polygon2d { vertices: moved };
        }
        Edit::Delete(i) => {
            check_index(parts, *i)?;
            parts.obstacles.remove(*i);
        }
        Edit::MoveObstacle(i, to) => {
            check_index(parts, *i)?;
            set_center(&mut parts.obstacles[*i], *to);
        }
        Edit::SetObstacle(i, o) => {
            check_index(parts, *i)?;
            if o.dims() != dims {
                return Err(EditError::WrongDims {
                    index: *i,
                    got: o.dims(),
                    want: dims,
                });
            }
            if let Obstacle::Polygon2d { vertices } = o {
                silrrt_core::geometry::polygon::check_convex(vertices)
                    .map_err(|fault| EditError::NotConvex(*i, fault))?;
            }
            parts.obstacles[*i] = clamp_sizes(o.clone());
        }
        Edit::SetStart(q) => parts.start = check_config(parts, "start", q)?,
        Edit::SetGoal(q) => parts.goal = check_config(parts, "goal", q)?,
        Edit::SetRobot(r) => convert_robot(parts, *r),
        Edit::SetBounds(b) => {
            let mut b = *b;
            b.dims = dims;
            for i in 0..dims {
                if b.max[i] <= b.min[i] {
                    b.max[i] = b.min[i] + 1.0;
                }
            }
            parts.bounds = b;
        }
        Edit::SetGoalRadius(r) => {
            if !(r.is_finite() && *r > 0.0) {
                return Err(EditError::NotPositive("goal radius", *r));
            }
            parts.goal_radius = *r;
        }
        Edit::Replace(p) => *parts = p.clone(),
    }
    Ok(())
}

fn check_index(parts: &SceneParts, i: usize) -> Result<(), EditError> {
    if i < parts.obstacles.len() {
        Ok(())
    } else {
        Err(EditError::NoObstacle(i))
    }
}

fn check_config(parts: &SceneParts, what: &'static str, q: &Config) -> Result<Config, EditError> {
    let want = parts.robot.dims();
    if q.dims() != want {
        return Err(EditError::WrongConfig {
            what,
            got: q.dims(),
            want,
        });
    }
    Ok(parts.robot.normalize(q))
}

fn new_box(dims: usize, c: [f64; 3]) -> Obstacle {
    if dims == 3 {
        Obstacle::Box3d {
            center: c,
            half_extents: [2.0; 3],
            rotation: [0.0; 3],
        }
    } else {
        Obstacle::Box2d {
            center: [c[0], c[1]],
            half_extents: [2.0, 1.0],
            angle: 0.0,
        }
    }
}

fn new_ball(dims: usize, c: [f64; 3]) -> Obstacle {
    if dims == 3 {
        Obstacle::Ball3d {
            center: c,
            radius: 1.5,
        }
    } else {
        Obstacle::Ball2d {
            center: [c[0], c[1]],
            radius: 1.5,
        }
    }
}

/// Half the width of the hexagon [`Edit::AddPolygon`] adds.
const NEW_POLYGON_RADIUS: f64 = 2.0;

fn new_polygon(c: [f64; 3]) -> Obstacle {
    let vertices = (0..6)
        .map(|k| {
            let a = std::f64::consts::TAU * k as f64 / 6.0;
            [
                c[0] + NEW_POLYGON_RADIUS * a.cos(),
                c[1] + NEW_POLYGON_RADIUS * a.sin(),
            ]
        })
        .collect();
    Obstacle::Polygon2d { vertices }
}

/// The centre of an obstacle as three numbers (z = 0 in 2D); a polygon's
/// is the mean of its vertices.
pub fn center_of(o: &Obstacle) -> [f64; 3] {
    match *o {
        Obstacle::Box2d { center, .. } | Obstacle::Ball2d { center, .. } => {
            [center[0], center[1], 0.0]
        }
        Obstacle::Polygon2d { ref vertices } => {
            let [x, y] = silrrt_core::geometry::polygon::vertex_mean(vertices);
            [x, y, 0.0]
        }
        Obstacle::Box3d { center, .. } | Obstacle::Ball3d { center, .. } => center,
    }
}

fn set_center(o: &mut Obstacle, to: [f64; 3]) {
    let from = center_of(o);
    match o {
        Obstacle::Box2d { center, .. } | Obstacle::Ball2d { center, .. } => {
            *center = [to[0], to[1]];
        }
        Obstacle::Polygon2d { vertices } => {
            for v in vertices {
                v[0] += to[0] - from[0];
                v[1] += to[1] - from[1];
            }
        }
        Obstacle::Box3d { center, .. } | Obstacle::Ball3d { center, .. } => *center = to,
    }
}

/// Keeps sizes at or above [`MIN_SIZE`] and finite.
fn clamp_sizes(o: Obstacle) -> Obstacle {
    let c = |v: f64| {
        if v.is_finite() {
            v.max(MIN_SIZE)
        } else {
            MIN_SIZE
        }
    };
    match o {
        Obstacle::Box2d {
            center,
            half_extents,
            angle,
        } => Obstacle::Box2d {
            center,
            half_extents: half_extents.map(c),
            angle,
        },
        Obstacle::Ball2d { center, radius } => Obstacle::Ball2d {
            center,
            radius: c(radius),
        },
        Obstacle::Box3d {
            center,
            half_extents,
            rotation,
        } => Obstacle::Box3d {
            center,
            half_extents: half_extents.map(c),
            rotation,
        },
        Obstacle::Ball3d { center, radius } => Obstacle::Ball3d {
            center,
            radius: c(radius),
        },
        polygon @ Obstacle::Polygon2d { .. } => polygon,
    }
}

/// Switches the robot, carrying the configurations over (shared
/// coordinates kept, new ones zero) and, when the workspace dimension
/// changes, the bounds and obstacles (2D shapes extruded about the middle
/// height, 3D shapes flattened).
fn convert_robot(parts: &mut SceneParts, robot: Robot) {
    let old_dims = parts.robot.workspace_dims();
    let new_dims = robot.workspace_dims();
    let carry = |q: &Config| {
        let mut v = vec![0.0; robot.dims()];
        let n = robot.workspace_dims().min(parts.robot.workspace_dims());
        v[..n].copy_from_slice(&q.as_slice()[..n]);
        // A heading stays a heading between the planar bodies.
        if parts.robot.dims() >= 3 && robot.dims() >= 3 && old_dims == 2 && new_dims == 2 {
            v[2] = q[2];
        }
        robot.normalize(&Config::from_slice(&v).unwrap_or(*q))
    };
    let (start, goal) = (carry(&parts.start), carry(&parts.goal));
    if old_dims != new_dims {
        let b = parts.bounds;
        let mid = if old_dims == 2 {
            0.5 * (b.min[0] + b.max[0])
        } else {
            0.0
        };
        if new_dims == 3 {
            parts.bounds = Bounds::new(
                &[b.min[0], b.min[1], b.min[0]],
                &[b.max[0], b.max[1], b.max[0]],
            );
        } else {
            parts.bounds = Bounds::new(&[b.min[0], b.min[1]], &[b.max[0], b.max[1]]);
        }
        parts.obstacles = parts
            .obstacles
            .iter()
            .map(|o| change_dims(o, new_dims, mid))
            .collect();
    }
    parts.robot = robot;
    parts.start = start;
    parts.goal = goal;
}

fn change_dims(o: &Obstacle, dims: usize, mid: f64) -> Obstacle {
    match (o.clone(), dims) {
        // A 3D workspace has no polygons: the polygon's bounding box,
        // extruded.
        (Obstacle::Polygon2d { vertices }, 3) => {
            let (lo, hi) = silrrt_core::geometry::polygon::bounding_box(&vertices);
            let half = [0.5 * (hi[0] - lo[0]), 0.5 * (hi[1] - lo[1])];
            Obstacle::Box3d {
                center: [0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), mid],
                half_extents: [half[0], half[1], half[0].max(1.0)],
                rotation: [0.0; 3],
            }
        }
        (
            Obstacle::Box2d {
                center,
                half_extents,
                angle,
            },
            3,
        ) => Obstacle::Box3d {
            center: [center[0], center[1], mid],
            half_extents: [half_extents[0], half_extents[1], half_extents[0].max(1.0)],
            rotation: [0.0, 0.0, angle],
        },
        (Obstacle::Ball2d { center, radius }, 3) => Obstacle::Ball3d {
            center: [center[0], center[1], mid],
            radius,
        },
        (
            Obstacle::Box3d {
                center,
                half_extents,
                rotation,
            },
            2,
        ) => Obstacle::Box2d {
            center: [center[0], center[1]],
            half_extents: [half_extents[0], half_extents[1]],
            angle: rotation[2],
        },
        (Obstacle::Ball3d { center, radius }, 2) => Obstacle::Ball2d {
            center: [center[0], center[1]],
            radius,
        },
        (same, _) => same,
    }
}

/// Undo and redo over whole-scene snapshots. Scenes are small (tens of
/// obstacles), so a snapshot per edit is simpler and safer than inverse
/// commands, and a drag is one entry however many moves it makes.
#[derive(Clone, Debug, Default)]
pub struct History {
    undo: Vec<SceneParts>,
    redo: Vec<SceneParts>,
}

impl History {
    /// Remembers `before` as the state to return to; clears the redo stack.
    pub fn record(&mut self, before: SceneParts) {
        self.undo.push(before);
        if self.undo.len() > HISTORY_LIMIT {
            self.undo.remove(0);
        }
        self.redo.clear();
    }

    /// The state before the last edit, if any; `current` goes to redo.
    pub fn undo(&mut self, current: &SceneParts) -> Option<SceneParts> {
        let prev = self.undo.pop()?;
        self.redo.push(current.clone());
        Some(prev)
    }

    /// The state undone last, if any; `current` goes back to undo.
    pub fn redo(&mut self, current: &SceneParts) -> Option<SceneParts> {
        let next = self.redo.pop()?;
        self.undo.push(current.clone());
        Some(next)
    }

    /// Whether there is something to undo.
    pub fn can_undo(&self) -> bool {
        !self.undo.is_empty()
    }

    /// Whether there is something to redo.
    pub fn can_redo(&self) -> bool {
        !self.redo.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use silrrt_core::robot::Rigid2d;

    fn parts() -> SceneParts {
        silrrt_core::scene::Scene::from_json("t", include_str!("../../../scenes/2d-two-rooms.json"))
            .unwrap()
            .parts()
    }

    #[test]
    fn add_move_delete_obstacles() {
        let mut p = parts();
        let n = p.obstacles.len();
        apply(&mut p, &Edit::AddBall([5.0, 6.0, 0.0])).unwrap();
        assert_eq!(p.obstacles.len(), n + 1);
        apply(&mut p, &Edit::MoveObstacle(n, [7.0, 8.0, 0.0])).unwrap();
        assert_eq!(center_of(&p.obstacles[n]), [7.0, 8.0, 0.0]);
        apply(&mut p, &Edit::Delete(n)).unwrap();
        assert_eq!(p.obstacles.len(), n);
        assert_eq!(
            apply(&mut p, &Edit::Delete(99)),
            Err(EditError::NoObstacle(99))
        );
    }

    #[test]
    fn sizes_are_clamped_and_dims_checked() {
        let mut p = parts();
        let o = Obstacle::Box2d {
            center: [1.0, 1.0],
            half_extents: [-3.0, f64::NAN],
            angle: 0.0,
        };
        apply(&mut p, &Edit::SetObstacle(0, o)).unwrap();
        match p.obstacles[0] {
            Obstacle::Box2d { half_extents, .. } => assert_eq!(half_extents, [MIN_SIZE; 2]),
            _ => panic!(),
        }
        let ball3 = Obstacle::Ball3d {
            center: [0.0; 3],
            radius: 1.0,
        };
        assert!(matches!(
            apply(&mut p, &Edit::SetObstacle(0, ball3)),
            Err(EditError::WrongDims { .. })
        ));
    }

    #[test]
    fn wrong_config_length_is_refused() {
        let mut p = parts();
        let q = Config::from_slice(&[1.0, 2.0, 3.0]).unwrap();
        assert!(matches!(
            apply(&mut p, &Edit::SetStart(q)),
            Err(EditError::WrongConfig { want: 2, .. })
        ));
    }

    #[test]
    fn robot_change_carries_configurations_and_workspace() {
        let mut p = parts();
        let start = p.start;
        apply(&mut p, &Edit::SetRobot(Robot::Rigid2d(Rigid2d::default()))).unwrap();
        assert_eq!(p.start.dims(), 3);
        assert_eq!(&p.start.as_slice()[..2], &start.as_slice()[..2]);
        let n = p.obstacles.len();
        apply(&mut p, &Edit::SetRobot(Robot::Point3d)).unwrap();
        assert_eq!(p.bounds.dims, 3);
        assert_eq!(p.obstacles.len(), n);
        assert!(p.obstacles.iter().all(|o| o.dims() == 3));
        apply(&mut p, &Edit::SetRobot(Robot::Point2d)).unwrap();
        assert!(p.obstacles.iter().all(|o| o.dims() == 2));
    }

    #[test]
    fn undo_and_redo_walk_the_history() {
        let mut p = parts();
        let mut h = History::default();
        let original = p.obstacles.len();
        for _ in 0..3 {
            h.record(p.clone());
            apply(&mut p, &Edit::AddBox([3.0, 3.0, 0.0])).unwrap();
        }
        assert_eq!(p.obstacles.len(), original + 3);
        p = h.undo(&p).unwrap();
        p = h.undo(&p).unwrap();
        assert_eq!(p.obstacles.len(), original + 1);
        p = h.redo(&p).unwrap();
        assert_eq!(p.obstacles.len(), original + 2);
        // A new edit drops the redo stack.
        h.record(p.clone());
        apply(&mut p, &Edit::Delete(0)).unwrap();
        assert!(!h.can_redo());
        assert!(h.redo(&p).is_none());
        while let Some(prev) = h.undo(&p) {
            p = prev;
        }
        assert_eq!(p.obstacles.len(), original);
    }
}

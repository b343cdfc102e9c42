//! Scenes (docs/protocol.md §1): one planning problem — robot, bounds, obstacles,
//! start and goal — loaded from and saved to JSON, validated on the way in.

mod error;
pub mod file;

pub use error::{FieldError, SceneError};
pub use file::SceneFile;

use crate::config::Config;
use crate::geometry::{Bounds, CollisionWorld, Obstacle};
use crate::robot::audit::{self, Invalidity};
use crate::robot::{CollisionChecker, Robot};
use std::path::Path;
use std::sync::Arc;

/// The default goal radius in a workspace of side [`REFERENCE_SIDE`]
/// (docs/protocol.md §1).
pub const DEFAULT_GOAL_RADIUS: f64 = 1.0;
/// The default collision resolution in a workspace of side
/// [`REFERENCE_SIDE`] (docs/protocol.md §1).
pub const DEFAULT_COLLISION_RESOLUTION: f64 = 0.1;
/// The default step size (the planners' largest extension, in the metric
/// `d`) in a workspace of side [`REFERENCE_SIDE`] (docs/protocol.md §3).
pub const DEFAULT_STEP_SIZE: f64 = 2.0;
/// The side of the protocol's workspaces. A scene's lengths are measured
/// against it: a file that leaves out its goal radius, collision resolution
/// or step size gets the default times [`length_scale`], so a scene and the
/// same scene scaled by `k` plan alike.
pub const REFERENCE_SIDE: f64 = 32.0;

/// How many times larger than the protocol's workspace these bounds are:
/// the largest side over [`REFERENCE_SIDE`].
pub fn length_scale(bounds: &Bounds) -> f64 {
    (0..bounds.dims)
        .map(|i| bounds.extent(i))
        .fold(0.0, f64::max)
        / REFERENCE_SIDE
}

/// The lengths a scene file may leave out, which follow the scene's size.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SceneLengths {
    /// See [`Scene::goal_radius`].
    pub goal_radius: f64,
    /// See [`Scene::collision_resolution`].
    pub collision_resolution: f64,
    /// See [`Scene::step_size`].
    pub step_size: f64,
}

impl SceneLengths {
    /// The defaults for a scene of these bounds: the protocol's values
    /// times [`length_scale`].
    pub fn default_for(bounds: &Bounds) -> SceneLengths {
        let k = length_scale(bounds);
        SceneLengths {
            goal_radius: DEFAULT_GOAL_RADIUS * k,
            collision_resolution: DEFAULT_COLLISION_RESOLUTION * k,
            step_size: DEFAULT_STEP_SIZE * k,
        }
    }
}
/// The largest magnitude accepted for any number in a scene, so that no
/// geometry query overflows.
pub const MAX_ABS_COORD: f64 = 1e6;

/// A validated planning problem with its collision world built.
#[derive(Clone)]
pub struct Scene {
    /// A label for humans.
    pub name: String,
    /// The robot.
    pub robot: Robot,
    /// The workspace bounds.
    pub bounds: Bounds,
    /// The obstacles, in file order.
    pub obstacles: Vec<Obstacle>,
    /// The start configuration (heading wrapped to `[-pi, pi)`).
    pub start: Config,
    /// The goal configuration (heading wrapped to `[-pi, pi)`).
    pub goal: Config,
    /// The goal is reached within this distance `d` of `goal`.
    pub goal_radius: f64,
    /// Rigid and snake edges are checked at steps of at most this.
    pub collision_resolution: f64,
    /// The planners' largest extension, in the metric `d`, unless a plan's
    /// settings give their own.
    pub step_size: f64,
    world: Arc<CollisionWorld>,
}

impl std::fmt::Debug for Scene {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Scene")
            .field("name", &self.name)
            .field("robot", &self.robot)
            .field("obstacles", &self.obstacles.len())
            .field("start", &self.start)
            .field("goal", &self.goal)
            .finish()
    }
}

/// Everything that makes a scene, before validation.
#[derive(Clone, Debug, PartialEq)]
pub struct SceneParts {
    /// See [`Scene::name`].
    pub name: String,
    /// See [`Scene::robot`].
    pub robot: Robot,
    /// See [`Scene::bounds`].
    pub bounds: Bounds,
    /// See [`Scene::obstacles`].
    pub obstacles: Vec<Obstacle>,
    /// See [`Scene::start`].
    pub start: Config,
    /// See [`Scene::goal`].
    pub goal: Config,
    /// See [`Scene::goal_radius`].
    pub goal_radius: f64,
    /// See [`Scene::collision_resolution`].
    pub collision_resolution: f64,
    /// See [`Scene::step_size`].
    pub step_size: f64,
}

impl SceneParts {
    /// The same scene `k` times larger: every length (bounds, obstacles,
    /// the robot's sizes and angle weight, start and goal positions, goal
    /// radius, collision resolution, step size) times `k`, angles kept.
    /// Planning on it draws the same samples, scaled.
    pub fn scaled(&self, k: f64) -> SceneParts {
        let mut b = self.bounds;
        for i in 0..b.dims {
            b.min[i] *= k;
            b.max[i] *= k;
        }
        let positions = self.robot.workspace_dims();
        let scale_config = |q: &Config| {
            let mut q = *q;
            for i in 0..positions {
                q[i] *= k;
            }
            q
        };
        SceneParts {
            name: self.name.clone(),
            robot: self.robot.scaled(k),
            bounds: b,
            obstacles: self.obstacles.iter().map(|o| o.scaled(k)).collect(),
            start: scale_config(&self.start),
            goal: scale_config(&self.goal),
            goal_radius: self.goal_radius * k,
            collision_resolution: self.collision_resolution * k,
            step_size: self.step_size * k,
        }
    }
}

impl Scene {
    /// Validates the parts and builds the collision world. Errors name the
    /// JSON path of the offending field, as in a scene file.
    pub fn new(parts: SceneParts) -> Result<Scene, FieldError> {
        let scene = Scene::draft(parts)?;
        for (field, q) in [("start", &scene.start), ("goal", &scene.goal)] {
            scene.diagnose(q).map_err(|e| match e {
                Invalidity::NonFinite(c) => {
                    FieldError::new(format!("{field}[{c}]"), "must be a finite number")
                }
                Invalidity::JointLimit { joint, .. } => {
                    FieldError::new(format!("{field}[{}]", joint + 2), e.to_string())
                }
                other => FieldError::new(field, other.to_string()),
            })?;
        }
        Ok(scene)
    }

    /// Validates everything but the start and the goal, and builds the
    /// collision world: a scene being edited, which can be drawn and whose
    /// endpoints can be diagnosed while they are still invalid. Planners take
    /// scenes from [`Scene::new`].
    pub fn draft(parts: SceneParts) -> Result<Scene, FieldError> {
        let dims = parts.robot.workspace_dims();
        if parts.bounds.dims != dims {
            return Err(FieldError::new(
                "bounds.min",
                format!(
                    "has {} numbers, the {} robot's workspace needs {dims}",
                    parts.bounds.dims,
                    parts.robot.kind_name()
                ),
            ));
        }
        for i in 0..dims {
            if parts.bounds.max[i] <= parts.bounds.min[i] {
                return Err(FieldError::new(
                    format!("bounds.max[{i}]"),
                    format!(
                        "must be > bounds.min[{i}] = {}, got {}",
                        parts.bounds.min[i], parts.bounds.max[i]
                    ),
                ));
            }
        }
        for (i, o) in parts.obstacles.iter().enumerate() {
            if o.dims() != dims {
                return Err(FieldError::new(
                    format!("obstacles[{i}]"),
                    format!("is {}D in a {dims}D workspace", o.dims()),
                ));
            }
        }
        positive("goal_radius", parts.goal_radius)?;
        positive("collision_resolution", parts.collision_resolution)?;
        positive("step_size", parts.step_size)?;
        let robot = parts.robot;
        let world = CollisionWorld::build(dims, &parts.obstacles);
        let start = robot.normalize(&parts.start);
        let goal = robot.normalize(&parts.goal);
        for (field, q) in [("start", &start), ("goal", &goal)] {
            if q.dims() != robot.dims() {
                return Err(FieldError::new(
                    field,
                    format!(
                        "has {} numbers, the {} robot needs {}",
                        q.dims(),
                        robot.kind_name(),
                        robot.dims()
                    ),
                ));
            }
        }
        Ok(Scene {
            name: parts.name,
            robot,
            bounds: parts.bounds,
            obstacles: parts.obstacles,
            start,
            goal,
            goal_radius: parts.goal_radius,
            collision_resolution: parts.collision_resolution,
            step_size: parts.step_size,
            world: Arc::new(world),
        })
    }

    /// Loads and validates a scene file.
    pub fn load(path: impl AsRef<Path>) -> Result<Scene, SceneError> {
        let path = path.as_ref();
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|error| SceneError::Io {
            file: file.clone(),
            error,
        })?;
        Scene::from_json(&file, &text)
    }

    /// Parses and validates scene JSON; `file` names the source in errors.
    pub fn from_json(file: &str, text: &str) -> Result<Scene, SceneError> {
        let invalid = |error| SceneError::Invalid {
            file: file.to_string(),
            error,
        };
        let raw = SceneFile::parse(text).map_err(invalid)?;
        let parts = raw.to_parts().map_err(invalid)?;
        Scene::new(parts).map_err(invalid)
    }

    /// The scene as pretty JSON in the file format.
    pub fn to_json(&self) -> String {
        let mut s = serde_json::to_string_pretty(&SceneFile::from_scene(self))
            .unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"));
        s.push('\n');
        s
    }

    /// Saves the scene atomically (temporary file, then rename).
    pub fn save(&self, path: impl AsRef<Path>) -> Result<(), SceneError> {
        let path = path.as_ref();
        crate::io::write_atomic(path, self.to_json().as_bytes()).map_err(|error| SceneError::Io {
            file: path.display().to_string(),
            error,
        })
    }

    /// The parts of this scene, for editing and re-validation.
    pub fn parts(&self) -> SceneParts {
        SceneParts {
            name: self.name.clone(),
            robot: self.robot,
            bounds: self.bounds,
            obstacles: self.obstacles.clone(),
            start: self.start,
            goal: self.goal,
            goal_radius: self.goal_radius,
            collision_resolution: self.collision_resolution,
            step_size: self.step_size,
        }
    }

    /// The same workspace with another start and goal, validated.
    pub fn with_endpoints(&self, start: Config, goal: Config) -> Result<Scene, FieldError> {
        let mut parts = self.parts();
        parts.start = start;
        parts.goal = goal;
        Scene::new(parts)
    }

    /// The collision world built from the obstacles.
    pub fn world(&self) -> &CollisionWorld {
        &self.world
    }

    /// A fresh collision checker (counter at zero) for one plan.
    pub fn checker(&self) -> CollisionChecker<'_> {
        CollisionChecker::new(
            &self.robot,
            &self.bounds,
            &self.world,
            self.collision_resolution,
        )
    }

    /// Whether `q` is within the goal radius of the goal.
    pub fn in_goal(&self, q: &Config) -> bool {
        self.robot.distance(q, &self.goal) <= self.goal_radius
    }

    /// Audits one configuration with the independent checker.
    pub fn diagnose(&self, q: &Config) -> Result<(), Invalidity> {
        audit::diagnose(&self.robot, &self.bounds, &self.world, q)
    }
}

fn positive(path: &str, v: f64) -> Result<(), FieldError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(FieldError::new(path, format!("must be > 0, got {v}")))
    }
}

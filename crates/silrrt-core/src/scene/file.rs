//! The scene file format, version 1 (docs/protocol.md §1), as serde types, and the
//! conversion to and from a validated [`Scene`].
//!
//! Parsing goes through `serde_path_to_error`, so syntax and type errors carry
//! the JSON path; the value checks here add paths of their own.

use super::{FieldError, MAX_ABS_COORD, Scene, SceneLengths, SceneParts};
use crate::config::Config;
use crate::geometry::{Bounds, Obstacle};
use crate::robot::{Rigid2d, Robot, Snake2d};
use serde::{Deserialize, Serialize};

/// The only scene format version so far.
pub const SCENE_VERSION: u32 = 1;

/// A scene file as written on disk.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneFile {
    /// Must be 1.
    pub version: u32,
    /// A label.
    pub name: String,
    /// The robot kind and its parameters.
    pub robot: RobotSpec,
    /// The workspace box.
    pub bounds: BoundsSpec,
    /// Boxes and balls.
    pub obstacles: Vec<ObstacleSpec>,
    /// Start configuration.
    pub start: Vec<f64>,
    /// Goal configuration.
    pub goal: Vec<f64>,
    /// Default 1.0 times the scene's [`length_scale`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub goal_radius: Option<f64>,
    /// Default 0.1 times the scene's [`length_scale`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub collision_resolution: Option<f64>,
    /// The planners' largest extension; default 2.0 times the scene's
    /// [`length_scale`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub step_size: Option<f64>,
}

/// The `robot` object.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase", deny_unknown_fields)]
pub enum RobotSpec {
    /// `{"kind": "point2d"}`
    Point2d {},
    /// `{"kind": "point3d"}`
    Point3d {},
    /// `{"kind": "rigid2d", "half_extents": [1.5, 0.5], "angle_weight": 1.0}`
    Rigid2d {
        /// Default [1.5, 0.5].
        #[serde(default, skip_serializing_if = "Option::is_none")]
        half_extents: Option<Vec<f64>>,
        /// Default 1.0.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        angle_weight: Option<f64>,
        /// The rectangle's centre in the robot's frame; default [0, 0].
        #[serde(default, skip_serializing_if = "Option::is_none")]
        offset: Option<Vec<f64>>,
    },
    /// `{"kind": "snake2d", "link_length": 2.0, ...}`
    Snake2d {
        /// Default 2.0.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        link_length: Option<f64>,
        /// Default 0.4.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        link_width: Option<f64>,
        /// Default pi/4.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        joint_limit: Option<f64>,
        /// Default 1.0.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        angle_weight: Option<f64>,
    },
}

/// The `bounds` object.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BoundsSpec {
    /// Lower corner.
    pub min: Vec<f64>,
    /// Upper corner.
    pub max: Vec<f64>,
}

/// One obstacle: `{"box": {...}}`, `{"ball": {...}}` or (2D)
/// `{"polygon": {...}}`.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(rename_all = "lowercase", deny_unknown_fields)]
pub enum ObstacleSpec {
    /// A box.
    Box(BoxSpec),
    /// A ball.
    Ball(BallSpec),
    /// A convex polygon (2D only).
    Polygon(PolygonSpec),
}

/// A convex polygon obstacle.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PolygonSpec {
    /// Corners `[x, y]`, counter-clockwise, at least 3, strictly convex.
    pub vertices: Vec<Vec<f64>>,
}

/// A box obstacle.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BoxSpec {
    /// Centre.
    pub center: Vec<f64>,
    /// Half side lengths.
    pub half_extents: Vec<f64>,
    /// 2D only: rotation in radians (default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub angle: Option<f64>,
    /// 3D only: XYZ Euler angles in radians (default [0, 0, 0]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rotation: Option<Vec<f64>>,
}

/// A ball obstacle.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BallSpec {
    /// Centre.
    pub center: Vec<f64>,
    /// Radius.
    pub radius: f64,
}

impl SceneFile {
    /// Parses JSON; errors carry the JSON path where serde stopped.
    pub fn parse(text: &str) -> Result<SceneFile, FieldError> {
        let de = &mut serde_json::Deserializer::from_str(text);
        serde_path_to_error::deserialize(de).map_err(|e| {
            let path = e.path().to_string();
            let path = if path == "." { String::new() } else { path };
            FieldError::new(path, e.inner().to_string())
        })
    }

    /// Checks every value and converts to [`SceneParts`].
    pub fn to_parts(&self) -> Result<SceneParts, FieldError> {
        if self.version != SCENE_VERSION {
            return Err(FieldError::new(
                "version",
                format!(
                    "unsupported version {}, expected {SCENE_VERSION}",
                    self.version
                ),
            ));
        }
        let robot = self.robot.to_robot()?;
        let dims = robot.workspace_dims();
        let min = numbers("bounds.min", &self.bounds.min, dims)?;
        let max = numbers("bounds.max", &self.bounds.max, dims)?;
        let bounds = Bounds::new(&min, &max);
        let obstacles = self
            .obstacles
            .iter()
            .enumerate()
            .map(|(i, o)| o.to_obstacle(&format!("obstacles[{i}]"), dims))
            .collect::<Result<Vec<_>, _>>()?;
        let cdims = robot.dims();
        let start = Config::from_slice(&numbers("start", &self.start, cdims)?)
            .ok_or_else(|| FieldError::new("start", "empty"))?;
        let goal = Config::from_slice(&numbers("goal", &self.goal, cdims)?)
            .ok_or_else(|| FieldError::new("goal", "empty"))?;
        let default = SceneLengths::default_for(&bounds);
        let length =
            |path: &str, v: Option<f64>, default: f64| v.map_or(Ok(default), |v| positive(path, v));
        Ok(SceneParts {
            name: self.name.clone(),
            robot,
            bounds,
            obstacles,
            start,
            goal,
            goal_radius: length("goal_radius", self.goal_radius, default.goal_radius)?,
            collision_resolution: length(
                "collision_resolution",
                self.collision_resolution,
                default.collision_resolution,
            )?,
            step_size: length("step_size", self.step_size, default.step_size)?,
        })
    }

    /// The file form of a validated scene (every field written out).
    pub fn from_scene(scene: &Scene) -> SceneFile {
        let dims = scene.bounds.dims;
        SceneFile {
            version: SCENE_VERSION,
            name: scene.name.clone(),
            robot: RobotSpec::from_robot(&scene.robot),
            bounds: BoundsSpec {
                min: scene.bounds.min[..dims].to_vec(),
                max: scene.bounds.max[..dims].to_vec(),
            },
            obstacles: scene
                .obstacles
                .iter()
                .map(ObstacleSpec::from_obstacle)
                .collect(),
            start: scene.start.to_vec(),
            goal: scene.goal.to_vec(),
            goal_radius: Some(scene.goal_radius),
            collision_resolution: Some(scene.collision_resolution),
            // Written only where it is not the default for the scene's size,
            // so the protocol's scene files (and their sets' checksums) stay
            // as they were.
            step_size: {
                let default = SceneLengths::default_for(&scene.bounds).step_size;
                ((scene.step_size - default).abs() > 1e-12 * default).then_some(scene.step_size)
            },
        }
    }
}

impl RobotSpec {
    /// The robot this spec describes, checked; errors name the `robot.` field.
    pub fn to_robot(&self) -> Result<Robot, FieldError> {
        Ok(match self {
            RobotSpec::Point2d {} => Robot::Point2d,
            RobotSpec::Point3d {} => Robot::Point3d,
            RobotSpec::Rigid2d {
                half_extents,
                angle_weight,
                offset,
            } => {
                let d = Rigid2d::default();
                let half = match half_extents {
                    Some(h) => {
                        let v = numbers("robot.half_extents", h, 2)?;
                        for (i, x) in v.iter().enumerate() {
                            positive(&format!("robot.half_extents[{i}]"), *x)?;
                        }
                        [v[0], v[1]]
                    }
                    None => d.half_extents,
                };
                let offset = match offset {
                    Some(o) => {
                        let v = numbers("robot.offset", o, 2)?;
                        [v[0], v[1]]
                    }
                    None => d.offset,
                };
                Robot::Rigid2d(Rigid2d {
                    half_extents: half,
                    angle_weight: opt_positive(
                        "robot.angle_weight",
                        *angle_weight,
                        d.angle_weight,
                    )?,
                    offset,
                })
            }
            RobotSpec::Snake2d {
                link_length,
                link_width,
                joint_limit,
                angle_weight,
            } => {
                let d = Snake2d::default();
                let joint_limit = opt_positive("robot.joint_limit", *joint_limit, d.joint_limit)?;
                if joint_limit > std::f64::consts::PI {
                    return Err(FieldError::new(
                        "robot.joint_limit",
                        format!("must be <= pi, got {joint_limit}"),
                    ));
                }
                Robot::Snake2d(Snake2d {
                    link_length: opt_positive("robot.link_length", *link_length, d.link_length)?,
                    link_width: opt_positive("robot.link_width", *link_width, d.link_width)?,
                    joint_limit,
                    angle_weight: opt_positive(
                        "robot.angle_weight",
                        *angle_weight,
                        d.angle_weight,
                    )?,
                })
            }
        })
    }

    fn from_robot(robot: &Robot) -> RobotSpec {
        match *robot {
            Robot::Point2d => RobotSpec::Point2d {},
            Robot::Point3d => RobotSpec::Point3d {},
            Robot::Rigid2d(r) => RobotSpec::Rigid2d {
                half_extents: Some(r.half_extents.to_vec()),
                angle_weight: Some(r.angle_weight),
                offset: (r.offset != [0.0, 0.0]).then(|| r.offset.to_vec()),
            },
            Robot::Snake2d(s) => RobotSpec::Snake2d {
                link_length: Some(s.link_length),
                link_width: Some(s.link_width),
                joint_limit: Some(s.joint_limit),
                angle_weight: Some(s.angle_weight),
            },
        }
    }
}

impl ObstacleSpec {
    fn to_obstacle(&self, path: &str, dims: usize) -> Result<Obstacle, FieldError> {
        match self {
            ObstacleSpec::Box(b) => {
                let p = format!("{path}.box");
                let center = numbers(&format!("{p}.center"), &b.center, dims)?;
                let half = numbers(&format!("{p}.half_extents"), &b.half_extents, dims)?;
                for (i, h) in half.iter().enumerate() {
                    positive(&format!("{p}.half_extents[{i}]"), *h)?;
                }
                if dims == 2 {
                    if b.rotation.is_some() {
                        return Err(FieldError::new(
                            format!("{p}.rotation"),
                            "is for 3D boxes; a 2D box takes `angle`",
                        ));
                    }
                    let angle = match b.angle {
                        Some(a) => finite(&format!("{p}.angle"), a)?,
                        None => 0.0,
                    };
                    Ok(Obstacle::Box2d {
                        center: [center[0], center[1]],
                        half_extents: [half[0], half[1]],
                        angle,
                    })
                } else {
                    if b.angle.is_some() {
                        return Err(FieldError::new(
                            format!("{p}.angle"),
                            "is for 2D boxes; a 3D box takes `rotation`",
                        ));
                    }
                    let rotation = match &b.rotation {
                        Some(r) => {
                            let r = numbers(&format!("{p}.rotation"), r, 3)?;
                            [r[0], r[1], r[2]]
                        }
                        None => [0.0; 3],
                    };
                    Ok(Obstacle::Box3d {
                        center: [center[0], center[1], center[2]],
                        half_extents: [half[0], half[1], half[2]],
                        rotation,
                    })
                }
            }
            ObstacleSpec::Polygon(poly) => {
                let p = format!("{path}.polygon.vertices");
                if dims != 2 {
                    return Err(FieldError::new(
                        format!("{path}.polygon"),
                        "polygons are for 2D workspaces; a 3D scene takes boxes and balls",
                    ));
                }
                let vertices = poly
                    .vertices
                    .iter()
                    .enumerate()
                    .map(|(i, v)| numbers(&format!("{p}[{i}]"), v, 2).map(|v| [v[0], v[1]]))
                    .collect::<Result<Vec<_>, _>>()?;
                crate::geometry::polygon::check_convex(&vertices)
                    .map_err(|fault| FieldError::new(p, fault.to_string()))?;
                Ok(Obstacle::Polygon2d { vertices })
            }
            ObstacleSpec::Ball(b) => {
                let p = format!("{path}.ball");
                let center = numbers(&format!("{p}.center"), &b.center, dims)?;
                let radius = b.radius;
                positive(&format!("{p}.radius"), radius)?;
                Ok(if dims == 2 {
                    Obstacle::Ball2d {
                        center: [center[0], center[1]],
                        radius,
                    }
                } else {
                    Obstacle::Ball3d {
                        center: [center[0], center[1], center[2]],
                        radius,
                    }
                })
            }
        }
    }

    fn from_obstacle(o: &Obstacle) -> ObstacleSpec {
        match *o {
            Obstacle::Polygon2d { ref vertices } => ObstacleSpec::Polygon(PolygonSpec {
                vertices: vertices.iter().map(|v| v.to_vec()).collect(),
            }),
            Obstacle::Box2d {
                center,
                half_extents,
                angle,
            } => ObstacleSpec::Box(BoxSpec {
                center: center.to_vec(),
                half_extents: half_extents.to_vec(),
                angle: Some(angle),
                rotation: None,
            }),
            Obstacle::Box3d {
                center,
                half_extents,
                rotation,
            } => ObstacleSpec::Box(BoxSpec {
                center: center.to_vec(),
                half_extents: half_extents.to_vec(),
                angle: None,
                rotation: Some(rotation.to_vec()),
            }),
            Obstacle::Ball2d { center, radius } => ObstacleSpec::Ball(BallSpec {
                center: center.to_vec(),
                radius,
            }),
            Obstacle::Ball3d { center, radius } => ObstacleSpec::Ball(BallSpec {
                center: center.to_vec(),
                radius,
            }),
        }
    }
}

fn finite(path: &str, v: f64) -> Result<f64, FieldError> {
    if !v.is_finite() {
        Err(FieldError::new(
            path,
            format!("must be a finite number, got {v}"),
        ))
    } else if v.abs() > MAX_ABS_COORD {
        Err(FieldError::new(
            path,
            format!("must be within ±{MAX_ABS_COORD:e}, got {v}"),
        ))
    } else {
        Ok(v)
    }
}

fn positive(path: &str, v: f64) -> Result<f64, FieldError> {
    let v = finite(path, v)?;
    if v > 0.0 {
        Ok(v)
    } else {
        Err(FieldError::new(path, format!("must be > 0, got {v}")))
    }
}

fn opt_positive(path: &str, v: Option<f64>, default: f64) -> Result<f64, FieldError> {
    v.map_or(Ok(default), |v| positive(path, v))
}

fn numbers(path: &str, v: &[f64], want: usize) -> Result<Vec<f64>, FieldError> {
    if v.len() != want {
        return Err(FieldError::new(
            path,
            format!("must have {want} numbers, got {}", v.len()),
        ));
    }
    v.iter()
        .enumerate()
        .map(|(i, x)| finite(&format!("{path}[{i}]"), *x))
        .collect()
}

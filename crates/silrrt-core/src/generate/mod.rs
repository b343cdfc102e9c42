//! Problem generation (docs/protocol.md §2): random workspaces, start/goal scenarios
//! and obstacle point clouds, deterministic on every machine.
//!
//! # Layout on disk
//! ```text
//! DIR/manifest.json               what the set is (env, set, counts, seeds)
//! DIR/ws-0000/scene-00.json       one ordinary scene file per scenario
//! DIR/ws-0000/points.json         1000 surface + 1000 interior points
//! DIR/ws-0000/demos.json          RRT* demonstrations (written by `silrrt demos`)
//! ```
//! Every scene file can be given to `silrrt plan` as it is. Every shard writes
//! the same manifest, so shards copied together equal the unsharded set.

pub mod hard;
pub mod pointcloud;
pub mod set;

pub use pointcloud::PointCloud;
pub use set::{Manifest, ProblemSet, Shard};

use crate::config::Config;
use crate::geometry::{Bounds, Obstacle};
use crate::robot::{Rigid2d, Robot, Snake2d};
use crate::scene::{
    DEFAULT_COLLISION_RESOLUTION, DEFAULT_GOAL_RADIUS, FieldError, Scene, SceneParts,
};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Side length of every generated workspace: `[0, 32]` on each axis.
pub const WORKSPACE_SIZE: f64 = 32.0;
/// Start and goal positions are at least this far apart.
pub const MIN_START_GOAL_DISTANCE: f64 = 8.0;
/// Random obstacles added to each hard layout as clutter.
pub const HARD_CLUTTER: usize = 3;
/// Tries to put a scenario's end in its region before drawing it anywhere.
const REGION_DRAWS: usize = 20_000;
/// Points in each point cloud.
pub const CLOUD_POINTS: usize = 1000;
/// Give up drawing a valid configuration after this many tries.
const MAX_DRAWS: usize = 100_000;

/// An environment: a robot kind and its workspace dimension.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Env {
    /// `point2d`.
    #[serde(rename = "2d")]
    TwoD,
    /// `rigid2d`.
    #[serde(rename = "rigid")]
    Rigid,
    /// `point3d`.
    #[serde(rename = "3d")]
    ThreeD,
    /// `snake2d`.
    #[serde(rename = "snake")]
    Snake,
}

impl Env {
    /// Every environment.
    pub const ALL: [Env; 4] = [Env::TwoD, Env::Rigid, Env::ThreeD, Env::Snake];

    /// The robot, with the protocol's default parameters.
    pub fn robot(self) -> Robot {
        match self {
            Env::TwoD => Robot::Point2d,
            Env::Rigid => Robot::Rigid2d(Rigid2d::default()),
            Env::ThreeD => Robot::Point3d,
            Env::Snake => Robot::Snake2d(Snake2d::default()),
        }
    }

    /// The name in figure titles and captions.
    pub fn label(self) -> &'static str {
        match self {
            Env::TwoD => "2D point",
            Env::Rigid => "Rigid body",
            Env::ThreeD => "3D point",
            Env::Snake => "Snake",
        }
    }

    /// The name on the command line and in files.
    pub fn name(self) -> &'static str {
        match self {
            Env::TwoD => "2d",
            Env::Rigid => "rigid",
            Env::ThreeD => "3d",
            Env::Snake => "snake",
        }
    }

    /// The environment of a robot with default parameters.
    pub fn of_robot(robot: &Robot) -> Env {
        match robot {
            Robot::Point2d => Env::TwoD,
            Robot::Rigid2d(_) => Env::Rigid,
            Robot::Point3d => Env::ThreeD,
            Robot::Snake2d(_) => Env::Snake,
        }
    }
}

/// Which problem set (docs/protocol.md §2 table).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SetKind {
    /// 100 × 50, 10 obstacles, seed 1.
    Train,
    /// 100 × 10, 10 obstacles, seed 2.
    Test,
    /// 100 × 10, 15 obstacles, seed 3.
    TestComplex,
    /// 100 × 10, 10 obstacles, seed 4 (ours, not in docs/protocol.md §2): the test
    /// set's shape from another seed, for tuning planner settings without
    /// looking at the test set.
    Validation,
    /// 1000 × 5, 10 obstacles, seed 5 (ours, not in docs/protocol.md §2): the train
    /// set's 5000 demonstrations spread over ten times as many obstacle
    /// layouts, to test whether layout variety limits the sampler on unseen
    /// workspaces. Measured on the validation sets, it did not
    /// (`docs/experiments/learned-sampler.md`); the shipped models use `Train`.
    TrainWide,
    /// 100 × 50 hard layouts (walls with narrow gaps, bug traps, mazes,
    /// pockets; [`hard`]) with 3 random obstacles as clutter, seed 6 (ours).
    TrainHard,
    /// The same shape, 100 × 10, seed 7 (ours): for tuning.
    ValidationHard,
    /// The same shape, 100 × 10, seed 8 (ours): measured once per configuration.
    TestHard,
}

/// The size and seed of a set.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct SetSpec {
    /// Number of workspaces.
    pub workspaces: usize,
    /// Scenarios (start/goal pairs) per workspace.
    pub scenarios: usize,
    /// Obstacles per workspace.
    pub obstacles: usize,
    /// The base seed.
    pub base_seed: u64,
}

impl SetKind {
    /// The protocol's numbers for this set.
    pub fn spec(self) -> SetSpec {
        match self {
            SetKind::Train => SetSpec {
                workspaces: 100,
                scenarios: 50,
                obstacles: 10,
                base_seed: 1,
            },
            SetKind::Test => SetSpec {
                workspaces: 100,
                scenarios: 10,
                obstacles: 10,
                base_seed: 2,
            },
            SetKind::TestComplex => SetSpec {
                workspaces: 100,
                scenarios: 10,
                obstacles: 15,
                base_seed: 3,
            },
            SetKind::Validation => SetSpec {
                workspaces: 100,
                scenarios: 10,
                obstacles: 10,
                base_seed: 4,
            },
            SetKind::TrainWide => SetSpec {
                workspaces: 1000,
                scenarios: 5,
                obstacles: 10,
                base_seed: 5,
            },
            SetKind::TrainHard => SetSpec {
                workspaces: 100,
                scenarios: 50,
                obstacles: HARD_CLUTTER,
                base_seed: 6,
            },
            SetKind::ValidationHard => SetSpec {
                workspaces: 100,
                scenarios: 10,
                obstacles: HARD_CLUTTER,
                base_seed: 7,
            },
            SetKind::TestHard => SetSpec {
                workspaces: 100,
                scenarios: 10,
                obstacles: HARD_CLUTTER,
                base_seed: 8,
            },
        }
    }

    /// Whether its workspaces are hard layouts ([`hard`]) rather than
    /// random clutter.
    pub fn is_hard(self) -> bool {
        matches!(
            self,
            SetKind::TrainHard | SetKind::ValidationHard | SetKind::TestHard
        )
    }

    /// The name on the command line and in files.
    pub fn name(self) -> &'static str {
        match self {
            SetKind::Train => "train",
            SetKind::Test => "test",
            SetKind::TestComplex => "test-complex",
            SetKind::Validation => "validation",
            SetKind::TrainWide => "train-wide",
            SetKind::TrainHard => "train-hard",
            SetKind::ValidationHard => "validation-hard",
            SetKind::TestHard => "test-hard",
        }
    }
}

impl crate::named::Named for Env {
    const ALL: &'static [Env] = &Env::ALL;
    fn name(self) -> &'static str {
        Env::name(self)
    }
}

impl crate::named::Named for SetKind {
    const ALL: &'static [SetKind] = &[
        SetKind::Train,
        SetKind::Test,
        SetKind::TestComplex,
        SetKind::Validation,
        SetKind::TrainWide,
        SetKind::TrainHard,
        SetKind::ValidationHard,
        SetKind::TestHard,
    ];
    fn name(self) -> &'static str {
        SetKind::name(self)
    }
}

/// What a random stream is used for; part of its seed.
#[derive(Clone, Copy, Debug)]
#[repr(u64)]
pub enum Purpose {
    /// Obstacles, then scenarios.
    Workspace = 0,
    /// Point clouds.
    Points = 1,
    /// Scenarios that replace ones RRT* could not solve.
    Replacement = 2,
    /// Seeds of the demonstration planner runs.
    DemoSeeds = 3,
}

/// The portable generator for one workspace and purpose: ChaCha8 keyed by
/// the base seed and the purpose, on the stream of the workspace index.
pub fn stream_rng(base_seed: u64, workspace: usize, purpose: Purpose) -> ChaCha8Rng {
    let mut key = [0u8; 32];
    key[..8].copy_from_slice(&base_seed.to_le_bytes());
    key[8..16].copy_from_slice(&(purpose as u64).to_le_bytes());
    key[16..24].copy_from_slice(b"silrrt-1");
    let mut rng = ChaCha8Rng::from_seed(key);
    rng.set_stream(workspace as u64);
    rng
}

/// Why generation failed.
#[derive(Debug, thiserror::Error)]
pub enum GenerateError {
    /// The workspace has too little free space to draw a configuration.
    #[error("workspace {workspace}: no valid {what} found in {MAX_DRAWS} draws")]
    NoFreeSpace {
        /// The workspace index.
        workspace: usize,
        /// "start" or "goal".
        what: &'static str,
    },
    /// A generated scene did not validate (a bug, reported rather than hidden).
    #[error("workspace {workspace}: generated scene is invalid: {error}")]
    Invalid {
        /// The workspace index.
        workspace: usize,
        /// The validation error.
        error: crate::scene::FieldError,
    },
}

/// One generated workspace: its scenarios as scenes, and its point clouds.
#[derive(Clone, Debug)]
pub struct Workspace {
    /// The workspace index in its set.
    pub index: usize,
    /// One scene per scenario, all with the same obstacles.
    pub scenes: Vec<Scene>,
    /// Surface and interior points.
    pub points: PointCloud,
}

/// The bounds of every generated workspace.
pub fn workspace_bounds(dims: usize) -> Bounds {
    Bounds::cube(dims, 0.0, WORKSPACE_SIZE)
}

/// Draws the obstacles of a workspace (docs/protocol.md §2).
pub fn draw_obstacles(dims: usize, count: usize, rng: &mut ChaCha8Rng) -> Vec<Obstacle> {
    let mut u = || rng.random::<f64>();
    (0..count)
        .map(|_| {
            let is_box = u() < 0.8;
            if dims == 2 {
                let center = [u() * WORKSPACE_SIZE, u() * WORKSPACE_SIZE];
                if is_box {
                    let half_extents = [1.0 + 3.0 * u(), 1.0 + 3.0 * u()];
                    Obstacle::Box2d {
                        center,
                        half_extents,
                        angle: u() * PI,
                    }
                } else {
                    Obstacle::Ball2d {
                        center,
                        radius: 1.0 + 2.0 * u(),
                    }
                }
            } else {
                let center = [
                    u() * WORKSPACE_SIZE,
                    u() * WORKSPACE_SIZE,
                    u() * WORKSPACE_SIZE,
                ];
                if is_box {
                    let half_extents = [1.0 + 3.0 * u(), 1.0 + 3.0 * u(), 1.0 + 3.0 * u()];
                    Obstacle::Box3d {
                        center,
                        half_extents,
                        rotation: [0.0, 0.0, u() * PI],
                    }
                } else {
                    Obstacle::Ball3d {
                        center,
                        radius: 1.0 + 2.0 * u(),
                    }
                }
            }
        })
        .collect()
}

/// Draws a valid configuration uniformly (rejection sampling), optionally at
/// least [`MIN_START_GOAL_DISTANCE`] from `away_from` in position.
pub fn draw_valid(
    scene_like: &Scene,
    away_from: Option<&Config>,
    rng: &mut ChaCha8Rng,
) -> Option<Config> {
    draw_valid_where(scene_like, None, away_from, MAX_DRAWS, rng)
}

/// [`draw_valid`] with the position drawn in `region` when one is given
/// (no extra draws from `rng` without one), giving up after `tries`.
fn draw_valid_where(
    scene_like: &Scene,
    region: Option<&hard::Region>,
    away_from: Option<&Config>,
    tries: usize,
    rng: &mut ChaCha8Rng,
) -> Option<Config> {
    let robot = scene_like.robot;
    let mut checker = scene_like.checker();
    for _ in 0..tries {
        let mut q = robot.sample_uniform(&scene_like.bounds, rng);
        if let Some(r) = region {
            for k in 0..robot.workspace_dims() {
                q[k] = r.min[k] + (r.max[k] - r.min[k]) * rng.random::<f64>();
            }
        }
        if let Some(a) = away_from {
            let (pa, pq) = (robot.position(a), robot.position(&q));
            let d2: f64 = pa.iter().zip(pq).map(|(x, y)| (x - y) * (x - y)).sum();
            if d2 < MIN_START_GOAL_DISTANCE * MIN_START_GOAL_DISTANCE {
                continue;
            }
        }
        if checker.config_valid(&q) {
            return Some(q);
        }
    }
    None
}

/// The obstacles of workspace `index`, and for a hard set the regions its
/// scenarios join; drawn from the workspace's stream, which continues with
/// the scenarios.
fn draw_layout(
    env: Env,
    set: SetKind,
    spec: &SetSpec,
    index: usize,
    rng: &mut ChaCha8Rng,
) -> (Vec<Obstacle>, Option<[hard::Region; 2]>) {
    let robot = env.robot();
    let dims = robot.workspace_dims();
    if set.is_hard() {
        let layout = hard::hard_layout(&robot, index, rng, |rng| {
            draw_obstacles(dims, spec.obstacles, rng)
        });
        (layout.obstacles, Some(layout.regions))
    } else {
        (draw_obstacles(dims, spec.obstacles, rng), None)
    }
}

/// The regions a hard set's workspace joins (`None` for other sets): what
/// `silrrt demos` draws replacement scenarios between.
pub fn scenario_regions(
    env: Env,
    set: SetKind,
    spec: &SetSpec,
    index: usize,
) -> Option<[hard::Region; 2]> {
    let mut rng = stream_rng(spec.base_seed, index, Purpose::Workspace);
    draw_layout(env, set, spec, index, &mut rng).1
}

/// Draws a start and a goal for `base` (a scene of the workspace). With
/// the `regions` of a hard layout, one end goes in each (which is the start
/// is drawn), falling back to anywhere in the workspace for an end whose
/// region has no free configuration; without, no extra draws are made.
pub fn draw_scenario(
    base: &Scene,
    regions: Option<&[hard::Region; 2]>,
    workspace: usize,
    rng: &mut ChaCha8Rng,
) -> Result<(Config, Config), GenerateError> {
    let (a, b) = match regions {
        Some(r) if rng.random::<f64>() < 0.5 => (Some(&r[0]), Some(&r[1])),
        Some(r) => (Some(&r[1]), Some(&r[0])),
        None => (None, None),
    };
    let start = draw_end(base, a, None, rng).ok_or(GenerateError::NoFreeSpace {
        workspace,
        what: "start",
    })?;
    let goal = draw_end(base, b, Some(&start), rng).ok_or(GenerateError::NoFreeSpace {
        workspace,
        what: "goal",
    })?;
    Ok((start, goal))
}

/// One end of a scenario: in `region` when one is given and it has room,
/// else anywhere.
fn draw_end(
    base: &Scene,
    region: Option<&hard::Region>,
    away_from: Option<&Config>,
    rng: &mut ChaCha8Rng,
) -> Option<Config> {
    match region {
        Some(r) => draw_valid_where(base, Some(r), away_from, REGION_DRAWS, rng)
            .or_else(|| draw_valid(base, away_from, rng)),
        None => draw_valid(base, away_from, rng),
    }
}

/// A scene with the workspace's obstacles and placeholder endpoints, used
/// only to draw valid configurations: a draft, whose endpoints are not
/// validated (it is never planned on).
fn base_scene(env: Env, obstacles: Vec<Obstacle>) -> Result<Scene, FieldError> {
    let robot = env.robot();
    let dims = robot.workspace_dims();
    Scene::draft(SceneParts {
        name: String::new(),
        robot,
        bounds: workspace_bounds(dims),
        obstacles,
        start: Config::zeros(robot.dims()),
        goal: Config::zeros(robot.dims()),
        goal_radius: DEFAULT_GOAL_RADIUS,
        collision_resolution: DEFAULT_COLLISION_RESOLUTION,
        step_size: crate::scene::DEFAULT_STEP_SIZE,
    })
}

/// Generates workspace `index` of a set, with `scenarios` scenarios.
pub fn generate_workspace(
    env: Env,
    set: SetKind,
    spec: &SetSpec,
    index: usize,
) -> Result<Workspace, GenerateError> {
    let dims = env.robot().workspace_dims();
    let mut rng = stream_rng(spec.base_seed, index, Purpose::Workspace);
    let (obstacles, regions) = draw_layout(env, set, spec, index, &mut rng);
    let base = base_scene(env, obstacles.clone()).map_err(|error| GenerateError::Invalid {
        workspace: index,
        error,
    })?;
    let mut scenes = Vec::with_capacity(spec.scenarios);
    for j in 0..spec.scenarios {
        let (start, goal) = draw_scenario(&base, regions.as_ref(), index, &mut rng)?;
        let mut parts = base.parts();
        parts.name = format!("{}-{}-ws{index:04}-s{j:02}", env.name(), set.name());
        parts.start = start;
        parts.goal = goal;
        let scene = Scene::new(parts).map_err(|error| GenerateError::Invalid {
            workspace: index,
            error,
        })?;
        scenes.push(scene);
    }
    let mut prng = stream_rng(spec.base_seed, index, Purpose::Points);
    let points = PointCloud::sample(dims, &obstacles, CLOUD_POINTS, &mut prng);
    Ok(Workspace {
        index,
        scenes,
        points,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_validation_set_has_the_test_shape_and_other_workspaces() {
        let (test, val) = (SetKind::Test.spec(), SetKind::Validation.spec());
        assert_eq!(
            (val.workspaces, val.scenarios, val.obstacles),
            (test.workspaces, test.scenarios, test.obstacles)
        );
        let seeds: Vec<u64> = <SetKind as crate::named::Named>::ALL
            .iter()
            .map(|k| k.spec().base_seed)
            .collect();
        for (i, a) in seeds.iter().enumerate() {
            assert!(!seeds[i + 1..].contains(a), "base seeds must differ");
        }
        let a = generate_workspace(Env::TwoD, SetKind::Test, &test, 0).unwrap();
        let b = generate_workspace(Env::TwoD, SetKind::Validation, &val, 0).unwrap();
        assert_ne!(a.scenes[0].obstacles, b.scenes[0].obstacles);
        assert!(b.scenes[0].name.contains("validation"));
    }

    #[test]
    fn hard_workspaces_put_one_end_in_each_region() {
        for env in Env::ALL {
            let spec = SetKind::TestHard.spec();
            for index in 0..4 {
                let ws = generate_workspace(env, SetKind::TestHard, &spec, index).unwrap();
                let regions = scenario_regions(env, SetKind::TestHard, &spec, index).unwrap();
                assert!(ws.scenes[0].obstacles.len() > HARD_CLUTTER);
                let mut between = 0;
                for scene in &ws.scenes {
                    assert!(scene.name.contains("test-hard"), "{}", scene.name);
                    let (s, g) = (
                        scene.robot.position(&scene.start),
                        scene.robot.position(&scene.goal),
                    );
                    let joins = (regions[0].contains(s) && regions[1].contains(g))
                        || (regions[1].contains(s) && regions[0].contains(g));
                    between += joins as usize;
                }
                // Clutter can fill a region, so a few ends may fall back to
                // anywhere; most scenarios join the two regions.
                assert!(
                    between * 2 > ws.scenes.len(),
                    "{env:?} ws {index}: {between}"
                );
            }
        }
        assert!(scenario_regions(Env::TwoD, SetKind::Test, &SetKind::Test.spec(), 0).is_none());
    }

    #[test]
    fn the_wide_train_set_spreads_the_same_demonstration_count_over_more_layouts() {
        let (train, wide) = (SetKind::Train.spec(), SetKind::TrainWide.spec());
        assert_eq!(
            wide.workspaces * wide.scenarios,
            train.workspaces * train.scenarios
        );
        assert_eq!(wide.obstacles, train.obstacles);
        assert_eq!(wide.workspaces, 10 * train.workspaces);
        let ws = generate_workspace(Env::Rigid, SetKind::TrainWide, &wide, 999).unwrap();
        assert_eq!(ws.scenes.len(), wide.scenarios);
        assert!(ws.scenes[0].name.contains("train-wide"));
    }

    #[test]
    fn workspaces_follow_the_protocol() {
        for env in Env::ALL {
            let spec = SetSpec {
                workspaces: 2,
                scenarios: 5,
                obstacles: 10,
                base_seed: 2,
            };
            let ws = generate_workspace(env, SetKind::Test, &spec, 1).unwrap();
            assert_eq!(ws.scenes.len(), 5);
            for s in &ws.scenes {
                assert_eq!(s.obstacles.len(), 10);
                let (a, b) = (s.robot.position(&s.start), s.robot.position(&s.goal));
                let d: f64 = a
                    .iter()
                    .zip(b)
                    .map(|(x, y)| (x - y).powi(2))
                    .sum::<f64>()
                    .sqrt();
                assert!(d >= MIN_START_GOAL_DISTANCE);
                assert!(s.diagnose(&s.start).is_ok() && s.diagnose(&s.goal).is_ok());
            }
            assert_eq!(ws.points.surface_len(), CLOUD_POINTS);
            assert_eq!(ws.points.interior_len(), CLOUD_POINTS);
        }
    }

    #[test]
    fn planar_envs_share_obstacles() {
        let spec = SetKind::Test.spec();
        let a = generate_workspace(Env::TwoD, SetKind::Test, &spec, 3).unwrap();
        let b = generate_workspace(Env::Rigid, SetKind::Test, &spec, 3).unwrap();
        assert_eq!(a.scenes[0].obstacles, b.scenes[0].obstacles);
        let c = generate_workspace(Env::TwoD, SetKind::Test, &spec, 4).unwrap();
        assert_ne!(a.scenes[0].obstacles, c.scenes[0].obstacles);
    }
}

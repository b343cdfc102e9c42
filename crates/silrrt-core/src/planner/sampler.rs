//! Where planners get their samples: the [`Sampler`] trait, so that the
//! uniform sampler and a learned one plug into the same tree code, and the
//! [`Fallback`] that makes every draw that is not a learned one.

use super::events::{Gaussian, TreeSide};
use super::tree::Tree;
use crate::config::Config;
use crate::robot::{CollisionChecker, ProvenFree};
use crate::scene::Scene;
use rand::RngExt;

/// The random generator every plan uses: portable and seeded.
pub type PlanRng = rand_chacha::ChaCha8Rng;

/// What a sampler is asked for at one draw.
#[derive(Clone, Copy, Debug)]
pub struct SampleRequest<'a> {
    /// The problem.
    pub scene: &'a Scene,
    /// The tree that will be extended.
    pub side: TreeSide,
    /// What that tree grows towards: the goal for the forward tree, the start
    /// for the backward tree.
    pub target: &'a Config,
    /// The last nodes of the branch from that tree's root to its newest node,
    /// root side first (the root alone at first).
    pub branch: &'a [Config],
    /// How a draw that is not a learned one is made (the plan's
    /// [`PlanSettings::fallback`](super::PlanSettings::fallback)).
    pub fallback: Fallback,
    /// The plan's largest extension ([`PlanSettings::step_size`](super::PlanSettings::step_size)):
    /// how far the first step towards the draw will go.
    pub step_size: f64,
    /// The tree itself, for a sampler that tests where an extension towards
    /// its draw would go: the extension starts from the node nearest the
    /// draw (`None`: from the newest node, the last of `branch`).
    pub tree: Option<&'a Tree>,
}

/// One draw.
#[derive(Clone, Copy, Debug)]
pub struct Sample {
    /// The sampled configuration (it may be invalid).
    pub config: Config,
    /// The Gaussian it came from, when the sampler is a learned one.
    pub gaussian: Option<Gaussian>,
    /// Configurations the sampler tested for collision to make this draw
    /// (a bridge test's); the plan counts them among its collision checks.
    pub checks: u64,
    /// What those tests found free, which the plan's checker then answers
    /// without testing again.
    pub proven: ProvenFree,
}

impl Sample {
    /// A draw that tested nothing for collision.
    pub fn unchecked(config: Config, gaussian: Option<Gaussian>) -> Sample {
        Sample {
            config,
            gaussian,
            checks: 0,
            proven: ProvenFree::default(),
        }
    }
}

/// A source of samples for a planner.
pub trait Sampler {
    /// Called once when a plan starts (a learned sampler encodes the
    /// obstacles here). Counted in the plan's time.
    fn begin(&mut self, _scene: &Scene) {}

    /// Draws one sample.
    fn sample(&mut self, request: &SampleRequest<'_>, rng: &mut PlanRng) -> Sample;
}

/// The planners' own sampler: every draw is the plan's [`Fallback`],
/// uniform over the configuration space (positions in the bounds, heading
/// in `[-pi, pi)`, joints within limits) unless the plan asks for bridge
/// tests.
#[derive(Clone, Copy, Debug, Default)]
pub struct UniformSampler;

impl Sampler for UniformSampler {
    fn sample(&mut self, request: &SampleRequest<'_>, rng: &mut PlanRng) -> Sample {
        request.fallback.sample(request.scene, rng)
    }
}

/// The default std of a bridge test's second configuration, in units of
/// the protocol's 32-wide workspace (scaled by the scene's
/// [`length_scale`](crate::scene::length_scale)): about a step, the width
/// of the gaps the hard sets cut (docs/experiments/hard-sets.md has the
/// sweep).
pub const DEFAULT_BRIDGE_SIGMA: f64 = 2.0;

/// How many tries a bridge test makes before it falls back to a uniform
/// configuration.
pub const BRIDGE_TRIES: u32 = 50;

/// How a draw that is not a learned one is made: every draw of BiRRT\*,
/// RRT\*, RRT and RRT-Connect, and SIL-RRT\*'s uniform mix.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case", tag = "kind")]
pub enum Fallback {
    /// Uniform over the configuration space (the paper's, and the default).
    #[default]
    Uniform,
    /// A bridge test (Hsu et al. 2003), which finds narrow passages: a
    /// uniform configuration in collision, a second one at a Gaussian
    /// offset of std `sigma` in position (the rest of the configuration
    /// kept), in collision too, and their midpoint when it is valid; after
    /// [`BRIDGE_TRIES`] tries, a uniform configuration.
    Bridge {
        /// The offset's std in units of the protocol's workspace: a scene
        /// `k` times larger uses `k` times this.
        sigma: f64,
    },
}

/// Why a fallback's settings were refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FallbackError {
    /// Not one of [`Fallback::NAMES`].
    #[error("expected one of uniform, bridge; got `{0}`")]
    Name(String),
    /// A bridge test's std that is not a positive number.
    #[error("the bridge test's sigma must be a positive number, got {0}")]
    Sigma(f64),
}

impl Fallback {
    /// The names the command line and the Python package take.
    pub const NAMES: [&'static str; 2] = ["uniform", "bridge"];

    /// The fallback called `name`, a bridge test with std `bridge_sigma`
    /// (ignored for `uniform`), checked.
    pub fn named(name: &str, bridge_sigma: f64) -> Result<Fallback, FallbackError> {
        match name {
            "uniform" => Ok(Fallback::Uniform),
            "bridge" if bridge_sigma.is_finite() && bridge_sigma > 0.0 => Ok(Fallback::Bridge {
                sigma: bridge_sigma,
            }),
            "bridge" => Err(FallbackError::Sigma(bridge_sigma)),
            other => Err(FallbackError::Name(other.to_string())),
        }
    }

    /// One draw on `scene`, with the configurations it tested counted in
    /// [`Sample::checks`].
    pub fn sample(self, scene: &Scene, rng: &mut PlanRng) -> Sample {
        match self {
            Fallback::Uniform => {
                Sample::unchecked(scene.robot.sample_uniform(&scene.bounds, rng), None)
            }
            Fallback::Bridge { sigma } => bridge_test(
                scene,
                sigma * crate::scene::length_scale(&scene.bounds),
                rng,
            ),
        }
    }
}

fn bridge_test(scene: &Scene, sigma: f64, rng: &mut PlanRng) -> Sample {
    let mut checker = scene.checker();
    let middle = (0..BRIDGE_TRIES).find_map(|_| bridge_try(scene, &mut checker, sigma, rng));
    let mut sample = match middle {
        Some(config) => Sample::unchecked(config, None),
        // Every try failed: the last resort is the uniform fallback's draw.
        None => Fallback::Uniform.sample(scene, rng),
    };
    sample.checks = checker.checks();
    sample
}

/// One try of a bridge test: the midpoint of two colliding configurations
/// when it is valid.
fn bridge_try(
    scene: &Scene,
    checker: &mut CollisionChecker<'_>,
    sigma: f64,
    rng: &mut PlanRng,
) -> Option<Config> {
    let robot = &scene.robot;
    let a = robot.sample_uniform(&scene.bounds, rng);
    if checker.config_valid(&a) {
        return None;
    }
    let mut b = a;
    for i in 0..robot.workspace_dims() {
        b[i] += sigma * standard_normal(rng);
    }
    if checker.config_valid(&b) {
        return None;
    }
    let mut middle = a;
    for i in 0..robot.workspace_dims() {
        middle[i] = 0.5 * (a[i] + b[i]);
    }
    checker.config_valid(&middle).then_some(middle)
}

/// A standard normal draw (Box–Muller), from the plan's portable generator.
pub fn standard_normal(rng: &mut PlanRng) -> f64 {
    let u1: f64 = 1.0 - rng.random::<f64>();
    let u2: f64 = rng.random::<f64>();
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planner::bidir::BiRrtStar;
    use crate::planner::{PlanSettings, Planner};
    use rand::SeedableRng;

    /// A point robot in a 32-wide square with a wall at x = 16 (1 thick)
    /// from y = 8 to 24, with a gap of 1 at y in [15.5, 16.5]; or no wall at
    /// all.
    fn scene(wall: bool) -> Scene {
        let obstacles = if wall {
            r#"{"box": {"center": [16, 11.75], "half_extents": [0.5, 3.75]}},
               {"box": {"center": [16, 20.25], "half_extents": [0.5, 3.75]}}"#
        } else {
            ""
        };
        let json = format!(
            r#"{{"version": 1, "name": "t", "robot": {{"kind": "point2d"}},
            "bounds": {{"min": [0, 0], "max": [32, 32]}},
            "obstacles": [{obstacles}],
            "start": [1, 1], "goal": [30, 30]}}"#
        );
        Scene::from_json("t.json", &json).unwrap()
    }

    #[test]
    fn fallbacks_are_named_and_checked() {
        assert_eq!(Fallback::named("uniform", f64::NAN), Ok(Fallback::Uniform));
        assert_eq!(
            Fallback::named("bridge", 3.0),
            Ok(Fallback::Bridge { sigma: 3.0 })
        );
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            let e = Fallback::named("bridge", bad).unwrap_err();
            assert!(matches!(e, FallbackError::Sigma(_)), "{e}");
        }
        assert!(Fallback::named("gaussian", 2.0).is_err());
    }

    #[test]
    fn bridge_draws_are_free_and_gather_at_the_wall() {
        let scene = scene(true);
        let mut rng = PlanRng::seed_from_u64(3);
        let mut checker = scene.checker();
        let mut kept = Vec::new();
        for _ in 0..200_000 {
            kept.extend(bridge_try(&scene, &mut checker, 2.0, &mut rng));
        }
        // Both ends collide and the midpoint is free: with one thin wall 8
        // away from the border (4 sigma) that is only when the two ends are
        // in the wall on both sides of the gap, so every midpoint is in the
        // gap, the one narrow passage, which a uniform draw hits once in a
        // thousand.
        assert!(kept.len() >= 5, "{}", kept.len());
        for q in &kept {
            assert!(scene.checker().config_valid(q), "{q:?}");
            assert!(
                (q[0] - 16.0).abs() <= 0.5 && (q[1] - 16.0).abs() <= 0.5,
                "{q:?}"
            );
        }
        // A draw counts the configurations it tested; a uniform one none.
        let s = Fallback::Bridge { sigma: 2.0 }.sample(&scene, &mut rng);
        assert!(s.checks >= 1 && s.checks <= 3 * BRIDGE_TRIES as u64);
        assert_eq!(Fallback::Uniform.sample(&scene, &mut rng).checks, 0);
    }

    #[test]
    fn the_bridge_tests_are_counted_among_a_plans_collision_checks() {
        // Without obstacles every try's first configuration is free, so a
        // draw tests BRIDGE_TRIES configurations and falls back to uniform.
        let scene = scene(false);
        let mut rng = PlanRng::seed_from_u64(0);
        let s = Fallback::Bridge { sigma: 2.0 }.sample(&scene, &mut rng);
        assert_eq!(s.checks, BRIDGE_TRIES as u64);
        let settings = PlanSettings {
            fallback: Fallback::Bridge { sigma: 2.0 },
            max_samples: 20,
            ..PlanSettings::default()
        };
        let plan = BiRrtStar.plan(&scene, &mut UniformSampler, &settings);
        // The trees' own checks are a few per sample in open space.
        assert!(plan.samples >= 1);
        assert!(
            plan.collision_checks >= BRIDGE_TRIES as u64 * plan.samples as u64,
            "{} checks for {} samples",
            plan.collision_checks,
            plan.samples
        );
    }
}

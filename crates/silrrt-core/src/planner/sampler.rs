//! Where planners get their samples: the [`Sampler`] trait, so that the
//! uniform sampler and a learned one plug into the same tree code.

use super::events::{Gaussian, TreeSide};
use crate::config::Config;
use crate::scene::Scene;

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
}

/// One draw.
#[derive(Clone, Copy, Debug)]
pub struct Sample {
    /// The sampled configuration (it may be invalid).
    pub config: Config,
    /// The Gaussian it came from, when the sampler is a learned one.
    pub gaussian: Option<Gaussian>,
}

/// A source of samples for a planner.
pub trait Sampler {
    /// Called once when a plan starts (a learned sampler encodes the
    /// obstacles here). Counted in the plan's time.
    fn begin(&mut self, _scene: &Scene) {}

    /// Draws one sample.
    fn sample(&mut self, request: &SampleRequest<'_>, rng: &mut PlanRng) -> Sample;
}

/// Uniform sampling over the configuration space (positions in the bounds,
/// heading in `[-pi, pi)`, joints within limits).
#[derive(Clone, Copy, Debug, Default)]
pub struct UniformSampler;

impl Sampler for UniformSampler {
    fn sample(&mut self, request: &SampleRequest<'_>, rng: &mut PlanRng) -> Sample {
        let scene = request.scene;
        Sample {
            config: scene.robot.sample_uniform(&scene.bounds, rng),
            gaussian: None,
        }
    }
}

//! MPNetNR: MPNet's bidirectional neural planning with neural replanning,
//! without lazy state contraction or smoothing (the paper compares raw
//! paths).
//!
//! Two paths grow from the start and the goal; each step the network, given
//! the obstacle encoding, the growing end and the other end, proposes the
//! next state, which is kept when it is collision-free; the paths swap roles
//! after every step, and planning stops when a collision-checked straight
//! motion joins the new state to the other end, or at the step limit. If
//! the joined path has infeasible segments, each is replanned the same way
//! between its two ends, up to the replan limit. A plan reports network
//! calls in place of samples.

use super::features::Features;
use super::learned_sampler::scene_cloud;
use super::mpnet::Mpnet;
use burn::tensor::{Device, Tensor, TensorData};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use silrrt_core::config::Config;
use silrrt_core::planner::{PlanOutcome, path_cost};
use silrrt_core::robot::CollisionChecker;
use silrrt_core::scene::Scene;
use std::time::Instant;

/// MPNetNR's limits (MPNet's own code: 80 steps, 10 replans).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct MpnetSettings {
    /// Network steps per bidirectional planning call.
    pub step_limit: usize,
    /// Rounds of replanning the infeasible segments.
    pub replan_limit: usize,
    /// Seed of the dropout masks.
    pub seed: u64,
}

impl Default for MpnetSettings {
    fn default() -> Self {
        MpnetSettings {
            step_limit: 80,
            replan_limit: 10,
            seed: 0,
        }
    }
}

/// The planner's state for one plan.
struct Run<'a> {
    model: &'a Mpnet,
    device: Device,
    features: Features,
    z: Tensor<2>,
    rng: ChaCha8Rng,
    checker: CollisionChecker<'a>,
    calls: usize,
}

impl Run<'_> {
    /// One network call: the next state from `from` towards `to`.
    fn step(&mut self, from: &Config, to: &Config) -> Config {
        let cfg = &self.model.meta.config;
        let mut cur = Vec::with_capacity(cfg.token_dim);
        let mut goal = Vec::with_capacity(cfg.token_dim);
        self.features.push_token(from, &mut cur);
        self.features.push_token(to, &mut goal);
        let t = |v: Vec<f32>| {
            Tensor::<2>::from_data(TensorData::new(v, [1, cfg.token_dim]), &self.device)
        };
        let masks = self.model.net.dropout_masks(1, &mut self.rng, &self.device);
        let out = self
            .model
            .net
            .step_masked(self.z.clone(), t(cur), t(goal), Some(masks));
        self.calls += 1;
        let offset: Vec<f32> = out.into_data().try_to_vec().unwrap_or_default();
        if offset.len() != cfg.out_dim || offset.iter().any(|v| !v.is_finite()) {
            return *from;
        }
        self.features.apply_offset(from, &offset)
    }

    /// Bidirectional neural planning between `a` and `b`: the states from
    /// `a` to `b` (ends included), or `None` at the step limit.
    fn bidirectional(&mut self, a: Config, b: Config, steps: usize) -> Option<Vec<Config>> {
        if self.checker.motion_valid(&a, &b) {
            return Some(vec![a, b]);
        }
        let (mut pa, mut pb) = (vec![a], vec![b]);
        let mut forward = true;
        for _ in 0..steps {
            let (grow, other) = if forward {
                (&mut pa, &pb)
            } else {
                (&mut pb, &pa)
            };
            let (from, to) = (grow[grow.len() - 1], other[other.len() - 1]);
            let x = self.step(&from, &to);
            if self.checker.config_valid(&x) {
                grow.push(x);
                if self.checker.motion_valid(&x, &to) {
                    pb.reverse();
                    pa.extend(pb);
                    return Some(pa);
                }
            }
            forward = !forward;
        }
        None
    }

    fn feasible(&mut self, path: &[Config]) -> bool {
        path.windows(2)
            .all(|w| self.checker.motion_valid(&w[0], &w[1]))
    }
}

/// Plans with MPNetNR.
pub fn plan_mpnet_nr(
    scene: &Scene,
    model: &Mpnet,
    device: &Device,
    settings: &MpnetSettings,
) -> PlanOutcome {
    let started = Instant::now();
    let features = Features::new(scene.robot, scene.bounds);
    let cfg = &model.meta.config;
    let cloud = scene_cloud(scene);
    let mut flat = Vec::with_capacity(cfg.points * cfg.point_dim);
    for p in cloud.interior.chunks(cloud.dims.max(1)) {
        features.push_point(p, &mut flat);
    }
    flat.resize(cfg.points * cfg.point_dim, 0.0);
    let z = model.net.encode(Tensor::<2>::from_data(
        TensorData::new(flat, [1, cfg.points * cfg.point_dim]),
        device,
    ));
    let mut run = Run {
        model,
        device: device.clone(),
        features,
        z,
        rng: ChaCha8Rng::seed_from_u64(settings.seed),
        checker: scene.checker(),
        calls: 0,
    };
    let mut path = run.bidirectional(scene.start, scene.goal, settings.step_limit);
    let mut solved = false;
    if let Some(p) = path.as_mut() {
        solved = run.feasible(p);
        let mut round = 0;
        while !solved && round < settings.replan_limit {
            round += 1;
            let mut next = vec![p[0]];
            for w in p.windows(2) {
                if run.checker.motion_valid(&w[0], &w[1]) {
                    next.push(w[1]);
                } else if let Some(sub) = run.bidirectional(w[0], w[1], settings.step_limit) {
                    next.extend_from_slice(&sub[1..]);
                } else {
                    next.push(w[1]);
                }
            }
            *p = next;
            solved = run.feasible(p);
        }
    }
    let path = if solved {
        path.unwrap_or_default()
    } else {
        Vec::new()
    };
    let cost = solved.then(|| path_cost(&scene.robot, &path));
    let time_ms = started.elapsed().as_secs_f64() * 1e3;
    PlanOutcome {
        planner: "mpnet-nr".into(),
        solved,
        cost,
        nodes: path.len(),
        samples: run.calls,
        collision_checks: run.checker.checks(),
        time_ms,
        path,
        events: Vec::new(),
        progress: cost.map(|c| (time_ms, c)).into_iter().collect(),
    }
}

//! The learned planners plugged into the core's registry: the one dispatch
//! ([`plan_combination`], and [`plan`] for a preset) that the command line,
//! the benchmark, `evaluate`, WSIL's collection and the workbench plan
//! through. The combinations, presets, model roles and shipped folders are
//! the core's ([`silrrt_core::planner::registry`]), re-exported here; this
//! module adds what needs a network: loading the models, and running the
//! learned sampler and MPNetNR.

use crate::model::inference_cache::InferenceCache;
use crate::model::learned_sampler::{DrawOptions, LearnedNet, NetTiming, plan_learned};
use crate::model::mpnet::Mpnet;
use crate::model::mpnet_planner::{MpnetSettings, plan_mpnet_nr};
use crate::model::{ModelError, Models};
use burn::tensor::Device;
use silrrt_core::generate::Env;
use silrrt_core::planner::registry::plan_classic;
pub use silrrt_core::planner::registry::{
    Algorithm, Combination, CombinationError, MODELS_DIR, ModelRole, PlannerKind, SamplerKind,
    default_model_dir, model_folder,
};
pub use silrrt_core::planner::request::{PlanRequest, RequestError, ResolvedPlan};
use silrrt_core::planner::{PlanOutcome, PlanSettings};
use silrrt_core::robot::Robot;
use silrrt_core::scene::Scene;
use std::path::Path;

/// Why a plan could not run.
#[derive(Debug, thiserror::Error)]
pub enum PlanError {
    /// A learned planner was asked for without its model.
    #[error("{planner} needs a model ({role:?}), and none was loaded")]
    NoModel {
        /// The planner.
        planner: String,
        /// The model it needs.
        role: ModelRole,
    },
    /// A model did not load, or is for another robot.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// The request was refused: a combination that does not exist, or an
    /// option out of range.
    #[error(transparent)]
    Request(#[from] RequestError),
}

impl From<CombinationError> for PlanError {
    fn from(e: CombinationError) -> Self {
        PlanError::Request(e.into())
    }
}

impl From<silrrt_core::planner::draws::DrawError> for PlanError {
    fn from(e: silrrt_core::planner::draws::DrawError) -> Self {
        PlanError::Request(e.into())
    }
}

/// Loads a sampler model folder and checks that it fits the robot.
pub fn load_sampler(dir: &Path, device: &Device, robot: &Robot) -> Result<Models, ModelError> {
    let models = Models::load(dir, device)?;
    models.check_env(robot)?;
    Ok(models)
}

/// Warms a loaded sampler model up for planning ([`Learned::warm_up`] on
/// its own robot), through `cache` when plans will share one.
pub fn warm_up_sampler(models: &Models, device: &Device, cache: Option<&InferenceCache>) {
    let learned = Learned {
        inference_cache: cache,
        ..Learned::none(device).with_every_sampler(models)
    };
    learned.warm_up(models.meta.env.robot());
}

/// Loads an MPNet model folder and checks that it fits the robot.
pub fn load_mpnet(dir: &Path, device: &Device, robot: &Robot) -> Result<Mpnet, ModelError> {
    let m = Mpnet::load(dir, device)?;
    check_mpnet_env(&m, dir, robot)?;
    Ok(m)
}

/// Whether an MPNet model (from `dir`) is for the robot's environment; the
/// sampler's counterpart is [`Models::check_env`].
pub fn check_mpnet_env(m: &Mpnet, dir: &Path, robot: &Robot) -> Result<(), ModelError> {
    let scene = Env::of_robot(robot);
    if m.meta.env == scene {
        Ok(())
    } else {
        Err(ModelError::WrongEnv {
            path: dir.display().to_string(),
            model: m.meta.env.name(),
            scene: scene.name(),
        })
    }
}

/// MPNetNR's limits (its seed is the plan's).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct MpnetLimits {
    /// Network steps per bidirectional planning call.
    pub step_limit: usize,
    /// Rounds of replanning infeasible segments.
    pub replan_limit: usize,
}

impl Default for MpnetLimits {
    fn default() -> Self {
        MpnetLimits::of_request(None, None)
    }
}

impl MpnetLimits {
    /// A request's limits, MPNetNR's own where it gives none.
    pub fn of_request(step_limit: Option<usize>, replan_limit: Option<usize>) -> MpnetLimits {
        let s = MpnetSettings::default();
        MpnetLimits {
            step_limit: step_limit.unwrap_or(s.step_limit),
            replan_limit: replan_limit.unwrap_or(s.replan_limit),
        }
    }
}

/// The models that learned planners plan with, and their options.
#[derive(Clone, Copy)]
pub struct Learned<'a> {
    /// The pretrained model (`sil-rrt-star`).
    pub pretrained: Option<&'a Models>,
    /// The paper-faithful model (`sil-rrt-star-paper`).
    pub paper: Option<&'a Models>,
    /// The WSIL-tuned model (`sil-rrt-star-wsil`).
    pub wsil: Option<&'a Models>,
    /// The MPNet model (`mpnet-nr`).
    pub mpnet: Option<&'a Mpnet>,
    /// The device they run on.
    pub device: &'a Device,
    /// The learned sampler's draws.
    pub draws: DrawOptions,
    /// MPNetNR's limits.
    pub mpnet_limits: MpnetLimits,
    /// Where plans on the same obstacles share the encoder's output, when
    /// the models above keep their weights while it lives.
    pub inference_cache: Option<&'a InferenceCache>,
}

impl<'a> Learned<'a> {
    /// No models, default options, on `device`.
    pub fn none(device: &'a Device) -> Learned<'a> {
        Learned {
            pretrained: None,
            paper: None,
            wsil: None,
            mpnet: None,
            device,
            draws: DrawOptions::default(),
            mpnet_limits: MpnetLimits::default(),
            inference_cache: None,
        }
    }

    /// No models yet, and the draws and MPNetNR limits of a resolved plan
    /// request, on `device`: what every front end starts from before it
    /// loads the request's model.
    pub fn for_plan(device: &'a Device, plan: &ResolvedPlan) -> Learned<'a> {
        Learned {
            draws: plan.draws,
            mpnet_limits: MpnetLimits::of_request(plan.step_limit, plan.replan_limit),
            ..Learned::none(device)
        }
    }

    /// The sampler model of a role, if loaded (`None` for MPNet's role).
    pub fn sampler(&self, role: ModelRole) -> Option<&'a Models> {
        match role {
            ModelRole::Pretrained => self.pretrained,
            ModelRole::Paper => self.paper,
            ModelRole::Wsil => self.wsil,
            ModelRole::Mpnet => None,
        }
    }

    /// Runs each loaded sampler model once on a small scene of `robot`
    /// ([`warm_up`](crate::model::learned_sampler::warm_up)), through the
    /// inference cache when there is one, so that the first plan costs what
    /// later ones do. Front ends call it once their models are loaded.
    pub fn warm_up(&self, robot: Robot) {
        for role in [ModelRole::Pretrained, ModelRole::Paper, ModelRole::Wsil] {
            if let Some(models) = self.sampler(role) {
                let net = LearnedNet {
                    net: &models.sampler,
                    context_nodes: models.meta.sampler.context_nodes,
                    device: self.device,
                };
                let cache = self.inference_cache.map(|c| (c, role as u8));
                crate::model::learned_sampler::warm_up(net, robot, cache);
            }
        }
    }

    /// Plans every sampler role with `models` (a `--model` folder given by
    /// hand stands for whichever learned planner was asked for).
    pub fn with_every_sampler(mut self, models: &'a Models) -> Learned<'a> {
        self.pretrained = Some(models);
        self.paper = Some(models);
        self.wsil = Some(models);
        self
    }
}

/// Plans on `scene` with the preset `kind`: [`plan_combination`] with its
/// combination.
pub fn plan(
    scene: &Scene,
    kind: PlannerKind,
    settings: &PlanSettings,
    learned: Option<&Learned>,
) -> Result<(PlanOutcome, NetTiming), PlanError> {
    plan_combination(scene, &kind.combination(), settings, learned)
}

/// Plans on `scene` with an algorithm and its sampler: the one dispatch over
/// every planner. Combinations with a model take it from `learned` (the
/// model of their role); the network timing is zero for the others. The
/// outcome is named by the combination.
pub fn plan_combination(
    scene: &Scene,
    combination: &Combination,
    settings: &PlanSettings,
    learned: Option<&Learned>,
) -> Result<(PlanOutcome, NetTiming), PlanError> {
    let Some(role) = combination.model else {
        return Ok((
            plan_classic(scene, combination, settings)?,
            NetTiming::default(),
        ));
    };
    let no_model = || PlanError::NoModel {
        planner: combination.name(),
        role,
    };
    let learned = learned.ok_or_else(no_model)?;
    let (mut out, timing) = match role {
        ModelRole::Mpnet => {
            let m = learned.mpnet.ok_or_else(no_model)?;
            let s = MpnetSettings {
                step_limit: learned.mpnet_limits.step_limit,
                replan_limit: learned.mpnet_limits.replan_limit,
                seed: settings.seed,
            };
            (
                plan_mpnet_nr(scene, m, learned.device, &s),
                NetTiming::default(),
            )
        }
        ModelRole::Pretrained | ModelRole::Paper | ModelRole::Wsil => {
            let models = learned.sampler(role).ok_or_else(no_model)?;
            let draws = learned.draws.checked()?;
            let planner = combination
                .algorithm
                .tree_planner(SamplerKind::Learned)
                .ok_or(CombinationError::MpnetSampler("learned"))?;
            let net = LearnedNet {
                net: &models.sampler,
                context_nodes: models.meta.sampler.context_nodes,
                device: learned.device,
            };
            plan_learned(
                scene,
                planner,
                net,
                draws,
                settings,
                learned.inference_cache.map(|c| (c, role as u8)),
            )
        }
    };
    // Several models plan the same algorithm under their own names.
    out.planner = combination.name();
    Ok((out, timing))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::time::Duration;

    fn open_scene() -> Scene {
        Scene::from_json(
            "open.json",
            r#"{"version": 1, "name": "open", "robot": {"kind": "point2d"},
                "bounds": {"min": [0, 0], "max": [10, 10]},
                "obstacles": [], "start": [1, 1], "goal": [9, 9]}"#,
        )
        .unwrap()
    }

    #[test]
    fn a_learned_planner_without_its_model_is_an_error_not_a_panic() {
        let scene = open_scene();
        let device = Device::flex();
        let learned = Learned::none(&device);
        for k in [
            PlannerKind::SilRrtStar,
            PlannerKind::SilRrtStarPaper,
            PlannerKind::SilRrtStarWsil,
            PlannerKind::MpnetNr,
        ] {
            let err = plan(&scene, k, &PlanSettings::default(), Some(&learned)).unwrap_err();
            assert!(err.to_string().contains(k.name()), "{err}");
            assert!(plan(&scene, k, &PlanSettings::default(), None).is_err());
        }
        let (out, _) = plan(
            &scene,
            PlannerKind::BirrtStar,
            &PlanSettings::default(),
            None,
        )
        .unwrap();
        assert!(out.solved);
    }

    #[test]
    fn draw_options_out_of_range_are_refused_by_their_key() {
        let scene = open_scene();
        let models = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/models/2d");
        let device = Device::flex();
        let m = load_sampler(&models, &device, &scene.robot).unwrap();
        let mut learned = Learned::none(&device).with_every_sampler(&m);
        learned.draws.uniform_mix = 1.5;
        let e = plan(
            &scene,
            PlannerKind::SilRrtStar,
            &PlanSettings::default(),
            Some(&learned),
        )
        .unwrap_err()
        .to_string();
        assert!(e.starts_with("--draw uniform-mix"), "{e}");
        learned.draws = DrawOptions::default();
        let c = Combination::from_name("rrt-connect+learned").unwrap();
        let (out, _) =
            plan_combination(&scene, &c, &PlanSettings::default(), Some(&learned)).unwrap();
        assert_eq!(out.planner, "sil-connect");
        assert!(out.solved);
    }

    #[test]
    fn sil_connect_is_rrt_connect_until_its_uniform_draws_are_spent() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
        let scene = Scene::load(root.join("scenes/2d-forest.json")).unwrap();
        let device = Device::flex();
        let m = load_sampler(&root.join("assets/models/2d"), &device, &scene.robot).unwrap();
        let learned = Learned::none(&device).with_every_sampler(&m);
        let run = |kind: PlannerKind, uniform_first: Option<usize>, seed: u64| {
            let settings = PlanSettings {
                max_samples: 5000,
                uniform_first,
                seed,
                ..PlanSettings::default()
            };
            plan(&scene, kind, &settings, Some(&learned)).unwrap()
        };
        let mut learned_runs = 0;
        for seed in 0..6 {
            let (uniform, _) = run(PlannerKind::RrtConnect, None, seed);
            assert!(uniform.solved);
            // With more uniform draws than RRT-Connect needs, it never runs
            // the network and plans exactly as RRT-Connect.
            let (same, timing) = run(PlannerKind::SilConnect, Some(uniform.samples + 1), seed);
            assert_eq!((&same.path, same.samples), (&uniform.path, uniform.samples));
            assert_eq!((timing.encode, timing.decodes), (Duration::ZERO, 0));
            // With fewer, the same trees go on with learned draws.
            let first = uniform.samples / 2;
            let (switched, timing) = run(PlannerKind::SilConnect, Some(first), seed);
            if first > 0 && switched.samples > first {
                learned_runs += 1;
                assert!(timing.encode > Duration::ZERO && timing.decodes > 0);
            }
        }
        assert!(learned_runs > 0);
    }
}

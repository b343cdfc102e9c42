//! The one list of planners silrrt runs, and the one dispatch that runs
//! them: the command line, the benchmark, `evaluate`, WSIL's collection and
//! the workbench all plan through [`plan`].
//!
//! It also holds what belongs to a planner's name: the model it needs and
//! where the shipped one lives ([`default_model_dir`]), the protocol's
//! sample cap ([`PlannerKind::protocol_cap`], `docs/protocol.md` §3), and
//! the check of the learned planners' options ([`check_uniform_mix`]).

use crate::model::inference_cache::InferenceCache;
use crate::model::learned_sampler::{DrawOptions, NetTiming, plan_sil_rrt_star};
use crate::model::mpnet::Mpnet;
use crate::model::mpnet_planner::{MpnetSettings, plan_mpnet_nr};
use crate::model::{ModelError, Models};
use burn::tensor::Device;
use serde::{Deserialize, Serialize};
use silrrt_core::generate::Env;
use silrrt_core::named::Named;
use silrrt_core::planner::{PlanOutcome, PlanSettings, Planner, bidir, plan_uniform, single};
use silrrt_core::robot::Robot;
use silrrt_core::scene::Scene;
use std::path::{Path, PathBuf};

/// Where the shipped models live, relative to the repository root.
pub const MODELS_DIR: &str = "assets/models";

/// Every planner, as named on the command line, in tables and in files.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PlannerKind {
    /// RRT with goal bias.
    Rrt,
    /// RRT\* with k-nearest rewiring.
    RrtStar,
    /// Bidirectional RRT\*.
    BirrtStar,
    /// RRT-Connect.
    RrtConnect,
    /// BiRRT\* with the learned sampler (the shipped model: the mixture
    /// head with local points, trained on the hard sets too).
    SilRrtStar,
    /// SIL-RRT\* with the paper-faithful model (one Gaussian, global-only
    /// decoder, trained on the train set alone), for the reproduction.
    SilRrtStarPaper,
    /// SIL-RRT\* with the WSIL-tuned model.
    SilRrtStarWsil,
    /// MPNet with neural replanning.
    MpnetNr,
}

/// The kind of model a learned planner runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ModelRole {
    /// The sampler and estimator trained on demonstrations (`assets/models/<env>`).
    Pretrained,
    /// The paper's network trained on the train set alone
    /// (`assets/models/<env>-paper`).
    Paper,
    /// The same, fine-tuned by WSIL (`assets/models/<env>-wsil`).
    Wsil,
    /// The MPNet baseline (`assets/models/<env>-mpnet`).
    Mpnet,
}

impl ModelRole {
    /// The suffix of the shipped folder's name after the environment.
    fn folder_suffix(self) -> &'static str {
        match self {
            ModelRole::Pretrained => "",
            ModelRole::Paper => "-paper",
            ModelRole::Wsil => "-wsil",
            ModelRole::Mpnet => "-mpnet",
        }
    }
}

/// The name of a role's model folder for an environment: `2d`,
/// `rigid-wsil`, `3d-mpnet`.
pub fn model_folder(env: Env, role: ModelRole) -> String {
    format!("{}{}", env.name(), role.folder_suffix())
}

/// The shipped model folder of a role for an environment:
/// `assets/models/2d`, `assets/models/rigid-wsil`, `assets/models/3d-mpnet`.
pub fn default_model_dir(env: Env, role: ModelRole) -> PathBuf {
    Path::new(MODELS_DIR).join(model_folder(env, role))
}

impl Named for PlannerKind {
    const ALL: &'static [PlannerKind] = &PlannerKind::ALL;

    fn name(self) -> &'static str {
        match self {
            PlannerKind::Rrt => "rrt",
            PlannerKind::RrtStar => "rrt-star",
            PlannerKind::BirrtStar => "birrt-star",
            PlannerKind::RrtConnect => "rrt-connect",
            PlannerKind::SilRrtStar => "sil-rrt-star",
            PlannerKind::SilRrtStarPaper => "sil-rrt-star-paper",
            PlannerKind::SilRrtStarWsil => "sil-rrt-star-wsil",
            PlannerKind::MpnetNr => "mpnet-nr",
        }
    }
}

impl PlannerKind {
    /// Every planner, classic ones first.
    pub const ALL: [PlannerKind; 8] = [
        PlannerKind::Rrt,
        PlannerKind::RrtStar,
        PlannerKind::BirrtStar,
        PlannerKind::RrtConnect,
        PlannerKind::SilRrtStar,
        PlannerKind::SilRrtStarPaper,
        PlannerKind::SilRrtStarWsil,
        PlannerKind::MpnetNr,
    ];

    /// The planners with uniform sampling, which need no model.
    pub const CLASSIC: [PlannerKind; 4] = [
        PlannerKind::Rrt,
        PlannerKind::RrtStar,
        PlannerKind::BirrtStar,
        PlannerKind::RrtConnect,
    ];

    /// The name on the command line and in tables.
    pub fn name(self) -> &'static str {
        Named::name(self)
    }

    /// The name in figure legends and column titles (`SIL-RRT* (WSIL)`).
    pub fn label(self) -> &'static str {
        match self {
            PlannerKind::Rrt => "RRT",
            PlannerKind::RrtStar => "RRT*",
            PlannerKind::BirrtStar => "BiRRT*",
            PlannerKind::RrtConnect => "RRT-Connect",
            PlannerKind::SilRrtStar => "SIL-RRT*",
            PlannerKind::SilRrtStarPaper => "SIL-RRT* (paper)",
            PlannerKind::SilRrtStarWsil => "SIL-RRT* (WSIL)",
            PlannerKind::MpnetNr => "MPNetNR",
        }
    }

    /// The planner of a name (`rrt-star`, `sil-rrt-star-wsil`, ...).
    pub fn from_name(name: &str) -> Option<PlannerKind> {
        <PlannerKind as Named>::from_name(name)
    }

    /// The core's planner, for the classic kinds.
    pub fn classic(self) -> Option<&'static dyn Planner> {
        match self {
            PlannerKind::Rrt => Some(&single::Rrt),
            PlannerKind::RrtStar => Some(&single::RrtStar),
            PlannerKind::BirrtStar => Some(&bidir::BiRrtStar),
            PlannerKind::RrtConnect => Some(&bidir::RrtConnect),
            _ => None,
        }
    }

    /// The model it needs, if any.
    pub fn model(self) -> Option<ModelRole> {
        match self {
            PlannerKind::SilRrtStar => Some(ModelRole::Pretrained),
            PlannerKind::SilRrtStarPaper => Some(ModelRole::Paper),
            PlannerKind::SilRrtStarWsil => Some(ModelRole::Wsil),
            PlannerKind::MpnetNr => Some(ModelRole::Mpnet),
            _ => None,
        }
    }

    /// The sample caps of `docs/protocol.md` §3: 200 in 2D and rigid; in 3D
    /// 400 for RRT\* and 200 for the others; 500 for every planner on the
    /// snake.
    pub fn protocol_cap(self, robot: &Robot) -> usize {
        match robot {
            Robot::Snake2d(_) => 500,
            Robot::Point3d if self == PlannerKind::RrtStar => 400,
            _ => 200,
        }
    }
}

/// Why a plan could not run.
#[derive(Debug, thiserror::Error)]
pub enum PlanError {
    /// A learned planner was asked for without its model.
    #[error("{planner} needs a model ({role:?}), and none was loaded")]
    NoModel {
        /// The planner.
        planner: &'static str,
        /// The model it needs.
        role: ModelRole,
    },
    /// A model did not load, or is for another robot.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// An option is out of range.
    #[error("{option} {problem}")]
    Option {
        /// The option, as the command line spells it.
        option: &'static str,
        /// What is wrong with its value.
        problem: String,
    },
}

/// Checks the probability of a uniform draw in SIL-RRT\* (`--uniform-mix`).
pub fn check_uniform_mix(mix: f64) -> Result<(), PlanError> {
    if (0.0..=1.0).contains(&mix) {
        Ok(())
    } else {
        Err(PlanError::Option {
            option: "--uniform-mix",
            problem: format!("must be in [0, 1], got {mix}"),
        })
    }
}

/// Checks SIL-RRT\*'s draw options: the uniform mix in [0, 1]
/// (`--uniform-mix`), a stall growth of at least 1 (`--stall-growth`), a
/// largest widening of at least 1 (`--max-widening`; infinity for none), at
/// least one try per learned draw (`--free-draw-tries`) and at least one
/// draw per decoded mixture (`--mixture-draws`).
pub fn check_draw_options(draws: &DrawOptions) -> Result<(), PlanError> {
    check_uniform_mix(draws.uniform_mix)?;
    let at_least_one = |option: &'static str, v: f64| {
        if v >= 1.0 {
            Ok(())
        } else {
            Err(PlanError::Option {
                option,
                problem: format!("must be at least 1, got {v}"),
            })
        }
    };
    at_least_one("--stall-growth", draws.stall_growth)?;
    at_least_one("--max-widening", draws.max_widening)?;
    at_least_one("--free-draw-tries", f64::from(draws.free_draw_tries))?;
    at_least_one("--mixture-draws", f64::from(draws.mixture_draws))
}

/// SIL-RRT\*'s draw options from a user's values, checked as
/// [`check_draw_options`] does: what the command line and the Python
/// package build from their flags and arguments.
pub fn draw_options(draws: DrawOptions) -> Result<DrawOptions, PlanError> {
    check_draw_options(&draws)?;
    Ok(draws)
}

/// Loads a sampler model folder and checks that it fits the robot.
pub fn load_sampler(dir: &Path, device: &Device, robot: &Robot) -> Result<Models, ModelError> {
    let models = Models::load(dir, device)?;
    models.check_env(robot)?;
    Ok(models)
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
        let s = MpnetSettings::default();
        MpnetLimits {
            step_limit: s.step_limit,
            replan_limit: s.replan_limit,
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
    /// SIL-RRT\*'s uniform mix and stall widening.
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

    /// The sampler model of a role, if loaded (`None` for MPNet's role).
    pub fn sampler(&self, role: ModelRole) -> Option<&'a Models> {
        match role {
            ModelRole::Pretrained => self.pretrained,
            ModelRole::Paper => self.paper,
            ModelRole::Wsil => self.wsil,
            ModelRole::Mpnet => None,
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

/// Plans on `scene` with `kind`: the one dispatch over every planner.
/// Learned planners take their model from `learned`; the network timing is
/// zero for the others.
pub fn plan(
    scene: &Scene,
    kind: PlannerKind,
    settings: &PlanSettings,
    learned: Option<&Learned>,
) -> Result<(PlanOutcome, NetTiming), PlanError> {
    if let Some(planner) = kind.classic() {
        return Ok((plan_uniform(scene, planner, settings), NetTiming::default()));
    }
    let no_model = |role| PlanError::NoModel {
        planner: kind.name(),
        role,
    };
    let role = kind.model().unwrap_or(ModelRole::Pretrained);
    let learned = learned.ok_or_else(|| no_model(role))?;
    match role {
        ModelRole::Mpnet => {
            let m = learned.mpnet.ok_or_else(|| no_model(role))?;
            let s = MpnetSettings {
                step_limit: learned.mpnet_limits.step_limit,
                replan_limit: learned.mpnet_limits.replan_limit,
                seed: settings.seed,
            };
            Ok((
                plan_mpnet_nr(scene, m, learned.device, &s),
                NetTiming::default(),
            ))
        }
        ModelRole::Pretrained | ModelRole::Paper | ModelRole::Wsil => {
            let models = learned.sampler(role).ok_or_else(|| no_model(role))?;
            check_draw_options(&learned.draws)?;
            let (mut out, timing) = plan_sil_rrt_star(
                scene,
                &models.sampler,
                models.meta.sampler.context_nodes,
                learned.device,
                learned.draws,
                settings,
                learned.inference_cache.map(|c| (c, role as u8)),
            );
            // The outcome is named by the planner asked for: the paper-faithful
            // and WSIL models plan the same algorithm under their own names.
            out.planner = kind.name().to_string();
            Ok((out, timing))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_are_unique() {
        for k in PlannerKind::ALL {
            assert_eq!(PlannerKind::from_name(k.name()), Some(k));
        }
        let mut names = <PlannerKind as Named>::names();
        names.sort();
        names.dedup();
        assert_eq!(names.len(), PlannerKind::ALL.len());
        assert_eq!(PlannerKind::from_name("birrt"), None);
    }

    #[test]
    fn serde_spells_kinds_as_the_command_line() {
        for k in PlannerKind::ALL {
            let json = serde_json::to_string(&k).unwrap();
            assert_eq!(json, format!("\"{}\"", k.name()));
        }
    }

    #[test]
    fn classic_kinds_need_no_model_and_learned_ones_do() {
        for k in PlannerKind::ALL {
            assert_eq!(k.classic().is_some(), PlannerKind::CLASSIC.contains(&k));
            assert_eq!(k.model().is_none(), k.classic().is_some());
        }
    }

    #[test]
    fn caps_follow_the_protocol() {
        let snake = Env::Snake.robot();
        assert_eq!(PlannerKind::RrtStar.protocol_cap(&Robot::Point3d), 400);
        assert_eq!(PlannerKind::BirrtStar.protocol_cap(&Robot::Point3d), 200);
        assert_eq!(PlannerKind::SilRrtStar.protocol_cap(&Robot::Point2d), 200);
        assert_eq!(PlannerKind::MpnetNr.protocol_cap(&snake), 500);
    }

    #[test]
    fn shipped_folders_are_named_by_env_and_role() {
        assert_eq!(
            default_model_dir(Env::Rigid, ModelRole::Wsil),
            Path::new("assets/models/rigid-wsil")
        );
        assert_eq!(
            default_model_dir(Env::TwoD, ModelRole::Pretrained),
            Path::new("assets/models/2d")
        );
        assert_eq!(
            default_model_dir(Env::Snake, ModelRole::Paper),
            Path::new("assets/models/snake-paper")
        );
    }

    #[test]
    fn a_learned_planner_without_its_model_is_an_error_not_a_panic() {
        let scene = Scene::from_json(
            "open.json",
            r#"{"version": 1, "name": "open", "robot": {"kind": "point2d"},
                "bounds": {"min": [0, 0], "max": [10, 10]},
                "obstacles": [], "start": [1, 1], "goal": [9, 9]}"#,
        )
        .unwrap();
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
    fn draw_options_out_of_range_are_refused_by_their_flag() {
        assert!(check_draw_options(&DrawOptions::default()).is_ok());
        let no_cap = DrawOptions {
            max_widening: f64::INFINITY,
            ..DrawOptions::default()
        };
        assert!(check_draw_options(&no_cap).is_ok());
        for (draws, flag) in [
            (DrawOptions::with_uniform_mix(-0.1), "--uniform-mix"),
            (
                DrawOptions {
                    stall_growth: 0.5,
                    ..DrawOptions::default()
                },
                "--stall-growth",
            ),
            (
                DrawOptions {
                    max_widening: f64::NAN,
                    ..DrawOptions::default()
                },
                "--max-widening",
            ),
            (
                DrawOptions {
                    free_draw_tries: 0,
                    ..DrawOptions::default()
                },
                "--free-draw-tries",
            ),
            (
                DrawOptions {
                    mixture_draws: 0,
                    ..DrawOptions::default()
                },
                "--mixture-draws",
            ),
        ] {
            let e = check_draw_options(&draws).unwrap_err().to_string();
            assert!(e.starts_with(flag), "{e}");
        }
    }

    #[test]
    fn uniform_mix_outside_the_unit_interval_is_refused() {
        assert!(check_uniform_mix(0.0).is_ok() && check_uniform_mix(1.0).is_ok());
        let e = check_uniform_mix(1.5).unwrap_err().to_string();
        assert!(e.contains("--uniform-mix") && e.contains("1.5"), "{e}");
        assert!(check_uniform_mix(f64::NAN).is_err());
    }
}

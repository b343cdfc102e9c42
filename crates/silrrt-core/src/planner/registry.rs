//! The one list of planners, as OMPL composes them: an [`Algorithm`] combined
//! with a [`SamplerKind`] (and, for a learned sampler or MPNet, a model) into
//! a [`Combination`]. The names users know (`sil-rrt-star`,
//! `sil-rrt-star-paper`, …) are [`PlannerKind`] presets of a combination.
//!
//! The core runs every combination without a network ([`plan_classic`]);
//! `silrrt-learn`'s registry plugs the learned sampler and MPNet in and
//! dispatches through the same combinations.

use super::sampler::Fallback;
use super::{PlanOutcome, PlanSettings, Planner, UniformSampler, bidir, single};
use crate::generate::Env;
use crate::named::Named;
use crate::robot::Robot;
use crate::scene::Scene;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Where the shipped models live, relative to the repository root.
pub const MODELS_DIR: &str = "assets/models";

/// A planning algorithm: how trees grow, whatever draws their samples.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Algorithm {
    /// RRT with goal bias.
    Rrt,
    /// RRT\* with k-nearest rewiring.
    RrtStar,
    /// Bidirectional RRT\*.
    BirrtStar,
    /// RRT-Connect.
    RrtConnect,
    /// MPNet with neural replanning: a network planner, not a tree one; it
    /// takes no sampler.
    MpnetNr,
}

impl Named for Algorithm {
    const ALL: &'static [Algorithm] = &[
        Algorithm::Rrt,
        Algorithm::RrtStar,
        Algorithm::BirrtStar,
        Algorithm::RrtConnect,
        Algorithm::MpnetNr,
    ];

    fn name(self) -> &'static str {
        match self {
            Algorithm::Rrt => "rrt",
            Algorithm::RrtStar => "rrt-star",
            Algorithm::BirrtStar => "birrt-star",
            Algorithm::RrtConnect => "rrt-connect",
            Algorithm::MpnetNr => "mpnet-nr",
        }
    }
}

impl Algorithm {
    /// Whether it grows two trees (the learned sampler draws for two).
    pub fn bidirectional(self) -> bool {
        matches!(self, Algorithm::BirrtStar | Algorithm::RrtConnect)
    }

    /// The core's tree planner for a sampler: BiRRT\* with a learned sampler
    /// is SIL-RRT\*, which extends by [`bidir::SIL_EXTEND_STEPS`] by default,
    /// and RRT-Connect with one is SIL-Connect. `None` for MPNetNR.
    pub fn tree_planner(self, sampler: SamplerKind) -> Option<&'static dyn Planner> {
        match (self, sampler) {
            (Algorithm::Rrt, _) => Some(&single::Rrt),
            (Algorithm::RrtStar, _) => Some(&single::RrtStar),
            (Algorithm::BirrtStar, SamplerKind::Learned) => Some(&bidir::SilRrtStar),
            (Algorithm::BirrtStar, _) => Some(&bidir::BiRrtStar),
            (Algorithm::RrtConnect, SamplerKind::Learned) => Some(&bidir::SilConnect),
            (Algorithm::RrtConnect, _) => Some(&bidir::RrtConnect),
            (Algorithm::MpnetNr, _) => None,
        }
    }
}

/// What draws a tree planner's samples.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SamplerKind {
    /// Uniform over the configuration space (the paper's baseline).
    #[default]
    Uniform,
    /// A bridge test for narrow passages ([`Fallback::Bridge`]).
    Bridge,
    /// The learned sampler: a network over the obstacles' point cloud, with
    /// a uniform share.
    Learned,
}

impl Named for SamplerKind {
    const ALL: &'static [SamplerKind] = &[
        SamplerKind::Uniform,
        SamplerKind::Bridge,
        SamplerKind::Learned,
    ];

    fn name(self) -> &'static str {
        match self {
            SamplerKind::Uniform => "uniform",
            SamplerKind::Bridge => "bridge",
            SamplerKind::Learned => "learned",
        }
    }
}

impl SamplerKind {
    /// How the planners make their draws that are not learned ones with
    /// this sampler: a bridge test of std `bridge_sigma` for `bridge`, else
    /// uniform draws (a learned sampler's uniform share included).
    pub fn fallback(self, bridge_sigma: f64) -> Fallback {
        match self {
            SamplerKind::Bridge => Fallback::Bridge {
                sigma: bridge_sigma,
            },
            SamplerKind::Uniform | SamplerKind::Learned => Fallback::Uniform,
        }
    }
}

/// Which shipped model a combination plans with.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ModelRole {
    /// The sampler trained on demonstrations (`assets/models/<env>`).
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

/// The planners users name: every algorithm with its usual sampler, and
/// SIL-RRT\* with each shipped model. Each is a preset of a
/// [`Combination`].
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
    /// BiRRT\* with the learned sampler and the shipped model.
    SilRrtStar,
    /// SIL-RRT\* with the paper-faithful model, for the reproduction.
    SilRrtStarPaper,
    /// SIL-RRT\* with the WSIL-tuned model.
    SilRrtStarWsil,
    /// MPNet with neural replanning.
    MpnetNr,
    /// [`bidir::SilConnect`]: uniform RRT-Connect for its first
    /// [`bidir::sil_connect_uniform_first`] draws, then SIL-RRT\* on the same
    /// trees with the shipped model: the learned planner to pick when time
    /// counts.
    SilConnect,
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
            PlannerKind::SilConnect => "sil-connect",
        }
    }
}

impl PlannerKind {
    /// Every preset, classic ones first.
    pub const ALL: [PlannerKind; 9] = [
        PlannerKind::Rrt,
        PlannerKind::RrtStar,
        PlannerKind::BirrtStar,
        PlannerKind::RrtConnect,
        PlannerKind::SilConnect,
        PlannerKind::SilRrtStar,
        PlannerKind::SilRrtStarPaper,
        PlannerKind::SilRrtStarWsil,
        PlannerKind::MpnetNr,
    ];

    /// The presets with uniform sampling, which need no model.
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
            PlannerKind::SilConnect => "SIL-Connect",
        }
    }

    /// The preset of a name (`rrt-star`, `sil-rrt-star-wsil`, ...).
    pub fn from_name(name: &str) -> Option<PlannerKind> {
        <PlannerKind as Named>::from_name(name)
    }

    /// What the preset combines.
    pub fn combination(self) -> Combination {
        let (algorithm, sampler, model) = match self {
            PlannerKind::Rrt => (Algorithm::Rrt, SamplerKind::Uniform, None),
            PlannerKind::RrtStar => (Algorithm::RrtStar, SamplerKind::Uniform, None),
            PlannerKind::BirrtStar => (Algorithm::BirrtStar, SamplerKind::Uniform, None),
            PlannerKind::RrtConnect => (Algorithm::RrtConnect, SamplerKind::Uniform, None),
            PlannerKind::SilRrtStar => (
                Algorithm::BirrtStar,
                SamplerKind::Learned,
                Some(ModelRole::Pretrained),
            ),
            PlannerKind::SilRrtStarPaper => (
                Algorithm::BirrtStar,
                SamplerKind::Learned,
                Some(ModelRole::Paper),
            ),
            PlannerKind::SilRrtStarWsil => (
                Algorithm::BirrtStar,
                SamplerKind::Learned,
                Some(ModelRole::Wsil),
            ),
            PlannerKind::MpnetNr => (
                Algorithm::MpnetNr,
                SamplerKind::Uniform,
                Some(ModelRole::Mpnet),
            ),
            PlannerKind::SilConnect => (
                Algorithm::RrtConnect,
                SamplerKind::Learned,
                Some(ModelRole::Pretrained),
            ),
        };
        Combination {
            algorithm,
            sampler,
            model,
        }
    }

    /// The core's planner, for the presets that need no model.
    pub fn classic(self) -> Option<&'static dyn Planner> {
        let c = self.combination();
        c.model
            .is_none()
            .then(|| c.algorithm.tree_planner(c.sampler))?
    }

    /// The model it needs, if any.
    pub fn model(self) -> Option<ModelRole> {
        self.combination().model
    }

    /// The sample caps of `docs/protocol.md` §3: 200 in 2D and rigid; in 3D
    /// 400 for RRT\* and 200 for the others; 500 for every planner on the
    /// snake.
    pub fn protocol_cap(self, robot: &Robot) -> usize {
        self.combination().protocol_cap(robot)
    }
}

/// An algorithm, the sampler that draws for it, and the shipped model it
/// plans with (a learned sampler's or MPNet's; a plan request may name
/// another folder). Parsed from and written as its name.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Combination {
    /// How the trees grow.
    pub algorithm: Algorithm,
    /// What draws their samples.
    pub sampler: SamplerKind,
    /// The shipped model it needs: `Some` exactly for a learned sampler and
    /// for MPNetNR.
    pub model: Option<ModelRole>,
}

/// Why a combination cannot plan.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum CombinationError {
    /// Neither a preset's name nor `ALGORITHM+SAMPLER`.
    #[error(
        "unknown planner `{0}`: expected a preset ({presets}) or ALGORITHM+SAMPLER with ALGORITHM one of {algorithms} and SAMPLER one of {samplers}",
        presets = PlannerKind::names().join(", "),
        algorithms = Algorithm::names().join(", "),
        samplers = SamplerKind::names().join(", ")
    )]
    Unknown(String),
    /// The learned sampler draws for two trees.
    #[error(
        "the learned sampler draws for two trees; {0} grows one (use birrt-star or rrt-connect)"
    )]
    OneTree(&'static str),
    /// MPNetNR draws no samples.
    #[error("mpnet-nr plans with its own network and takes no sampler (got {0})")]
    MpnetSampler(&'static str),
    /// A model was named for a combination that runs none.
    #[error("{0} runs no model")]
    NoModelNeeded(String),
    /// The combination needs a network, which the core does not run.
    #[error("{0} needs its model, which silrrt-learn's registry runs")]
    NeedsNetwork(String),
}

impl Combination {
    /// `algorithm` with `sampler`, the learned sampler with the shipped
    /// pretrained model; checked.
    pub fn new(
        algorithm: Algorithm,
        sampler: SamplerKind,
    ) -> Result<Combination, CombinationError> {
        let model = match (algorithm, sampler) {
            (Algorithm::MpnetNr, SamplerKind::Uniform) => Some(ModelRole::Mpnet),
            (Algorithm::MpnetNr, s) => return Err(CombinationError::MpnetSampler(s.name())),
            (a, SamplerKind::Learned) if !a.bidirectional() => {
                return Err(CombinationError::OneTree(a.name()));
            }
            (_, SamplerKind::Learned) => Some(ModelRole::Pretrained),
            _ => None,
        };
        Ok(Combination {
            algorithm,
            sampler,
            model,
        })
    }

    /// The preset it is, if any.
    pub fn preset(&self) -> Option<PlannerKind> {
        PlannerKind::ALL
            .into_iter()
            .find(|p| p.combination() == *self)
    }

    /// Its name in outcomes and tables: the preset's (`sil-rrt-star`), else
    /// `algorithm+sampler` (`birrt-star+bridge`).
    pub fn name(&self) -> String {
        match self.preset() {
            Some(p) => p.name().to_string(),
            None => format!("{}+{}", self.algorithm.name(), self.sampler.name()),
        }
    }

    /// Its name in figure legends and column titles: the preset's label
    /// (`SIL-RRT* (WSIL)`), else its name.
    pub fn label(&self) -> String {
        match self.preset() {
            Some(p) => p.label().to_string(),
            None => self.name(),
        }
    }

    /// The combination a name stands for: a preset's name, or
    /// `algorithm+sampler` (its parser, [`str::parse`], says why not).
    pub fn from_name(name: &str) -> Option<Combination> {
        name.parse().ok()
    }

    /// The sample cap of a plan that sets none: none at all under a time
    /// limit (the clock replaces the protocol's cap), else
    /// [`Combination::protocol_cap`].
    pub fn default_cap(&self, robot: &Robot, time_limit: Option<std::time::Duration>) -> usize {
        match time_limit {
            Some(_) => usize::MAX,
            None => self.protocol_cap(robot),
        }
    }

    /// The sample cap of `docs/protocol.md` §3 for its algorithm on `robot`.
    pub fn protocol_cap(&self, robot: &Robot) -> usize {
        match robot {
            Robot::Snake2d(_) => 500,
            Robot::Point3d if self.algorithm == Algorithm::RrtStar => 400,
            _ => 200,
        }
    }
}

impl std::str::FromStr for Combination {
    type Err = CombinationError;

    fn from_str(name: &str) -> Result<Combination, CombinationError> {
        if let Some(p) = PlannerKind::from_name(name) {
            return Ok(p.combination());
        }
        let unknown = || CombinationError::Unknown(name.to_string());
        let (a, s) = name.split_once('+').ok_or_else(unknown)?;
        let a = Algorithm::from_name(a).ok_or_else(unknown)?;
        let s = SamplerKind::from_name(s).ok_or_else(unknown)?;
        Combination::new(a, s)
    }
}

impl std::fmt::Display for Combination {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.name())
    }
}

/// Plans a combination that needs no network: a tree algorithm with uniform
/// or bridge-test draws. `settings.fallback` makes the draws; a
/// [`PlanRequest`](super::request::PlanRequest) sets it from the sampler.
/// The outcome is named by the combination.
pub fn plan_classic(
    scene: &Scene,
    combination: &Combination,
    settings: &PlanSettings,
) -> Result<PlanOutcome, CombinationError> {
    if combination.model.is_some() {
        return Err(CombinationError::NeedsNetwork(combination.name()));
    }
    let planner = combination
        .algorithm
        .tree_planner(combination.sampler)
        .ok_or_else(|| CombinationError::NeedsNetwork(combination.name()))?;
    let mut out = planner.plan(scene, &mut UniformSampler, settings);
    out.planner = combination.name();
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn preset_names_round_trip_and_are_unique() {
        for k in PlannerKind::ALL {
            assert_eq!(PlannerKind::from_name(k.name()), Some(k));
            assert_eq!(Combination::from_name(k.name()), Some(k.combination()));
            assert_eq!(k.combination().name(), k.name());
            let json = serde_json::to_string(&k).unwrap();
            assert_eq!(json, format!("\"{}\"", k.name()));
        }
        let mut names = <PlannerKind as Named>::names();
        names.sort();
        names.dedup();
        assert_eq!(names.len(), PlannerKind::ALL.len());
        assert_eq!(PlannerKind::from_name("birrt"), None);
    }

    #[test]
    fn classic_presets_need_no_model_and_learned_ones_do() {
        for k in PlannerKind::ALL {
            assert_eq!(k.classic().is_some(), PlannerKind::CLASSIC.contains(&k));
            assert_eq!(k.model().is_none(), k.classic().is_some());
        }
    }

    #[test]
    fn combinations_outside_the_presets_have_composite_names() {
        let c = Combination::from_name("rrt-connect+bridge").unwrap();
        assert_eq!(c.model, None);
        assert_eq!(c.preset(), None);
        assert_eq!(c.name(), "rrt-connect+bridge");
        assert_eq!(
            Combination::from_name("rrt-connect+learned")
                .unwrap()
                .preset(),
            Some(PlannerKind::SilConnect)
        );
        assert_eq!(
            Combination::from_name("birrt-star+learned")
                .unwrap()
                .preset(),
            Some(PlannerKind::SilRrtStar)
        );
        assert_eq!(
            Combination::from_name("birrt-star+uniform")
                .unwrap()
                .preset(),
            Some(PlannerKind::BirrtStar)
        );
        assert!(Combination::from_name("rrt+learned").is_none());
        assert!(Combination::from_name("mpnet-nr+bridge").is_none());
        assert!(Combination::from_name("birrt-star+magic").is_none());
        let e = Combination::new(Algorithm::RrtStar, SamplerKind::Learned).unwrap_err();
        assert!(e.to_string().contains("rrt-star grows one"), "{e}");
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
    fn the_core_plans_the_classic_combinations_and_refuses_the_learned_ones() {
        let scene = Scene::from_json(
            "open.json",
            r#"{"version": 1, "name": "open", "robot": {"kind": "point2d"},
                "bounds": {"min": [0, 0], "max": [10, 10]},
                "obstacles": [], "start": [1, 1], "goal": [9, 9]}"#,
        )
        .unwrap();
        let s = PlanSettings::default();
        for k in PlannerKind::CLASSIC {
            let out = plan_classic(&scene, &k.combination(), &s).unwrap();
            assert!(out.solved, "{}", k.name());
            assert_eq!(out.planner, k.name());
        }
        let e = plan_classic(&scene, &PlannerKind::SilRrtStar.combination(), &s).unwrap_err();
        assert!(
            e.to_string().contains("sil-rrt-star needs its model"),
            "{e}"
        );
    }
}

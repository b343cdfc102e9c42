//! One plan request: the planner (a preset, or an algorithm with a
//! sampler), the model folder, the draws, and the settings every planner
//! shares. The command line flattens it into its subcommands (with the
//! `clap` feature), the Python package and the workbench fill it by its
//! serde fields, and [`PlanRequest::resolve`] turns it into what a planner
//! runs with, checked, with errors that name the option.

use super::PlanSettings;
use super::draws::{DrawChoice, DrawError, DrawOptions};
use super::registry::{Combination, CombinationError, ModelRole, SamplerKind, default_model_dir};
use super::sampler::DEFAULT_BRIDGE_SIGMA;
use crate::generate::Env;
use crate::robot::Robot;
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// A plan request, as every front end builds it. Defaults: BiRRT\* with
/// uniform draws, seed 0, the protocol's cap and settings.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
#[cfg_attr(feature = "clap", derive(clap::Args))]
pub struct PlanRequest {
    /// The planner: a preset (rrt, rrt-star, birrt-star, rrt-connect,
    /// sil-connect, sil-rrt-star, sil-rrt-star-paper, sil-rrt-star-wsil,
    /// mpnet-nr) or ALGORITHM+SAMPLER (e.g. birrt-star+bridge).
    #[cfg_attr(feature = "clap", arg(long, default_value = "birrt-star"))]
    #[serde(with = "by_name")]
    pub planner: Combination,
    /// The sampler, in place of the planner's own: uniform, bridge (a
    /// bridge test for narrow passages) or learned.
    #[cfg_attr(feature = "clap", arg(long, value_parser = crate::named::parser::<SamplerKind>()))]
    pub sampler: Option<SamplerKind>,
    /// Model folder of a learned sampler or MPNet (default: the shipped one
    /// for the scene's robot and the planner's preset, under assets/models).
    #[cfg_attr(feature = "clap", arg(long))]
    pub model: Option<PathBuf>,
    /// The learned draws: a preset and changes to it.
    #[serde(flatten)]
    #[cfg_attr(feature = "clap", command(flatten))]
    pub draws: DrawChoice,
    /// The bridge sampler's std of the second configuration's offset, in
    /// workspace units.
    #[cfg_attr(feature = "clap", arg(long, default_value_t = DEFAULT_BRIDGE_SIGMA))]
    pub bridge_sigma: f64,
    /// Seed of the plan's random generator.
    #[cfg_attr(feature = "clap", arg(long, default_value_t = 0))]
    pub seed: u64,
    /// The sample cap (default: docs/protocol.md §3's cap for the robot and
    /// algorithm).
    #[cfg_attr(feature = "clap", arg(long))]
    pub max_samples: Option<usize>,
    /// A wall-clock limit in ms: the plan stops drawing after it, and has no
    /// sample cap unless --max-samples gives one.
    #[cfg_attr(feature = "clap", arg(long, value_name = "MS"))]
    pub time_limit_ms: Option<f64>,
    /// Keep refining until the cap (or the time limit) instead of stopping
    /// at the first solution (RRT\*, BiRRT\*, RRT-Connect).
    #[cfg_attr(feature = "clap", arg(long))]
    pub anytime: bool,
    /// Largest extension per step, in the metric d (default: the scene's
    /// `step_size`, 2.0 in the protocol's 32-wide workspaces and in
    /// proportion elsewhere).
    #[cfg_attr(feature = "clap", arg(long))]
    pub step_size: Option<f64>,
    /// Probability of drawing the goal (RRT and RRT\*).
    #[cfg_attr(feature = "clap", arg(long, default_value_t = PlanSettings::default().goal_bias))]
    pub goal_bias: f64,
    /// Steps a draw may extend a bidirectional tree towards it (default:
    /// 2 for BiRRT\* with learned draws, else 1).
    #[cfg_attr(feature = "clap", arg(long))]
    pub extend_steps: Option<usize>,
    /// Bidirectional planners: uniform draws before the sampler's first, so
    /// a learned sampler runs only on problems they do not solve soon
    /// (default: sil-connect's per robot, see docs/planners.md; 0 for the
    /// others).
    #[cfg_attr(feature = "clap", arg(long))]
    pub uniform_first: Option<usize>,
    /// Bidirectional planners: try the straight motion from the start to
    /// the goal first, as VAMP's RRTC does (off in the benchmark).
    #[cfg_attr(feature = "clap", arg(long))]
    pub straight_line_first: bool,
    /// MPNetNR: network steps per bidirectional planning call (default:
    /// MPNetNR's own).
    #[cfg_attr(feature = "clap", arg(long))]
    pub step_limit: Option<usize>,
    /// MPNetNR: rounds of replanning infeasible segments (default:
    /// MPNetNR's own).
    #[cfg_attr(feature = "clap", arg(long))]
    pub replan_limit: Option<usize>,
}

impl Default for PlanRequest {
    fn default() -> Self {
        let s = PlanSettings::default();
        PlanRequest {
            planner: super::registry::PlannerKind::BirrtStar.combination(),
            sampler: None,
            model: None,
            draws: DrawChoice::default(),
            bridge_sigma: DEFAULT_BRIDGE_SIGMA,
            seed: 0,
            max_samples: None,
            time_limit_ms: None,
            anytime: false,
            step_size: s.step_size,
            goal_bias: s.goal_bias,
            extend_steps: None,
            uniform_first: None,
            straight_line_first: false,
            step_limit: None,
            replan_limit: None,
        }
    }
}

/// A [`Combination`] as its name, in serde.
mod by_name {
    use super::Combination;
    use serde::{Deserialize, Deserializer, Serializer};

    pub fn serialize<S: Serializer>(c: &Combination, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(&c.name())
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Combination, D::Error> {
        let name = String::deserialize(d)?;
        name.parse().map_err(serde::de::Error::custom)
    }
}

/// Why a plan request was refused.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum RequestError {
    /// The planner and sampler do not combine.
    #[error(transparent)]
    Combination(#[from] CombinationError),
    /// A draw option is out of range.
    #[error(transparent)]
    Draws(#[from] DrawError),
    /// A field of a request read from JSON is unknown or malformed.
    #[error("{field}: {problem}")]
    Field {
        /// The field (or `request` for the whole).
        field: String,
        /// What is wrong.
        problem: String,
    },
    /// A setting is out of range.
    #[error("--{option}: {problem}")]
    Value {
        /// The option, as the command line spells it (the serde field with
        /// `_` for `-`).
        option: &'static str,
        /// What is wrong with its value.
        problem: String,
    },
}

/// A time limit in ms (`--time-limit-ms`) as a duration, checked: `None`
/// stays none, and anything but a positive number is refused by the
/// option's name. The benchmark's limit is checked by the same rule.
pub fn time_limit_of_ms(ms: Option<f64>) -> Result<Option<std::time::Duration>, RequestError> {
    match ms {
        None => Ok(None),
        Some(ms) if ms.is_finite() && ms > 0.0 => {
            Ok(Some(std::time::Duration::from_secs_f64(ms / 1e3)))
        }
        Some(ms) => Err(RequestError::Value {
            option: "time-limit-ms",
            problem: format!("must be a positive number, got {ms}"),
        }),
    }
}

/// A request resolved for one robot: what the registry plans with.
#[derive(Clone, Debug, PartialEq)]
pub struct ResolvedPlan {
    /// The planner and sampler.
    pub combination: Combination,
    /// The shared settings, with the cap and the non-learned draws filled in.
    pub settings: PlanSettings,
    /// The learned sampler's draws.
    pub draws: DrawOptions,
    /// The model folder, for combinations that run a model.
    pub model_dir: Option<PathBuf>,
    /// MPNetNR's limits, `None` for its own.
    pub step_limit: Option<usize>,
    /// See [`ResolvedPlan::step_limit`].
    pub replan_limit: Option<usize>,
}

impl PlanRequest {
    /// A request for a planner, everything else at its default.
    pub fn new(planner: Combination) -> PlanRequest {
        PlanRequest {
            planner,
            ..PlanRequest::default()
        }
    }

    /// The planner and sampler: `planner`, with `sampler` in place of its
    /// own when given (a learned sampler keeps the preset's model).
    pub fn combination(&self) -> Result<Combination, RequestError> {
        let Some(sampler) = self.sampler else {
            return Ok(self.planner);
        };
        if sampler == self.planner.sampler {
            return Ok(self.planner);
        }
        Ok(Combination::new(self.planner.algorithm, sampler)?)
    }

    /// The learned draws: the preset with its changes, checked.
    pub fn draw_options(&self) -> Result<DrawOptions, RequestError> {
        Ok(self.draws.options()?)
    }

    /// A request from JSON (the Python package's keyword arguments): every
    /// field may be left out, and a field the request does not have is
    /// refused by name with the list of those it has.
    pub fn from_json(value: serde_json::Value) -> Result<PlanRequest, RequestError> {
        let known = serde_json::to_value(PlanRequest::default()).unwrap_or_default();
        let known: Vec<&String> = known
            .as_object()
            .map(|o| o.keys().collect())
            .unwrap_or_default();
        if let Some(given) = value.as_object()
            && let Some(unknown) = given.keys().find(|k| !known.contains(k))
        {
            return Err(RequestError::Field {
                field: unknown.clone(),
                problem: format!(
                    "not a plan option; expected one of {}",
                    known
                        .iter()
                        .map(|k| k.as_str())
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            });
        }
        serde_json::from_value(value).map_err(|e| RequestError::Field {
            field: "request".into(),
            problem: e.to_string(),
        })
    }

    /// The model folder for `robot`: `model`, or the shipped one of `role`.
    pub fn model_dir(&self, robot: &Robot, role: ModelRole) -> PathBuf {
        self.model
            .clone()
            .unwrap_or_else(|| default_model_dir(Env::of_robot(robot), role))
    }

    /// Everything checked and filled in for a plan on `robot`.
    pub fn resolve(&self, robot: &Robot) -> Result<ResolvedPlan, RequestError> {
        let combination = self.combination()?;
        let bad = |option, problem| Err(RequestError::Value { option, problem });
        if let Some(step) = self.step_size
            && !(step.is_finite() && step > 0.0)
        {
            return bad(
                "step-size",
                format!("must be a positive number, got {step}"),
            );
        }
        if !(0.0..=1.0).contains(&self.goal_bias) {
            return bad(
                "goal-bias",
                format!("must be in [0, 1], got {}", self.goal_bias),
            );
        }
        for (option, v) in [
            ("extend-steps", self.extend_steps),
            ("max-samples", self.max_samples),
            ("step-limit", self.step_limit),
            ("replan-limit", self.replan_limit),
        ] {
            if v == Some(0) {
                return bad(option, "must be at least 1, got 0".into());
            }
        }
        if combination.sampler == SamplerKind::Bridge
            && !(self.bridge_sigma.is_finite() && self.bridge_sigma > 0.0)
        {
            return bad(
                "bridge-sigma",
                format!("must be a positive number, got {}", self.bridge_sigma),
            );
        }
        let time_limit = time_limit_of_ms(self.time_limit_ms)?;
        let fallback = combination.sampler.fallback(self.bridge_sigma);
        let draws = self.draw_options()?;
        if self.model.is_some() && combination.model.is_none() {
            return Err(CombinationError::NoModelNeeded(combination.name()).into());
        }
        let settings = PlanSettings {
            step_size: self.step_size,
            goal_bias: self.goal_bias,
            max_samples: self
                .max_samples
                .unwrap_or_else(|| combination.default_cap(robot, time_limit)),
            anytime: self.anytime,
            seed: self.seed,
            record_events: false,
            extend_steps: self.extend_steps,
            straight_line_first: self.straight_line_first,
            fallback,
            time_limit,
            uniform_first: self.uniform_first,
        };
        Ok(ResolvedPlan {
            combination,
            settings,
            draws,
            model_dir: combination.model.map(|role| self.model_dir(robot, role)),
            step_limit: self.step_limit,
            replan_limit: self.replan_limit,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planner::registry::{Algorithm, PlannerKind};

    #[test]
    fn a_time_limit_lifts_the_cap_unless_one_is_given() {
        let mut req = PlanRequest::new(PlannerKind::SilConnect.combination());
        req.time_limit_ms = Some(250.0);
        let r = req.resolve(&Robot::Point2d).unwrap();
        assert_eq!(r.settings.max_samples, usize::MAX);
        assert_eq!(
            r.settings.time_limit,
            Some(std::time::Duration::from_millis(250))
        );
        req.max_samples = Some(900);
        req.uniform_first = Some(7);
        let r = req.resolve(&Robot::Point2d).unwrap();
        assert_eq!(
            (r.settings.max_samples, r.settings.uniform_first),
            (900, Some(7))
        );
        let plain = PlanRequest::new(PlannerKind::SilConnect.combination());
        let r = plain.resolve(&Robot::Point2d).unwrap();
        assert_eq!((r.settings.max_samples, r.settings.time_limit), (200, None));
    }

    #[test]
    fn a_preset_resolves_to_the_protocols_settings() {
        let r = PlanRequest::new(PlannerKind::SilRrtStar.combination())
            .resolve(&Robot::Point3d)
            .unwrap();
        assert_eq!(r.settings.max_samples, 200);
        assert_eq!(r.settings.fallback, crate::planner::Fallback::Uniform);
        assert_eq!(r.draws, DrawOptions::default());
        assert_eq!(r.model_dir, Some(PathBuf::from("assets/models/3d")));
        let star = PlanRequest::new(PlannerKind::RrtStar.combination())
            .resolve(&Robot::Point3d)
            .unwrap();
        assert_eq!((star.settings.max_samples, star.model_dir), (400, None));
    }

    #[test]
    fn a_sampler_replaces_the_planners_own() {
        let mut req = PlanRequest::new(PlannerKind::RrtConnect.combination());
        req.sampler = Some(SamplerKind::Learned);
        let r = req.resolve(&Robot::Point2d).unwrap();
        assert_eq!(r.combination.name(), "sil-connect");
        req.sampler = Some(SamplerKind::Bridge);
        req.bridge_sigma = 3.0;
        let r = req.resolve(&Robot::Point2d).unwrap();
        assert_eq!(
            r.settings.fallback,
            crate::planner::Fallback::Bridge { sigma: 3.0 }
        );
        // A learned preset keeps its model when asked for learned draws.
        let mut paper = PlanRequest::new(PlannerKind::SilRrtStarPaper.combination());
        paper.sampler = Some(SamplerKind::Learned);
        assert_eq!(
            paper.combination().unwrap().preset(),
            Some(PlannerKind::SilRrtStarPaper)
        );
        let mut rrt = PlanRequest::new(PlannerKind::Rrt.combination());
        rrt.sampler = Some(SamplerKind::Learned);
        assert!(rrt.resolve(&Robot::Point2d).is_err());
    }

    #[test]
    fn bad_values_name_their_option() {
        let robot = Robot::Point2d;
        let check = |f: &dyn Fn(&mut PlanRequest), option: &str| {
            let mut req = PlanRequest::default();
            f(&mut req);
            let e = req.resolve(&robot).unwrap_err().to_string();
            assert!(e.starts_with(option), "{option}: {e}");
        };
        check(&|r| r.step_size = Some(-1.0), "--step-size");
        check(&|r| r.step_size = Some(f64::NAN), "--step-size");
        check(&|r| r.goal_bias = 2.0, "--goal-bias");
        check(&|r| r.extend_steps = Some(0), "--extend-steps");
        check(&|r| r.max_samples = Some(0), "--max-samples");
        check(&|r| r.time_limit_ms = Some(-5.0), "--time-limit-ms");
        check(&|r| r.time_limit_ms = Some(f64::NAN), "--time-limit-ms");
        check(
            &|r| {
                r.sampler = Some(SamplerKind::Bridge);
                r.bridge_sigma = 0.0
            },
            "--bridge-sigma",
        );
        check(
            &|r| r.draws.overrides = vec!["uniform-mix=2".parse().unwrap()],
            "--draw uniform-mix",
        );
        check(&|r| r.model = Some("m".into()), "birrt-star runs no model");
    }

    #[test]
    fn serde_reads_what_it_writes_and_refuses_unknown_fields() {
        let mut req = PlanRequest::new(
            Combination::new(Algorithm::RrtConnect, SamplerKind::Learned).unwrap(),
        );
        req.draws.preset = crate::planner::draws::DrawPreset::Paper;
        req.draws.overrides = vec!["mixture-draws=2".parse().unwrap()];
        req.seed = 7;
        let json = serde_json::to_value(&req).unwrap();
        assert_eq!(json["planner"], "sil-connect");
        assert_eq!(
            (&json["draws"], &json["draw"][0]),
            (&"paper".into(), &"mixture-draws=2".into())
        );
        assert_eq!(PlanRequest::from_json(json).unwrap(), req);
        let partial =
            PlanRequest::from_json(serde_json::json!({"planner": "sil-rrt-star", "seed": 3}))
                .unwrap();
        assert_eq!(partial.seed, 3);
        assert_eq!(partial.planner.preset(), Some(PlannerKind::SilRrtStar));
        let e = PlanRequest::from_json(serde_json::json!({"seeds": 3}))
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("seeds: not a plan option; expected one of "),
            "{e}"
        );
        assert!(e.contains(" planner, ") && e.contains(" seed, "), "{e}");
        let e = PlanRequest::from_json(serde_json::json!({"planner": "rrt+learned"})).unwrap_err();
        assert!(e.to_string().contains("rrt grows one"), "{e}");
        let e = PlanRequest::from_json(serde_json::json!({"planner": "birrt"})).unwrap_err();
        assert!(e.to_string().contains("unknown planner `birrt`"), "{e}");
        let e = PlanRequest::from_json(serde_json::json!({"seed": "x"})).unwrap_err();
        assert!(e.to_string().contains("invalid type"), "{e}");
    }
}

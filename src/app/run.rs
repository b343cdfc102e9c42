//! Watching a planner: the workbench plans once with the event log on, then
//! replays the log sample by sample (run, pause, step, reset), so both trees
//! grow on screen exactly as the search grew them.

use crate::config::Config;
use crate::generate::Env;
use crate::model::learned_sampler::{DEFAULT_UNIFORM_MIX, plan_sil_rrt_star};
use crate::model::mpnet::Mpnet;
use crate::model::mpnet_planner::{MpnetSettings, plan_mpnet_nr};
use crate::model::{BackendKind, ModelError, Models};
use crate::planner::events::SearchEvent;
use crate::planner::replay::SearchSnapshot;
use crate::planner::{PlanOutcome, PlanSettings, PlannerKind, plan_uniform};
use crate::scene::Scene;
use std::path::{Path, PathBuf};

/// The planners the workbench offers.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PlannerChoice {
    /// One of the uniform-sampling planners.
    Uniform(PlannerKind),
    /// BiRRT* with the learned sampler.
    SilRrtStar,
    /// MPNet with neural replanning.
    MpnetNr,
}

impl PlannerChoice {
    /// Every choice, in menu order.
    pub const ALL: [PlannerChoice; 6] = [
        PlannerChoice::Uniform(PlannerKind::Rrt),
        PlannerChoice::Uniform(PlannerKind::RrtStar),
        PlannerChoice::Uniform(PlannerKind::BirrtStar),
        PlannerChoice::Uniform(PlannerKind::RrtConnect),
        PlannerChoice::SilRrtStar,
        PlannerChoice::MpnetNr,
    ];

    /// The command-line name.
    pub fn name(self) -> &'static str {
        match self {
            PlannerChoice::Uniform(k) => k.planner().name(),
            PlannerChoice::SilRrtStar => "sil-rrt-star",
            PlannerChoice::MpnetNr => "mpnet-nr",
        }
    }

    /// The choice with this command-line name.
    pub fn from_name(name: &str) -> Option<PlannerChoice> {
        PlannerChoice::ALL.into_iter().find(|c| c.name() == name)
    }

    /// Whether it needs a model folder.
    pub fn needs_model(self) -> bool {
        !matches!(self, PlannerChoice::Uniform(_))
    }

    /// The shipped model folder for this planner and robot.
    pub fn default_model(self, env: Env) -> PathBuf {
        let root = PathBuf::from("assets/models");
        match self {
            PlannerChoice::MpnetNr => root.join(format!("{}-mpnet", env.name())),
            _ => root.join(env.name()),
        }
    }
}

/// The knobs of one plan, set in the panel.
#[derive(Clone, Debug, PartialEq)]
pub struct RunSettings {
    /// The planner.
    pub planner: PlannerChoice,
    /// Model folder (learned planners); `None` for the shipped one.
    pub model: Option<PathBuf>,
    /// Backend for the model.
    pub backend: BackendKind,
    /// Largest extension.
    pub step_size: f64,
    /// Sample cap.
    pub max_samples: usize,
    /// Seed.
    pub seed: u64,
    /// Probability of a uniform draw in SIL-RRT*.
    pub uniform_mix: f64,
    /// Keep refining until the cap.
    pub anytime: bool,
}

impl Default for RunSettings {
    fn default() -> Self {
        RunSettings {
            planner: PlannerChoice::Uniform(PlannerKind::BirrtStar),
            model: None,
            backend: BackendKind::Auto,
            step_size: PlanSettings::default().step_size,
            max_samples: 500,
            seed: 0,
            uniform_mix: DEFAULT_UNIFORM_MIX,
            anytime: false,
        }
    }
}

/// Models loaded once and kept while their folder stays the same.
#[derive(Default)]
pub struct ModelCache {
    sampler: Option<(PathBuf, BackendKind, Models)>,
    mpnet: Option<(PathBuf, BackendKind, Mpnet)>,
}

/// Why a plan could not start.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// The model did not load or does not fit the robot.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// The model is for another robot.
    #[error("{dir}: the model is for `{model}`, the scene's robot is `{scene}`")]
    WrongEnv {
        /// The model folder.
        dir: String,
        /// Its environment.
        model: &'static str,
        /// The scene's.
        scene: &'static str,
    },
}

/// Plans on `scene` with the event log on.
pub fn plan(
    scene: &Scene,
    settings: &RunSettings,
    cache: &mut ModelCache,
) -> Result<PlanOutcome, RunError> {
    let env = Env::of_robot(&scene.robot);
    let plan_settings = PlanSettings {
        step_size: settings.step_size,
        max_samples: settings.max_samples.max(1),
        anytime: settings.anytime,
        seed: settings.seed,
        record_events: true,
        ..Default::default()
    };
    let dir = settings
        .model
        .clone()
        .unwrap_or_else(|| settings.planner.default_model(env));
    Ok(match settings.planner {
        PlannerChoice::Uniform(kind) => plan_uniform(scene, kind, &plan_settings),
        PlannerChoice::SilRrtStar => {
            let device = settings.backend.device();
            let models = cached(&mut cache.sampler, &dir, settings.backend, || {
                Models::load(&dir, &device)
            })?;
            models.check_env(&scene.robot)?;
            plan_sil_rrt_star(
                scene,
                &models.sampler,
                models.meta.sampler.context_nodes,
                &device,
                settings.uniform_mix.clamp(0.0, 1.0),
                &plan_settings,
            )
            .0
        }
        PlannerChoice::MpnetNr => {
            let device = settings.backend.device();
            let m = cached(&mut cache.mpnet, &dir, settings.backend, || {
                Mpnet::load(&dir, &device)
            })?;
            if m.meta.env != env {
                return Err(RunError::WrongEnv {
                    dir: dir.display().to_string(),
                    model: m.meta.env.name(),
                    scene: env.name(),
                });
            }
            let s = MpnetSettings {
                seed: settings.seed,
                ..MpnetSettings::default()
            };
            plan_mpnet_nr(scene, m, &device, &s)
        }
    })
}

fn cached<'a, T>(
    slot: &'a mut Option<(PathBuf, BackendKind, T)>,
    dir: &Path,
    backend: BackendKind,
    load: impl FnOnce() -> Result<T, ModelError>,
) -> Result<&'a T, ModelError> {
    let value = match slot.take() {
        Some((d, b, t)) if d == dir && b == backend => t,
        _ => load()?,
    };
    Ok(&slot.insert((dir.to_path_buf(), backend, value)).2)
}

/// A finished plan being replayed.
pub struct PlanReplay {
    /// The scene it was planned on.
    pub scene: Scene,
    /// What the planner returned (with its event log).
    pub outcome: PlanOutcome,
    snapshot: SearchSnapshot,
    cursor: usize,
    /// Whether the replay advances by itself.
    pub playing: bool,
    /// Replay speed, samples per second.
    pub samples_per_second: f32,
    carry: f32,
}

impl PlanReplay {
    /// A replay at sample 0, paused.
    pub fn new(scene: Scene, outcome: PlanOutcome) -> Self {
        let snapshot = SearchSnapshot::new(scene.start, scene.goal);
        PlanReplay {
            scene,
            outcome,
            snapshot,
            cursor: 0,
            playing: false,
            samples_per_second: 60.0,
            carry: 0.0,
        }
    }

    /// The search as far as it has been replayed.
    pub fn snapshot(&self) -> &SearchSnapshot {
        &self.snapshot
    }

    /// Whether the whole log has been replayed.
    pub fn finished(&self) -> bool {
        self.cursor >= self.outcome.events.len()
    }

    /// The path, once the replay has reached the end.
    pub fn path_shown(&self) -> &[Config] {
        if self.finished() {
            &self.outcome.path
        } else {
            &[]
        }
    }

    /// Replays one sample: its draw and everything that followed from it.
    /// Returns false at the end of the log.
    pub fn step(&mut self) -> bool {
        let events = &self.outcome.events;
        if self.cursor >= events.len() {
            return false;
        }
        loop {
            self.snapshot.apply(&events[self.cursor]);
            self.cursor += 1;
            match events.get(self.cursor) {
                None | Some(SearchEvent::Sample { .. }) => return true,
                Some(_) => {}
            }
        }
    }

    /// Replays to the end.
    pub fn finish(&mut self) {
        while self.step() {}
        self.playing = false;
    }

    /// Back to sample 0, paused.
    pub fn reset(&mut self) {
        self.snapshot = SearchSnapshot::new(self.scene.start, self.scene.goal);
        self.cursor = 0;
        self.playing = false;
        self.carry = 0.0;
    }

    /// Advances a playing replay by `dt` seconds; returns whether anything changed.
    pub fn tick(&mut self, dt: f32) -> bool {
        if !self.playing {
            return false;
        }
        self.carry += dt.max(0.0) * self.samples_per_second.max(0.1);
        let mut changed = false;
        while self.carry >= 1.0 {
            self.carry -= 1.0;
            if !self.step() {
                self.playing = false;
                break;
            }
            changed = true;
        }
        changed
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scene() -> Scene {
        Scene::from_json("t", include_str!("../../scenes/2d-forest.json")).unwrap()
    }

    #[test]
    fn replay_steps_one_sample_at_a_time_and_ends_with_the_path() {
        let s = scene();
        let mut cache = ModelCache::default();
        let out = plan(&s, &RunSettings::default(), &mut cache).unwrap();
        assert!(out.solved);
        let total = out.samples as u32;
        let mut r = PlanReplay::new(s, out);
        assert_eq!(r.snapshot().samples, 0);
        assert!(r.step());
        assert_eq!(r.snapshot().samples, 1);
        assert!(r.path_shown().is_empty());
        r.finish();
        assert!(r.finished());
        assert_eq!(r.snapshot().samples, total);
        assert!(!r.path_shown().is_empty());
        r.reset();
        assert_eq!(r.snapshot().samples, 0);
        assert_eq!(r.snapshot().forward.len(), 1);
    }

    #[test]
    fn tick_advances_by_speed_only_while_playing() {
        let s = scene();
        let out = plan(&s, &RunSettings::default(), &mut ModelCache::default()).unwrap();
        let mut r = PlanReplay::new(s, out);
        assert!(!r.tick(1.0));
        r.playing = true;
        r.samples_per_second = 2.0;
        r.tick(1.0);
        assert_eq!(r.snapshot().samples, 2);
    }

    #[test]
    fn learned_planner_with_a_missing_model_reports_the_folder() {
        let s = scene();
        let settings = RunSettings {
            planner: PlannerChoice::SilRrtStar,
            model: Some(PathBuf::from("/nonexistent/model")),
            backend: BackendKind::Cpu,
            ..RunSettings::default()
        };
        let Err(err) = plan(&s, &settings, &mut ModelCache::default()) else {
            panic!("planned without a model");
        };
        assert!(err.to_string().contains("/nonexistent/model"), "{err}");
    }

    #[test]
    fn planner_names_round_trip() {
        for c in PlannerChoice::ALL {
            assert_eq!(PlannerChoice::from_name(c.name()), Some(c));
        }
    }
}

//! Watching a planner: the workbench plans once with the event log on, then
//! replays the log sample by sample (run, pause, step, reset), so both trees
//! grow on screen exactly as the search grew them.

use silrrt_core::config::Config;
use silrrt_core::planner::draws::{DrawChoice, DrawOptions, DrawPreset};
use silrrt_core::planner::events::SearchEvent;
use silrrt_core::planner::replay::SearchSnapshot;
use silrrt_core::planner::{PlanOutcome, PlanRequest, PlanSettings, SamplerKind};
use silrrt_core::scene::Scene;
use silrrt_learn::model::inference_cache::InferenceCache;
use silrrt_learn::model::mpnet::Mpnet;
use silrrt_learn::model::{BackendKind, ModelError, Models};
use silrrt_learn::registry::{self, Learned, ModelRole, PlanError, PlannerKind, check_mpnet_env};
use std::path::{Path, PathBuf};

/// The knobs of one plan, set in the panel; [`RunSettings::request`] turns
/// them into the plan request every front end builds.
#[derive(Clone, Debug, PartialEq)]
pub struct RunSettings {
    /// The planner preset.
    pub planner: PlannerKind,
    /// A sampler in place of the preset's own (`None`: the preset's).
    pub sampler: Option<SamplerKind>,
    /// Model folder (learned planners); `None` for the shipped one.
    pub model: Option<PathBuf>,
    /// Backend for the model.
    pub backend: BackendKind,
    /// Largest extension; `None` is the scene's.
    pub step_size: Option<f64>,
    /// Sample cap.
    pub max_samples: usize,
    /// Seed.
    pub seed: u64,
    /// The learned draws' preset.
    pub draw_preset: DrawPreset,
    /// The learned draws as the panel's sliders set them (starting from the
    /// preset's); clamped into range by [`RunSettings::request`].
    pub draws: DrawOptions,
    /// Keep refining until the cap.
    pub anytime: bool,
}

impl Default for RunSettings {
    fn default() -> Self {
        RunSettings {
            planner: PlannerKind::BirrtStar,
            sampler: None,
            model: None,
            backend: BackendKind::Auto,
            step_size: None,
            max_samples: 500,
            seed: 0,
            draw_preset: DrawPreset::Default,
            draws: DrawOptions::default(),
            anytime: false,
        }
    }
}

impl RunSettings {
    /// The learned draws from the panel's values, kept in range (the
    /// sliders allow nothing else; a value set in code is clamped).
    pub fn draws(&self) -> DrawOptions {
        let d = self.draws;
        DrawOptions {
            uniform_mix: d.uniform_mix.clamp(0.0, 1.0),
            free_draw_tries: d.free_draw_tries.max(1),
            mixture_draws: d.mixture_draws.max(1),
            ..d
        }
    }

    /// The plan request of these settings: the preset, the sampler, and the
    /// sliders as changes to the draw preset.
    pub fn request(&self) -> PlanRequest {
        PlanRequest {
            planner: self.planner.combination(),
            sampler: self.sampler,
            model: self.model.clone(),
            draws: DrawChoice::of_options(self.draw_preset, self.draws()),
            seed: self.seed,
            max_samples: Some(self.max_samples.max(1)),
            anytime: self.anytime,
            step_size: self.step_size,
            ..PlanRequest::default()
        }
    }
}

/// Models loaded once and kept while their folder and backend stay the same;
/// a sampler model with the latents of the scenes it planned on, so that a
/// re-plan on unchanged obstacles does not encode them again.
#[derive(Default)]
pub struct ModelCache {
    sampler: Option<(PathBuf, BackendKind, (Models, InferenceCache))>,
    mpnet: Option<(PathBuf, BackendKind, Mpnet)>,
}

/// Why a plan could not start: its model did not load or does not fit the
/// robot, or an option is out of range.
pub type RunError = PlanError;

/// Plans on `scene` with the event log on.
pub fn plan(
    scene: &Scene,
    settings: &RunSettings,
    cache: &mut ModelCache,
) -> Result<PlanOutcome, RunError> {
    let request = settings.request();
    let resolved = request.resolve(&scene.robot)?;
    let plan_settings = PlanSettings {
        record_events: true,
        ..resolved.settings.clone()
    };
    let device = settings.backend.device();
    let mut learned = Learned::for_plan(&device, &resolved);
    if let (Some(role), Some(dir)) = (resolved.combination.model, &resolved.model_dir) {
        match role {
            ModelRole::Mpnet => {
                let m = cached(&mut cache.mpnet, dir, settings.backend, || {
                    Mpnet::load(dir, &device)
                })?;
                // A cached model may be for the robot the scene had before.
                check_mpnet_env(m, dir, &scene.robot)?;
                learned.mpnet = Some(m);
            }
            ModelRole::Pretrained | ModelRole::Paper | ModelRole::Wsil => {
                let (m, latents) = cached(&mut cache.sampler, dir, settings.backend, || {
                    Models::load(dir, &device).map(|m| {
                        let latents = InferenceCache::default();
                        registry::warm_up_sampler(&m, &device, Some(&latents));
                        (m, latents)
                    })
                })?;
                m.check_env(&scene.robot)?;
                learned = learned.with_every_sampler(m);
                learned.inference_cache = Some(latents);
            }
        }
    }
    Ok(registry::plan_combination(scene, &resolved.combination, &plan_settings, Some(&learned))?.0)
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
        Scene::from_json("t", include_str!("../../../scenes/2d-forest.json")).unwrap()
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
    fn the_panels_draw_settings_reach_the_planner_in_range() {
        let d = RunSettings::default().draws();
        assert_eq!(d, DrawOptions::default());
        assert!(RunSettings::default().request().draws.overrides.is_empty());
        let set = RunSettings {
            draws: DrawOptions {
                uniform_mix: 1.5,
                free_draw_tries: 0,
                mixture_draws: 0,
                ..DrawOptions::default()
            },
            ..RunSettings::default()
        };
        let d = set.draws();
        assert_eq!(
            (d.uniform_mix, d.free_draw_tries, d.mixture_draws),
            (1.0, 1, 1)
        );
        assert_eq!(set.request().draw_options().unwrap(), d);
        let paper = RunSettings {
            draw_preset: DrawPreset::Paper,
            draws: DrawPreset::Paper.options(),
            ..RunSettings::default()
        };
        let r = paper.request();
        assert!(r.draws.overrides.is_empty(), "{:?}", r.draws);
        assert_eq!(r.draw_options().unwrap().free_draw_tries, 1);
    }

    #[test]
    fn the_panels_sampler_replaces_the_presets() {
        let s = scene();
        let set = RunSettings {
            planner: PlannerKind::RrtConnect,
            sampler: Some(SamplerKind::Bridge),
            max_samples: 50,
            ..RunSettings::default()
        };
        let out = plan(&s, &set, &mut ModelCache::default()).unwrap();
        assert_eq!(out.planner, "rrt-connect+bridge");
    }

    #[test]
    fn learned_planner_with_a_missing_model_reports_the_folder() {
        let s = scene();
        let settings = RunSettings {
            planner: PlannerKind::SilRrtStar,
            model: Some(PathBuf::from("/nonexistent/model")),
            backend: BackendKind::Cpu,
            ..RunSettings::default()
        };
        let Err(err) = plan(&s, &settings, &mut ModelCache::default()) else {
            panic!("planned without a model");
        };
        assert!(err.to_string().contains("/nonexistent/model"), "{err}");
    }
}

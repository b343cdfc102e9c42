//! A benchmark's line-up: the planners asked for by name, with the models
//! they need loaded once from a models folder, and those that cannot run
//! (unknown name, missing or broken model) set aside with the reason.
//!
//! `silrrt bench` and the Python package's `silrrt.bench` both build their
//! runs from it, so a planner is present or absent for the same reason in
//! both.

use burn::tensor::Device;
use silrrt_core::generate::Env;
use silrrt_learn::model::Models;
use silrrt_learn::model::inference_cache::InferenceCache;
use silrrt_learn::model::learned_sampler::DrawOptions;
use silrrt_learn::model::mpnet::Mpnet;
use silrrt_learn::registry::{Combination, Learned, ModelRole, MpnetLimits, model_folder};
use std::path::Path;

/// A planner that will not run, and why.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Absent {
    /// The name asked for.
    pub name: String,
    /// Why it is absent.
    pub why: String,
}

/// The planners that run, those that do not, and the loaded models.
pub struct Lineup {
    /// The planners that run, in the order asked for.
    pub planners: Vec<Combination>,
    /// The planners that do not.
    pub absent: Vec<Absent>,
    samplers: Vec<(ModelRole, Models)>,
    mpnet: Option<Mpnet>,
}

impl Lineup {
    /// Resolves `names` (presets, or ALGORITHM+SAMPLER) for `env`, loading
    /// each learned planner's model from `models_dir/<env>[-role]` onto
    /// `device`.
    pub fn load(names: &[String], env: Env, models_dir: &Path, device: &Device) -> Lineup {
        let mut lineup = Lineup {
            planners: Vec::new(),
            absent: Vec::new(),
            samplers: Vec::new(),
            mpnet: None,
        };
        for name in names {
            let p: Combination = match name.parse() {
                Ok(p) => p,
                Err(e) => {
                    lineup.absent.push(Absent {
                        name: name.clone(),
                        why: e.to_string(),
                    });
                    continue;
                }
            };
            let loaded = match p.model {
                None => Ok(()),
                Some(ModelRole::Mpnet) => {
                    let dir = models_dir.join(model_folder(env, ModelRole::Mpnet));
                    Mpnet::load(&dir, device)
                        .map(|m| lineup.mpnet = Some(m))
                        .map_err(|e| format!("no MPNet model ({e})"))
                }
                Some(role) if lineup.samplers.iter().any(|(r, _)| *r == role) => Ok(()),
                Some(role) => {
                    let dir = models_dir.join(model_folder(env, role));
                    if dir.join("model.json").is_file() {
                        Models::load(&dir, device)
                            .map(|m| lineup.samplers.push((role, m)))
                            .map_err(|e| e.to_string())
                    } else {
                        Err(format!("no model at {}", dir.display()))
                    }
                }
            };
            match loaded {
                Ok(()) => lineup.planners.push(p),
                Err(why) => lineup.absent.push(Absent {
                    name: name.clone(),
                    why,
                }),
            }
        }
        lineup
    }

    /// The models as the planner registry takes them.
    pub fn learned<'a>(
        &'a self,
        device: &'a Device,
        draws: DrawOptions,
        inference_cache: Option<&'a InferenceCache>,
    ) -> Learned<'a> {
        let sampler = |role| {
            self.samplers
                .iter()
                .find(|(r, _)| *r == role)
                .map(|(_, m)| m)
        };
        Learned {
            pretrained: sampler(ModelRole::Pretrained),
            paper: sampler(ModelRole::Paper),
            wsil: sampler(ModelRole::Wsil),
            mpnet: self.mpnet.as_ref(),
            device,
            draws,
            mpnet_limits: MpnetLimits::default(),
            inference_cache,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unknown_names_and_missing_models_are_absent_with_reasons() {
        let dir = tempfile::tempdir().unwrap();
        let names: Vec<String> = ["rrt-connect", "no-such", "sil-rrt-star", "mpnet-nr"]
            .map(String::from)
            .to_vec();
        let l = Lineup::load(&names, Env::TwoD, dir.path(), &Device::flex());
        assert_eq!(
            l.planners,
            vec![silrrt_learn::registry::PlannerKind::RrtConnect.combination()]
        );
        let why: Vec<(&str, &str)> = l
            .absent
            .iter()
            .map(|a| (a.name.as_str(), a.why.as_str()))
            .collect();
        assert_eq!(why[0].0, "no-such");
        assert!(why[0].1.starts_with("unknown planner `no-such`"), "{why:?}");
        assert!(why[1].1.starts_with("no model at"), "{why:?}");
        assert!(why[2].1.starts_with("no MPNet model"), "{why:?}");
    }

    #[test]
    fn the_shipped_models_load() {
        let models = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/models");
        let names = [
            "birrt-star",
            "sil-rrt-star",
            "birrt-star+bridge",
            "sil-connect",
        ]
        .map(String::from)
        .to_vec();
        let l = Lineup::load(&names, Env::TwoD, &models, &Device::flex());
        assert!(l.absent.is_empty(), "{:?}", l.absent);
        let got: Vec<String> = l.planners.iter().map(|p| p.name()).collect();
        assert_eq!(got, names);
        let device = Device::flex();
        assert!(
            l.learned(&device, DrawOptions::default(), None)
                .pretrained
                .is_some()
        );
    }
}

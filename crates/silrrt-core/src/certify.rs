//! Solvability certificates: for every problem of a set, a path found by a
//! long independent run (BiRRT\* with a large cap, then RRT-Connect with
//! another seed), checked by the independent validator and stored beside the
//! problem as `ws-NNNN/certificates.json`. A problem without one is kept and
//! marked, so that a benchmark can report success over all problems and over
//! the certified ones (`docs/protocol.md` §3).

use crate::config::Config;
use crate::generate::set::{ProblemSet, SetError, Shard, read_json};
use crate::io::write_json_atomic;
use crate::planner::validate::{planner_resolution, validate_path};
use crate::planner::{PlanSettings, Planner, bidir, plan_uniform};
use crate::scene::Scene;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// The format tag of `certificates.json`.
pub const CERTIFICATES_FORMAT: &str = "silrrt-certificates";
/// The default sample cap of a certifying run.
pub const DEFAULT_CERTIFY_SAMPLES: usize = 20_000;

/// One problem's certificate.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Certificate {
    /// The scenario index in its workspace.
    pub scenario: usize,
    /// Whether a valid path was found: the problem is solvable.
    pub certified: bool,
    /// The planner that found it.
    pub planner: Option<String>,
    /// Its cost.
    pub cost: Option<f64>,
    /// Samples the finding run drew.
    pub samples: usize,
    /// The path, from start to the goal region (empty when not certified).
    pub path: Vec<Config>,
}

/// `ws-NNNN/certificates.json`: the certificates of one workspace.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WorkspaceCertificates {
    /// Always [`CERTIFICATES_FORMAT`].
    pub format: String,
    /// Layout version.
    pub version: u32,
    /// The cap of each certifying run.
    pub max_samples: usize,
    /// One per scenario, in order.
    pub scenarios: Vec<Certificate>,
}

/// The certificates file of workspace `i`.
pub fn certificates_path(set: &ProblemSet, i: usize) -> PathBuf {
    set.workspace_dir(i).join("certificates.json")
}

/// Reads workspace `i`'s certificates.
pub fn load_certificates(set: &ProblemSet, i: usize) -> Result<WorkspaceCertificates, SetError> {
    read_json(&certificates_path(set, i))
}

/// Plans with `planner` over uniform samples and returns the outcome only
/// when it is solved and the independent validator accepts its path: what a
/// certificate or an expert label may rest on.
pub fn plan_validated(
    scene: &Scene,
    planner: &dyn Planner,
    settings: &PlanSettings,
) -> Option<crate::planner::PlanOutcome> {
    let out = plan_uniform(scene, planner, settings);
    (out.solved && validate_path(scene, &out.path, planner_resolution(scene)).is_ok())
        .then_some(out)
}

/// Tries to certify one problem: BiRRT\* (seed 0), then RRT-Connect
/// (seed 1), each capped at `max_samples`; a path counts only when the
/// independent validator accepts it.
pub fn certify_scene(scene: &Scene, scenario: usize, max_samples: usize) -> Certificate {
    let runs: [(&dyn Planner, u64); 2] = [(&bidir::BiRrtStar, 0), (&bidir::RrtConnect, 1)];
    for (planner, seed) in runs {
        let settings = PlanSettings {
            max_samples,
            seed,
            ..PlanSettings::default()
        };
        if let Some(out) = plan_validated(scene, planner, &settings) {
            return Certificate {
                scenario,
                certified: true,
                planner: Some(planner.name().to_string()),
                cost: out.cost,
                samples: out.samples,
                path: out.path,
            };
        }
    }
    Certificate {
        scenario,
        certified: false,
        planner: None,
        cost: None,
        samples: max_samples,
        path: Vec::new(),
    }
}

/// What a certifying pass did.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct CertifySummary {
    /// Workspaces certified in this pass.
    pub workspaces_done: usize,
    /// Workspaces skipped because their certificates were already there.
    pub workspaces_skipped: usize,
    /// Problems certified in this pass.
    pub certified: usize,
    /// Problems left uncertified in this pass.
    pub uncertified: usize,
}

/// Certifies every problem of the shard's workspaces that lack certificates
/// for this cap, in parallel; each workspace's file is written atomically
/// when it is done, so a killed run resumes.
pub fn certify_set(
    set: &ProblemSet,
    max_samples: usize,
    shard: Shard,
) -> Result<CertifySummary, SetError> {
    let todo: Vec<usize> = set
        .present_workspaces()
        .into_iter()
        .filter(|&i| shard.contains(i))
        .collect();
    let progress = crate::progress::start("certify", todo.len());
    let results: Vec<Result<Option<(usize, usize)>, SetError>> = todo
        .par_iter()
        .map(|&i| {
            let _tick = progress.tick_on_drop();
            if load_certificates(set, i).is_ok_and(|c| c.max_samples == max_samples) {
                return Ok(None);
            }
            let mut scenarios = Vec::with_capacity(set.manifest.spec.scenarios);
            for j in 0..set.manifest.spec.scenarios {
                scenarios.push(certify_scene(&set.scene(i, j)?, j, max_samples));
            }
            let yes = scenarios.iter().filter(|c| c.certified).count();
            let file = WorkspaceCertificates {
                format: CERTIFICATES_FORMAT.to_string(),
                version: 1,
                max_samples,
                scenarios,
            };
            let p = certificates_path(set, i);
            write_json_atomic(&p, &file).map_err(|error| SetError::Io {
                path: p.display().to_string(),
                error,
            })?;
            Ok(Some((yes, set.manifest.spec.scenarios - yes)))
        })
        .collect();
    let mut s = CertifySummary::default();
    for r in results {
        match r? {
            Some((yes, no)) => {
                s.workspaces_done += 1;
                s.certified += yes;
                s.uncertified += no;
            }
            None => s.workspaces_skipped += 1,
        }
    }
    Ok(s)
}

/// Per (workspace, scenario), whether the problem is certified; `None` when
/// the workspace has no certificates file.
pub fn certified_problems(
    set: &ProblemSet,
) -> std::collections::HashMap<(usize, usize), Option<bool>> {
    let mut out = std::collections::HashMap::new();
    for i in set.present_workspaces() {
        let file = load_certificates(set, i).ok();
        for j in 0..set.manifest.spec.scenarios {
            let c = file
                .as_ref()
                .map(|f| f.scenarios.get(j).is_some_and(|c| c.certified));
            out.insert((i, j), c);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scene(file: &str, text: &str) -> Scene {
        Scene::from_json(file, text).unwrap()
    }

    #[test]
    fn a_solvable_scene_gets_a_valid_path_and_an_unsolvable_one_none() {
        let open = scene(
            "two-rooms.json",
            include_str!("../../../scenes/2d-two-rooms.json"),
        );
        let c = certify_scene(&open, 0, 5000);
        assert!(
            c.certified && c.cost.is_some() && c.path.len() >= 2,
            "{c:?}"
        );
        assert!(validate_path(&open, &c.path, planner_resolution(&open)).is_ok());

        let shut = scene(
            "unsolvable-2d.json",
            include_str!("../../../tests/data/unsolvable-2d.json"),
        );
        let c = certify_scene(&shut, 3, 300);
        assert!(
            !c.certified && c.path.is_empty() && c.cost.is_none(),
            "{c:?}"
        );
        assert_eq!(c.scenario, 3);
    }
}

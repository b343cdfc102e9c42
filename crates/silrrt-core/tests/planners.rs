//! End-to-end planner tests: every planner on every shipped scene, random
//! generated problems re-checked by the independent validator, unsolvable
//! scenes, anytime refinement, determinism and the event log.

use proptest::prelude::*;
use proptest::test_runner::RngSeed;
use silrrt_core::Scene;
use silrrt_core::generate::{Env, SetKind, SetSpec, generate_workspace};
use silrrt_core::planner::registry::PlannerKind;
use silrrt_core::planner::validate::validate_path;
use silrrt_core::planner::{PlanOutcome, PlanSettings, SearchEvent, TreeSide};

/// A classic planner's plan, through the core's registry (no network).
fn plan_classic(scene: &Scene, kind: PlannerKind, settings: &PlanSettings) -> PlanOutcome {
    silrrt_core::planner::registry::plan_classic(scene, &kind.combination(), settings)
        .expect("classic planners need no model")
}

fn scenes() -> Vec<(String, Scene)> {
    let dir = concat!(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."), "/scenes");
    let mut v: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .map(|p| (p.display().to_string(), Scene::load(&p).unwrap()))
        .collect();
    v.sort_by(|a, b| a.0.cmp(&b.0));
    v
}

fn scene_named(file: &str) -> Scene {
    scenes()
        .into_iter()
        .find(|(f, _)| f.ends_with(file))
        .map(|(_, s)| s)
        .unwrap_or_else(|| panic!("no shipped scene {file}"))
}

/// The validator's resolution: half the scene's for rigid and snake.
fn audit(scene: &Scene, path: &[silrrt_core::Config]) {
    validate_path(scene, path, scene.collision_resolution / 2.0)
        .unwrap_or_else(|e| panic!("{}: invalid path: {e}", scene.name));
}

#[test]
fn every_planner_solves_every_shipped_scene() {
    for (file, scene) in scenes() {
        for kind in PlannerKind::CLASSIC {
            let settings = PlanSettings {
                max_samples: 20_000,
                ..PlanSettings::default()
            };
            let out = plan_classic(&scene, kind, &settings);
            assert!(out.solved, "{kind:?} failed on {file}");
            audit(&scene, &out.path);
            let cost = out.cost.unwrap();
            let recomputed = silrrt_core::planner::path_cost(&scene.robot, &out.path);
            assert!((cost - recomputed).abs() < 1e-9);
            assert!(out.samples <= settings.max_samples);
            assert!(out.collision_checks > 0 && out.nodes >= 2);
        }
    }
}

#[test]
fn a_huge_sample_cap_is_not_preallocated() {
    let scene = scene_named("2d-forest.json");
    for kind in PlannerKind::CLASSIC {
        let settings = PlanSettings {
            max_samples: usize::MAX,
            ..PlanSettings::default()
        };
        assert!(plan_classic(&scene, kind, &settings).solved, "{kind:?}");
    }
}

#[test]
fn unsolvable_scene_exhausts_its_cap() {
    let scene = Scene::load(concat!(
        concat!(env!("CARGO_MANIFEST_DIR"), "/../.."),
        "/tests/data/unsolvable-2d.json"
    ))
    .unwrap();
    for kind in PlannerKind::CLASSIC {
        let settings = PlanSettings {
            max_samples: 300,
            ..PlanSettings::default()
        };
        let out = plan_classic(&scene, kind, &settings);
        assert!(!out.solved, "{kind:?}");
        assert!(out.path.is_empty() && out.cost.is_none());
        assert_eq!(out.samples, 300, "{kind:?}");
    }
}

#[test]
fn anytime_refines_the_first_solution() {
    let scene = scene_named("2d-forest.json");
    for kind in [PlannerKind::RrtStar, PlannerKind::BirrtStar] {
        let first = plan_classic(
            &scene,
            kind,
            &PlanSettings {
                max_samples: 3000,
                ..Default::default()
            },
        );
        let any = plan_classic(
            &scene,
            kind,
            &PlanSettings {
                max_samples: 3000,
                anytime: true,
                ..Default::default()
            },
        );
        assert!(first.solved && any.solved);
        assert_eq!(any.samples, 3000);
        assert!(any.cost.unwrap() <= first.cost.unwrap() + 1e-9, "{kind:?}");
        assert!(
            any.cost.unwrap() < first.cost.unwrap(),
            "{kind:?}: no refinement in 3000 samples"
        );
        audit(&scene, &any.path);
    }
}

#[test]
fn same_seed_same_plan_other_seed_other_plan() {
    let scene = scene_named("rigid-warehouse.json");
    let s0 = PlanSettings {
        max_samples: 2000,
        ..Default::default()
    };
    let a = plan_classic(&scene, PlannerKind::BirrtStar, &s0);
    let b = plan_classic(&scene, PlannerKind::BirrtStar, &s0);
    assert_eq!(a.path, b.path);
    assert_eq!(a.collision_checks, b.collision_checks);
    let c = plan_classic(
        &scene,
        PlannerKind::BirrtStar,
        &PlanSettings { seed: 9, ..s0 },
    );
    assert_ne!(a.path, c.path);
}

#[test]
fn event_log_replays_the_search() {
    for (file, scene) in scenes() {
        for kind in PlannerKind::CLASSIC {
            let settings = PlanSettings {
                max_samples: 20_000,
                record_events: true,
                ..Default::default()
            };
            let out = plan_classic(&scene, kind, &settings);
            let ev = &out.events;
            let samples = ev
                .iter()
                .filter(|e| matches!(e, SearchEvent::Sample { .. }))
                .count();
            assert_eq!(samples, out.samples, "{kind:?} {file}");
            // Rebuild both trees' parent links from the log.
            let roots = if matches!(kind, PlannerKind::Rrt | PlannerKind::RrtStar) {
                1
            } else {
                2
            };
            let mut parents: [Vec<u32>; 2] = [vec![u32::MAX], vec![u32::MAX]];
            let mut configs = [vec![scene.start], vec![scene.goal]];
            let mut accepted = 0;
            for e in ev {
                match e {
                    SearchEvent::NodeAdded {
                        tree,
                        node,
                        parent,
                        config,
                        ..
                    } => {
                        let t = (*tree == TreeSide::Backward) as usize;
                        assert_eq!(*node as usize, parents[t].len());
                        parents[t].push(*parent);
                        configs[t].push(*config);
                    }
                    SearchEvent::Rewired {
                        tree,
                        node,
                        new_parent,
                        ..
                    } => {
                        let t = (*tree == TreeSide::Backward) as usize;
                        parents[t][*node as usize] = *new_parent;
                    }
                    SearchEvent::Sample { accepted: true, .. } => accepted += 1,
                    _ => {}
                }
            }
            assert_eq!(
                parents[0].len() + if roots == 2 { parents[1].len() } else { 0 },
                out.nodes
            );
            assert!(accepted >= 1, "{kind:?} {file}");
            assert!(
                ev.iter().any(|e| matches!(e, SearchEvent::Solution { .. })),
                "{kind:?} {file}"
            );
            // The path's start-side prefix follows the replayed forward tree.
            let last_fwd = out
                .path
                .iter()
                .rposition(|q| configs[0].contains(q))
                .expect("path touches the forward tree");
            let mut n = configs[0]
                .iter()
                .position(|q| *q == out.path[last_fwd])
                .unwrap() as u32;
            let mut back = vec![];
            while n != u32::MAX {
                back.push(configs[0][n as usize]);
                n = parents[0][n as usize];
            }
            back.reverse();
            assert_eq!(&back[..], &out.path[..=last_fwd], "{kind:?} {file}");
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 400,
        rng_seed: RngSeed::Fixed(20261212),
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    /// No planner ever returns an invalid path on random generated problems.
    #[test]
    fn random_generated_problems_give_valid_paths(
        env in prop::sample::select(Env::ALL.to_vec()),
        base_seed in 0u64..1_000_000,
        workspace in 0usize..100,
        complex in any::<bool>(),
        seed in 0u64..1000,
    ) {
        let spec = SetSpec { workspaces: 100, scenarios: 1, obstacles: if complex { 15 } else { 10 }, base_seed };
        let ws = generate_workspace(env, SetKind::Test, &spec, workspace).unwrap();
        let scene = &ws.scenes[0];
        for kind in PlannerKind::CLASSIC {
            let settings = PlanSettings { max_samples: 500, seed, ..PlanSettings::default() };
            let out = plan_classic(scene, kind, &settings);
            prop_assert!(out.samples <= 500);
            if out.solved {
                let r = validate_path(scene, &out.path, scene.collision_resolution / 2.0);
                prop_assert!(r.is_ok(), "{:?} on {}: {:?}", kind, scene.name, r);
            }
        }
    }
}

#[test]
fn a_time_limit_stops_a_plan_without_a_sample_cap() {
    let scene = Scene::load(concat!(
        concat!(env!("CARGO_MANIFEST_DIR"), "/../.."),
        "/tests/data/unsolvable-2d.json"
    ))
    .unwrap();
    let limit = std::time::Duration::from_millis(30);
    for kind in PlannerKind::CLASSIC {
        let settings = PlanSettings {
            max_samples: usize::MAX,
            time_limit: Some(limit),
            ..PlanSettings::default()
        };
        let out = plan_classic(&scene, kind, &settings);
        assert!(!out.solved, "{kind:?}");
        // It ran to its limit, drawing samples all along, and stopped.
        assert!(out.time_ms >= 30.0, "{kind:?}: {} ms", out.time_ms);
        assert!(out.samples > 100, "{kind:?}: {} samples", out.samples);
    }
    // A limit that is not reached changes nothing.
    let scene = scene_named("2d-forest.json");
    let plain = PlanSettings::default();
    let limited = PlanSettings {
        time_limit: Some(std::time::Duration::from_secs(60)),
        ..PlanSettings::default()
    };
    for kind in PlannerKind::CLASSIC {
        let (a, b) = (
            plan_classic(&scene, kind, &plain),
            plan_classic(&scene, kind, &limited),
        );
        assert_eq!((a.path, a.samples), (b.path, b.samples), "{kind:?}");
    }
}

/// A sampler that counts its starts and draws, and draws uniformly.
#[derive(Default)]
struct Counting {
    begun: usize,
    draws: usize,
    draws_at_begin: Vec<usize>,
}

impl silrrt_core::planner::Sampler for Counting {
    fn begin(&mut self, _: &Scene) {
        self.begun += 1;
        self.draws_at_begin.push(self.draws);
    }

    fn sample(
        &mut self,
        request: &silrrt_core::planner::SampleRequest<'_>,
        rng: &mut silrrt_core::planner::PlanRng,
    ) -> silrrt_core::planner::Sample {
        self.draws += 1;
        request.fallback.sample(request.scene, rng)
    }
}

#[test]
fn uniform_draws_come_first_and_the_sampler_starts_only_when_they_are_spent() {
    use silrrt_core::planner::Planner;
    use silrrt_core::planner::bidir::{
        BiRrtStar, RrtConnect, SilConnect, sil_connect_uniform_first,
    };
    let scene = scene_named("2d-two-rooms.json");
    let uniform = plan_classic(&scene, PlannerKind::RrtConnect, &PlanSettings::default());
    for first in [0, 5, 40, 10_000] {
        let settings = PlanSettings {
            uniform_first: Some(first),
            ..PlanSettings::default()
        };
        let mut counting = Counting::default();
        let out = RrtConnect.plan(&scene, &mut counting, &settings);
        // The sampler draws uniformly too, so the plan is RRT-Connect's.
        assert_eq!((&out.path, out.samples), (&uniform.path, uniform.samples));
        if out.samples > first {
            assert_eq!(counting.begun, 1, "first {first}");
            assert_eq!(counting.draws_at_begin, vec![0]);
            assert_eq!(counting.draws, out.samples - first, "first {first}");
        } else {
            assert_eq!((counting.begun, counting.draws), (0, 0), "first {first}");
        }
    }
    // SIL-Connect is RRT-Connect while its uniform draws last, and after
    // them grows as SIL-RRT* does, so the same draws make another plan.
    let hard = scene_named("2d-forest.json");
    let first = |n| PlanSettings {
        uniform_first: Some(n),
        ..PlanSettings::default()
    };
    let rrtc = RrtConnect.plan(&hard, &mut Counting::default(), &PlanSettings::default());
    let mut counting = Counting::default();
    let same = SilConnect.plan(&hard, &mut counting, &first(rrtc.samples));
    assert_eq!((&same.path, same.samples), (&rrtc.path, rrtc.samples));
    assert_eq!((counting.begun, counting.draws), (0, 0));
    let mut counting = Counting::default();
    let other = SilConnect.plan(&hard, &mut counting, &first(rrtc.samples / 2));
    assert_eq!(counting.begun, 1);
    assert_eq!(counting.draws, other.samples - rrtc.samples / 2);
    assert_ne!((&other.path, other.samples), (&rrtc.path, rrtc.samples));
    // Its own default, on a problem uniform draws solve within it.
    let mut counting = Counting::default();
    let default = SilConnect.plan(&hard, &mut counting, &PlanSettings::default());
    assert!(rrtc.samples <= sil_connect_uniform_first(&hard.robot));
    assert_eq!((default.path, counting.draws), (rrtc.path, 0));
    // BiRRT* starts its sampler at once.
    let mut counting = Counting::default();
    let out = BiRrtStar.plan(&hard, &mut counting, &PlanSettings::default());
    assert_eq!((counting.begun, counting.draws), (1, out.samples));
}

#[test]
fn an_anytime_rrt_connect_rewires_after_its_first_solution() {
    let scene = scene_named("2d-forest.json");
    let settings = |anytime| PlanSettings {
        max_samples: 3000,
        anytime,
        ..PlanSettings::default()
    };
    let first = plan_classic(&scene, PlannerKind::RrtConnect, &settings(false));
    let any = plan_classic(&scene, PlannerKind::RrtConnect, &settings(true));
    assert!(first.solved && any.solved);
    assert!(first.samples < 3000);
    assert_eq!(any.samples, 3000);
    assert!(
        any.cost.unwrap() < first.cost.unwrap(),
        "{} vs {}",
        any.cost.unwrap(),
        first.cost.unwrap()
    );
    // Its first solution is the first-solution run's, found at the same time.
    assert!((any.progress[0].1 - first.cost.unwrap()).abs() < 1e-9);
    audit(&scene, &any.path);
}

/// A scene and the same scene `k` times larger plan alike: the same
/// success and, draw for draw, nearly the same samples (the defaults that
/// carry lengths follow the scene's size; rounding may part a few plans).
#[test]
fn a_scene_scaled_by_k_plans_alike() {
    for (file, scene) in scenes() {
        for k in [0.05, 110.0 / 32.0, 40.0] {
            let big = Scene::new(scene.parts().scaled(k)).unwrap();
            assert!((big.step_size - k * scene.step_size).abs() < 1e-9 * k);
            for kind in PlannerKind::CLASSIC {
                let (mut solved, mut samples) = ([0usize; 2], [0usize; 2]);
                for seed in 0..8 {
                    let settings = PlanSettings {
                        max_samples: 2000,
                        seed,
                        ..PlanSettings::default()
                    };
                    for (i, s) in [&scene, &big].into_iter().enumerate() {
                        let out = plan_classic(s, kind, &settings);
                        solved[i] += out.solved as usize;
                        samples[i] += out.samples;
                        if out.solved {
                            audit(s, &out.path);
                        }
                    }
                }
                assert!(
                    solved[0].abs_diff(solved[1]) <= 1,
                    "{kind:?} on {file} ×{k}: {solved:?}"
                );
                let (a, b) = (samples[0] as f64, samples[1] as f64);
                assert!(
                    (a - b).abs() <= 0.2 * a.max(b) + 16.0,
                    "{kind:?} on {file} ×{k}: {samples:?} samples"
                );
            }
        }
    }
}

/// A file that leaves out its lengths gets them in proportion to its size.
#[test]
fn default_lengths_follow_the_scene_size() {
    let text = |side: f64| {
        format!(
            r#"{{"version":1,"name":"s","robot":{{"kind":"point2d"}},
            "bounds":{{"min":[0,0],"max":[{side},{}]}},"obstacles":[],
            "start":[1,1],"goal":[{},{}]}}"#,
            side / 2.0,
            side - 1.0,
            side / 2.0 - 1.0
        )
    };
    let small = Scene::from_json("s.json", &text(32.0)).unwrap();
    assert_eq!(
        (
            small.step_size,
            small.goal_radius,
            small.collision_resolution
        ),
        (2.0, 1.0, 0.1)
    );
    let big = Scene::from_json("b.json", &text(320.0)).unwrap();
    assert!((big.step_size - 20.0).abs() < 1e-12 && (big.goal_radius - 10.0).abs() < 1e-12);
    assert!((big.collision_resolution - 1.0).abs() < 1e-12);
    // A step size in the file wins, and a bad one names its field.
    let own = text(320.0).replace(r#""obstacles""#, r#""step_size": 3.5, "obstacles""#);
    assert_eq!(Scene::from_json("o.json", &own).unwrap().step_size, 3.5);
    let bad = text(32.0).replace(r#""obstacles""#, r#""step_size": -1, "obstacles""#);
    let e = Scene::from_json("bad.json", &bad).unwrap_err().to_string();
    assert!(e.contains("bad.json: step_size: must be > 0"), "{e}");
}

//! The same seeds give the same plans: the uniform planners of the
//! benchmark's line-up, on the first workspace of each robot's test set with
//! seeds 0–2, draw what `tests/data/same-plans.csv` (beside this file) recorded, sample for
//! sample and check for check. The file holds those plans as the benchmark
//! wrote them before the planners, samplers and models were composed by one
//! plan request, on another machine.
//!
//! The learned planners' rows are in the file too, but not compared here:
//! burn's CPU kernels pick their SIMD width at run time, so the encoder's
//! last bits, and with them a learned plan, can differ between processors
//! (the uniform planners' f64 arithmetic does not). docs/benchmark.md says
//! where every planner's records were compared before and after on one
//! machine.

use burn::tensor::Device;
use silrrt_core::generate::set::generate_set;
use silrrt_core::generate::{Env, ProblemSet, SetKind, Shard};
use silrrt_core::planner::DrawOptions;
use silrrt_eval::lineup::Lineup;
use silrrt_eval::{PlanOverrides, run_plans};
use silrrt_learn::model::inference_cache::InferenceCache;
use std::collections::BTreeMap;
use std::path::Path;

/// (env, planner, scenario, seed) -> (solved, samples, checks, nodes, cost).
type Plans = BTreeMap<(String, String, usize, u64), (bool, usize, u64, usize, String)>;

fn recorded() -> Plans {
    let text = include_str!("data/same-plans.csv");
    let mut plans = Plans::new();
    for line in text.lines().filter(|l| !l.starts_with('#')).skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        let n = |i: usize| f[i].parse::<u64>().unwrap();
        plans.insert(
            (f[0].into(), f[1].into(), n(2) as usize, n(3)),
            (f[4] == "1", n(5) as usize, n(6), n(7) as usize, f[8].into()),
        );
    }
    plans
}

fn cost(c: f64) -> String {
    if c.is_finite() {
        format!("{c:.6}")
    } else {
        "nan".into()
    }
}

#[test]
fn every_preset_plans_as_it_was_recorded() {
    let uniform = ["rrt-star", "birrt-star"];
    let mut want = recorded();
    assert_eq!(want.len(), 4 * 6 * 10 * 3);
    want.retain(|(_, planner, _, _), _| uniform.contains(&planner.as_str()));
    assert_eq!(want.len(), 4 * 2 * 10 * 3);
    let models = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../../assets/models"));
    let device = Device::flex();
    let names: Vec<String> = uniform.map(String::from).to_vec();
    let mut got = Plans::new();
    for env in Env::ALL {
        let dir = tempfile::tempdir().unwrap();
        let first = Shard {
            index: 0,
            count: SetKind::Test.spec().workspaces,
        };
        generate_set(dir.path(), env, SetKind::Test, SetKind::Test.spec(), first).unwrap();
        let set = ProblemSet::open(dir.path()).unwrap();
        let lineup = Lineup::load(&names, env, models, &device);
        assert!(lineup.absent.is_empty(), "{:?}", lineup.absent);
        let cache = InferenceCache::default();
        let learned = lineup.learned(&device, DrawOptions::default(), Some(&cache));
        let records = run_plans(
            &set,
            &lineup.planners,
            &[0, 1, 2],
            Some(&learned),
            Some(1),
            PlanOverrides::default(),
        )
        .unwrap();
        for r in records {
            got.insert(
                (env.name().into(), r.planner, r.scenario, r.seed),
                (
                    r.solved,
                    r.samples,
                    r.collision_checks,
                    r.nodes,
                    cost(r.cost),
                ),
            );
        }
    }
    let differ: Vec<String> = want
        .iter()
        .filter(|(k, v)| got.get(*k) != Some(*v))
        .map(|(k, v)| format!("{k:?}: recorded {v:?}, now {:?}", got.get(k)))
        .collect();
    assert!(
        differ.is_empty(),
        "{} of {} plans differ:\n{}",
        differ.len(),
        want.len(),
        differ.join("\n")
    );
    assert_eq!(got.len(), want.len());
}

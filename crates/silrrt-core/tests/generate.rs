//! Problem generation: determinism (a pinned checksum), shards that add up
//! to the whole set, and demonstrations that resume after an interruption.

use silrrt_core::demos::{DemoOptions, load_demos, run_demos};
use silrrt_core::generate::set::generate_set;
use silrrt_core::generate::{Env, ProblemSet, SetKind, SetSpec, Shard};
use silrrt_core::planner::validate::validate_path;
use std::collections::BTreeMap;
use std::path::Path;

/// Every file under `dir`, by relative path.
fn files(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    let mut out = BTreeMap::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else {
                let rel = p.strip_prefix(dir).unwrap().display().to_string();
                out.insert(rel, std::fs::read(&p).unwrap());
            }
        }
    }
    out
}

fn checksum(dir: &Path) -> String {
    silrrt_core::io::dir_checksum(dir).unwrap()
}

fn small(set: SetKind) -> SetSpec {
    SetSpec {
        workspaces: 3,
        scenarios: 2,
        ..set.spec()
    }
}

/// The checksums of small sets, pinned so that a change to the generator (or
/// to a dependency's random streams) cannot go unnoticed. Update them only on
/// purpose, and say so in the change.
#[test]
fn small_sets_have_pinned_checksums() {
    let pinned = [
        (
            Env::TwoD,
            "78bc1461160190e23c5dae614b365f551566ae3c75a2388d47ada2a6fb153b2e",
        ),
        (
            Env::Rigid,
            "7efff71da36b6805898a5848936b021f8f1a0d5bc85f59288377b98f111dd4ee",
        ),
        (
            Env::ThreeD,
            "4264b08ebf867864f0ff9eae70279180d6e741974305c4a1e8c681064a0eb819",
        ),
        (
            Env::Snake,
            "7ccd788e78a1a92605bd6bf292b58d8b8e26e7aaa97e51f3a1edbd3c7539c9b1",
        ),
    ];
    let mut got = vec![];
    for (env, want) in pinned {
        let dir = tempfile::tempdir().unwrap();
        generate_set(
            dir.path(),
            env,
            SetKind::Test,
            small(SetKind::Test),
            Shard::ALL,
        )
        .unwrap();
        let sum = checksum(dir.path());
        got.push((env, sum, want));
    }
    let report: Vec<String> = got
        .iter()
        .map(|(e, s, _)| format!("{}: {s}", e.name()))
        .collect();
    for (env, sum, want) in &got {
        assert_eq!(
            sum,
            want,
            "{}: all checksums now:\n{}",
            env.name(),
            report.join("\n")
        );
    }
}

#[test]
fn shards_together_equal_the_whole_set() {
    let whole = tempfile::tempdir().unwrap();
    let spec = SetSpec {
        workspaces: 5,
        scenarios: 2,
        ..SetKind::Train.spec()
    };
    generate_set(whole.path(), Env::Rigid, SetKind::Train, spec, Shard::ALL).unwrap();
    let merged = tempfile::tempdir().unwrap();
    let mut seen = 0;
    for k in 1..=3 {
        let part = tempfile::tempdir().unwrap();
        let shard: Shard = format!("{k}/3").parse().unwrap();
        let written = generate_set(part.path(), Env::Rigid, SetKind::Train, spec, shard).unwrap();
        seen += written.len();
        for (name, bytes) in files(part.path()) {
            let p = merged.path().join(&name);
            std::fs::create_dir_all(p.parent().unwrap()).unwrap();
            if p.exists() {
                assert_eq!(
                    std::fs::read(&p).unwrap(),
                    bytes,
                    "{name} differs between shards"
                );
            }
            std::fs::write(p, bytes).unwrap();
        }
    }
    assert_eq!(seen, 5);
    assert_eq!(files(whole.path()), files(merged.path()));
}

#[test]
fn shard_syntax_is_checked() {
    for bad in ["0/3", "4/3", "1/0", "x", "1-3"] {
        assert!(bad.parse::<Shard>().is_err(), "{bad}");
    }
    assert_eq!(
        "2/5".parse::<Shard>().unwrap(),
        Shard { index: 1, count: 5 }
    );
}

#[test]
fn generated_scenes_load_as_scene_files() {
    let dir = tempfile::tempdir().unwrap();
    generate_set(
        dir.path(),
        Env::Snake,
        SetKind::Train,
        small(SetKind::Train),
        Shard::ALL,
    )
    .unwrap();
    let set = ProblemSet::open(dir.path()).unwrap();
    assert_eq!(set.present_workspaces(), vec![0, 1, 2]);
    let s = set.scene(2, 1).unwrap();
    assert_eq!(s.obstacles.len(), 10);
    let pts = set.points(2).unwrap();
    assert_eq!(pts.surface_len(), 1000);
    assert_eq!(pts.interior_len(), 1000);
}

#[test]
fn demos_resume_and_give_valid_paths() {
    let dir = tempfile::tempdir().unwrap();
    let spec = SetSpec {
        workspaces: 3,
        scenarios: 3,
        ..SetKind::Train.spec()
    };
    generate_set(dir.path(), Env::TwoD, SetKind::Train, spec, Shard::ALL).unwrap();
    let set = ProblemSet::open(dir.path()).unwrap();
    let opts = DemoOptions {
        shard: "1/3".parse().unwrap(),
        samples: 400,
    };
    // A first, partial run (as if the job were killed after one workspace).
    let first = run_demos(&set, opts).unwrap();
    assert_eq!((first.computed, first.skipped), (1, 0));
    let before = std::fs::read(set.workspace_dir(0).join("demos.json")).unwrap();
    // The full run skips what is done and does the rest.
    let all = run_demos(
        &set,
        DemoOptions {
            samples: 400,
            ..DemoOptions::default()
        },
    )
    .unwrap();
    assert_eq!((all.computed, all.skipped), (2, 1));
    assert_eq!(
        std::fs::read(set.workspace_dir(0).join("demos.json")).unwrap(),
        before
    );
    for i in 0..3 {
        let d = load_demos(&set, i).unwrap();
        assert_eq!(d.demos.len(), 3, "workspace {i}: every slot is filled");
        for demo in &d.demos {
            let scene = set
                .scene(i, demo.scenario)
                .unwrap()
                .with_endpoints(demo.start, demo.goal)
                .unwrap();
            validate_path(&scene, &demo.path, scene.collision_resolution / 2.0).unwrap();
            assert!(
                (silrrt_core::planner::path_cost(&scene.robot, &demo.path) - demo.cost).abs()
                    < 1e-9
            );
        }
    }
    // A corrupt demos file is redone, not trusted.
    std::fs::write(
        set.workspace_dir(1).join("demos.json"),
        b"{\"workspace\": 1,",
    )
    .unwrap();
    let again = run_demos(
        &set,
        DemoOptions {
            samples: 400,
            ..DemoOptions::default()
        },
    )
    .unwrap();
    assert_eq!((again.computed, again.skipped), (1, 2));
}

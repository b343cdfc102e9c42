//! The `silrrt` binary as a user runs it.

use std::path::Path;
use std::process::Command;

fn silrrt() -> Command {
    Command::new(env!("CARGO_BIN_EXE_silrrt"))
}

fn expect_success(out: &std::process::Output) {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// `silrrt generate --env E --set S` of `workspaces` workspaces × 2 scenarios into `out`.
fn generate(
    env: &str,
    set: &str,
    workspaces: usize,
    out: &std::path::Path,
) -> std::process::Output {
    silrrt()
        .args(["generate", "--env", env, "--set", set, "--scenarios", "2"])
        .args(["--workspaces", &workspaces.to_string(), "--out"])
        .arg(out)
        .output()
        .unwrap()
}

/// `silrrt demos --samples 300` on the set in `set`: a short expert run,
/// enough for the tests' tiny sets.
fn quick_demos(set: &std::path::Path) -> std::process::Output {
    silrrt()
        .args(["demos", "--samples", "300", "--set"])
        .arg(set)
        .output()
        .unwrap()
}

fn root(p: &str) -> String {
    format!("{}/{p}", env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn plan_json_prints_exactly_one_object_with_the_documented_keys() {
    for planner in ["rrt", "rrt-star", "birrt-star", "rrt-connect"] {
        let out = silrrt()
            .args([
                "plan",
                "--scene",
                &root("scenes/2d-forest.json"),
                "--planner",
                planner,
            ])
            .args(["--seed", "3", "--max-samples", "5000", "--json"])
            .output()
            .unwrap();
        expect_success(&out);
        let text = String::from_utf8(out.stdout).unwrap();
        assert_eq!(text.trim().lines().count(), 1);
        let v: serde_json::Value = serde_json::from_str(text.trim()).unwrap();
        let mut keys: Vec<&str> = v.as_object().unwrap().keys().map(|k| k.as_str()).collect();
        keys.sort();
        assert_eq!(
            keys,
            [
                "collision_checks",
                "cost",
                "nodes",
                "path",
                "planner",
                "samples",
                "solved",
                "time_ms"
            ]
        );
        assert_eq!(v["planner"], planner);
        assert_eq!(v["solved"], true);
        assert_eq!(v["path"][0], serde_json::json!([2.0, 2.0]));
    }
}

#[test]
fn unsolved_is_a_success_with_solved_false() {
    let out = silrrt()
        .args([
            "plan",
            "--scene",
            &root("tests/data/unsolvable-2d.json"),
            "--json",
        ])
        .output()
        .unwrap();
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["solved"], false);
    assert_eq!(v["cost"], serde_json::Value::Null);
    assert_eq!(v["samples"], 200, "docs/protocol.md §3 cap for 2D");
}

#[test]
fn bad_input_exits_non_zero_with_the_error_on_stderr() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("bad.json");
    std::fs::write(
        &p,
        r#"{"version":1,"name":"x","robot":{"kind":"point2d"},"bounds":{"min":[0,0],"max":[32,32]},
           "obstacles":[{"ball":{"center":[2,2],"radius":1}}],"start":[2,2],"goal":[30,30]}"#,
    )
    .unwrap();
    let out = silrrt()
        .args(["plan", "--scene"])
        .arg(&p)
        .arg("--json")
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(out.stdout.is_empty());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("bad.json: start: in collision with obstacles[0]"),
        "{err}"
    );
    let out = silrrt()
        .args(["plan", "--scene", "missing.json"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("missing.json"));
}

#[test]
fn events_file_is_written() {
    let dir = tempfile::tempdir().unwrap();
    let ev = dir.path().join("events.json");
    let out = silrrt()
        .args([
            "plan",
            "--scene",
            &root("scenes/snake-garden.json"),
            "--planner",
            "birrt-star",
        ])
        .args(["--max-samples", "5000", "--events"])
        .arg(&ev)
        .output()
        .unwrap();
    assert!(out.status.success());
    let v: Vec<serde_json::Value> = serde_json::from_slice(&std::fs::read(&ev).unwrap()).unwrap();
    assert!(v.iter().any(|e| e["event"] == "connected"));
    assert!(v.iter().any(|e| e["event"] == "node_added"));
}

#[test]
fn generate_then_demos_from_the_command_line() {
    let dir = tempfile::tempdir().unwrap();
    let set = dir.path().join("train");
    let out = generate("3d", "train", 2, &set);
    expect_success(&out);
    assert!(set.join("ws-0001/scene-01.json").is_file());
    expect_success(&quick_demos(&set));
    assert!(set.join("ws-0001/demos.json").is_file());
    let out = silrrt()
        .args(["demos", "--set"])
        .arg(dir.path())
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("manifest.json"));
}

#[test]
fn plan_trials_prints_one_object_per_seed_matching_single_runs() {
    let scene = root("scenes/2d-forest.json");
    let run = |extra: &[&str]| {
        let out = silrrt()
            .args([
                "plan",
                "--scene",
                &scene,
                "--planner",
                "rrt-connect",
                "--json",
            ])
            .args(extra)
            .output()
            .unwrap();
        expect_success(&out);
        String::from_utf8(out.stdout).unwrap()
    };
    let many = run(&["--seed", "4", "--trials", "3"]);
    let lines: Vec<serde_json::Value> = many
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines.len(), 3);
    for (k, v) in lines.iter().enumerate() {
        let one: serde_json::Value =
            serde_json::from_str(run(&["--seed", &(4 + k).to_string()]).trim()).unwrap();
        assert_eq!(
            v["path"],
            one["path"],
            "trial {k} is the plan of seed {}",
            4 + k
        );
    }
}

#[test]
fn check_paths_accepts_planned_paths_and_names_the_bad_ones() {
    let scene = root("scenes/rigid-slot.json");
    let out = silrrt()
        .args(["plan", "--scene", &scene, "--planner", "rrt-connect"])
        .args(["--seed", "1", "--max-samples", "100000", "--json"])
        .output()
        .unwrap();
    expect_success(&out);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let good = v["path"].to_string();
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("paths.jsonl");
    let check = |text: String| {
        std::fs::write(&file, text).unwrap();
        silrrt()
            .args(["check", &scene, "--paths", file.to_str().unwrap()])
            .output()
            .unwrap()
    };
    let out = check(format!("{good}\n{good}\n"));
    expect_success(&out);
    assert!(String::from_utf8_lossy(&out.stdout).contains("2 of 2 paths valid"));

    // The straight line from start to goal goes through the slot's wall.
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&scene).unwrap()).unwrap();
    let straight = serde_json::json!([s["start"], s["goal"]]).to_string();
    let out = check(format!("{good}\n{straight}\n"));
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("line 2") && err.contains("edge 0"), "{err}");

    let out = check("[[1.0, 2.0]]\n".into());
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("line 1") && err.contains("expected 3 coordinates"),
        "{err}"
    );
}

#[test]
fn extend_steps_changes_the_plan_and_zero_is_refused() {
    let plan = |steps: &str| {
        silrrt()
            .args(["plan", "--scene", &root("scenes/2d-two-rooms.json")])
            .args(["--planner", "birrt-star", "--seed", "1", "--json"])
            .args(["--extend-steps", steps])
            .output()
            .unwrap()
    };
    let nodes = |out: std::process::Output| {
        expect_success(&out);
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        (v["nodes"].as_u64().unwrap(), v["samples"].as_u64().unwrap())
    };
    let (one, _) = nodes(plan("1"));
    let (three, _) = nodes(plan("3"));
    assert_ne!(one, three, "more steps per draw grow a different tree");
    let out = plan("0");
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("--extend-steps"), "{err}");
}

#[test]
fn the_widening_and_mixture_flags_reach_the_sampler_and_out_of_range_ones_are_refused() {
    let plan = |widening: &[&str]| {
        silrrt()
            .args(["plan", "--scene", &root("scenes/snake-gap.json")])
            .args(["--planner", "sil-rrt-star", "--backend", "cpu"])
            .args(["--trials", "5", "--json"])
            .args(widening)
            .output()
            .unwrap()
    };
    let runs = |out: std::process::Output| -> Vec<(u64, u64)> {
        expect_success(&out);
        String::from_utf8_lossy(&out.stdout)
            .lines()
            .map(|l| {
                let v: serde_json::Value = serde_json::from_str(l).unwrap();
                (v["samples"].as_u64().unwrap(), v["nodes"].as_u64().unwrap())
            })
            .collect()
    };
    // The snake's trees stall in the gap: how far they widen changes the plans.
    let off = runs(plan(&[
        "--draw",
        "stall-growth=1",
        "--draw",
        "max-widening=1",
    ]));
    let wide = runs(plan(&[
        "--draw",
        "stall-growth=3",
        "--draw",
        "max-widening=1000",
    ]));
    assert_eq!(off.len(), 5);
    assert_ne!(off, wide);
    // The paper's draws (one try, a decoder call per changed input) grow
    // other trees than the default's; spelling the preset out changes
    // nothing, and neither does a change to the value a preset has.
    let default = runs(plan(&[]));
    let paper = runs(plan(&["--draws", "paper"]));
    assert_ne!(default, paper);
    assert_eq!(default, runs(plan(&["--draws", "default"])));
    let by_hand = ["--draw", "free-draw-tries=1", "--draw", "mixture-draws=1"];
    assert_eq!(paper, runs(plan(&by_hand)));
    assert_eq!(
        paper,
        runs(plan(&["--draws", "paper", "--draw", "uniform-mix=0.1"]))
    );
    for (value, key) in [
        ("stall-growth=0.5", "--draw stall-growth"),
        ("max-widening=0", "--draw max-widening"),
        ("uniform-mix=1.5", "--draw uniform-mix"),
        ("mixture-draws=0", "--draw mixture-draws"),
        ("free-draw-tries=1.5", "--draw free-draw-tries"),
        ("tries=3", "expected KEY=VALUE"),
    ] {
        let out = plan(&["--draw", value]);
        assert!(!out.status.success(), "{value} was accepted");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(key), "{err}");
    }
}

#[test]
fn a_sampler_replaces_a_planners_own_and_bad_combinations_are_refused() {
    let plan = |args: &[&str]| {
        silrrt()
            .args(["plan", "--scene", &root("scenes/2d-forest.json"), "--json"])
            .args(["--backend", "cpu"])
            .args(args)
            .output()
            .unwrap()
    };
    let json = |out: std::process::Output| -> serde_json::Value {
        expect_success(&out);
        serde_json::from_str(String::from_utf8_lossy(&out.stdout).trim()).unwrap()
    };
    // A bridge test's tries count as collision checks: the same seed makes
    // other, dearer draws than uniform ones.
    let uniform = json(plan(&["--planner", "birrt-star"]));
    let bridge = json(plan(&["--planner", "birrt-star+bridge"]));
    assert_eq!(bridge["planner"], "birrt-star+bridge");
    assert!(bridge["collision_checks"].as_u64() > uniform["collision_checks"].as_u64());
    let flag = json(plan(&["--planner", "birrt-star", "--sampler", "bridge"]));
    assert_eq!(flag["planner"], "birrt-star+bridge");
    assert_eq!(flag["collision_checks"], bridge["collision_checks"]);
    // BiRRT* with learned draws is SIL-RRT*, plan for plan.
    let sil = json(plan(&["--planner", "sil-rrt-star"]));
    let by_sampler = json(plan(&["--planner", "birrt-star", "--sampler", "learned"]));
    assert_eq!(by_sampler["planner"], "sil-rrt-star");
    assert_eq!(sil["samples"], by_sampler["samples"]);
    assert_eq!(sil["collision_checks"], by_sampler["collision_checks"]);
    let connect = json(plan(&["--planner", "rrt-connect", "--sampler", "learned"]));
    assert_eq!(connect["planner"], "sil-connect");
    assert_eq!(connect["solved"], true);
    for (args, says) in [
        (&["--planner", "rrt+learned"][..], "rrt grows one"),
        (&["--planner", "birrt"][..], "unknown planner `birrt`"),
        (
            &["--planner", "mpnet-nr", "--sampler", "bridge"][..],
            "takes no sampler",
        ),
        (
            &["--planner", "birrt-star+bridge", "--bridge-sigma", "0"][..],
            "--bridge-sigma",
        ),
        (
            &["--planner", "birrt-star", "--model", "x"][..],
            "birrt-star runs no model",
        ),
        (&["--sampler", "gaussian"][..], "gaussian"),
    ] {
        let out = plan(args);
        assert!(!out.status.success(), "{args:?} was accepted");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(says), "{args:?}: {err}");
    }
}

/// The first workspace of the 2D test set (10 scenarios), in `dir`.
fn one_workspace_set(dir: &Path) -> std::path::PathBuf {
    let set = dir.join("2d-test");
    let out = silrrt()
        .args([
            "generate", "--env", "2d", "--set", "test", "--shard", "1/100",
        ])
        .arg("--out")
        .arg(&set)
        .output()
        .unwrap();
    expect_success(&out);
    set
}

fn evaluate(set: &Path, records: &Path, extra: &[&str]) -> std::process::Output {
    silrrt()
        .arg("evaluate")
        .arg("--set")
        .arg(set)
        .args(["--model", &root("assets/models/2d")])
        .args(["--trials", "1", "--backend", "cpu"])
        .arg("--records")
        .arg(records)
        .args(extra)
        .output()
        .unwrap()
}

fn records(path: &Path) -> Vec<serde_json::Value> {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn max_samples_replaces_the_protocol_cap_of_every_planner() {
    let dir = tempfile::tempdir().unwrap();
    let set = one_workspace_set(dir.path());
    let (capped, protocol) = (dir.path().join("capped.json"), dir.path().join("p.json"));
    expect_success(&evaluate(&set, &capped, &["--max-samples", "3"]));
    expect_success(&evaluate(&set, &protocol, &[]));
    let capped = records(&capped);
    let protocol = records(&protocol);
    // 10 scenarios × 3 planners × 1 seed.
    assert_eq!((capped.len(), protocol.len()), (30, 30));
    let samples = |r: &serde_json::Value| r["samples"].as_u64().unwrap();
    assert!(capped.iter().all(|r| samples(r) <= 3));
    // RRT* needs more than 3 draws somewhere in ten problems under the
    // protocol's cap of 200, so the cap really was replaced.
    assert!(protocol.iter().any(|r| samples(r) > 3));
    let solved = |v: &[serde_json::Value]| v.iter().filter(|r| r["solved"] == true).count();
    assert!(solved(&capped) < solved(&protocol));
}

#[test]
fn max_samples_is_refused_at_zero_and_with_update_provenance() {
    let dir = tempfile::tempdir().unwrap();
    let set = one_workspace_set(dir.path());
    let rec = dir.path().join("r.json");
    let zero = evaluate(&set, &rec, &["--max-samples", "0"]);
    assert!(!zero.status.success());
    let err = String::from_utf8_lossy(&zero.stderr);
    assert!(err.contains("--max-samples"), "{err}");

    let provenance = Path::new(&root("assets/models/2d")).join("provenance.json");
    let before = std::fs::read(&provenance).unwrap();
    let both = evaluate(&set, &rec, &["--max-samples", "50", "--update-provenance"]);
    assert!(!both.status.success());
    let err = String::from_utf8_lossy(&both.stderr);
    assert!(err.contains("--update-provenance"), "{err}");
    assert_eq!(std::fs::read(&provenance).unwrap(), before);
    assert!(!rec.exists(), "a refused run writes no records");
}

#[test]
fn certify_writes_checked_paths_resumes_and_evaluate_reports_certified_success() {
    use silrrt::certify::load_certificates;
    use silrrt::planner::validate::validate_path;
    let dir = tempfile::tempdir().unwrap();
    let set_dir = one_workspace_set(dir.path());
    let certify = |extra: &[&str]| {
        silrrt()
            .arg("certify")
            .arg("--set")
            .arg(&set_dir)
            .args(extra)
            .output()
            .unwrap()
    };
    let out = certify(&["--samples", "2000"]);
    expect_success(&out);
    let set = silrrt::generate::ProblemSet::open(&set_dir).unwrap();
    let file = load_certificates(&set, 0).unwrap();
    assert_eq!((file.scenarios.len(), file.max_samples), (10, 2000));
    let mut certified = 0;
    for (j, c) in file.scenarios.iter().enumerate() {
        assert_eq!(c.scenario, j);
        if c.certified {
            certified += 1;
            let scene = set.scene(0, j).unwrap();
            assert!(validate_path(&scene, &c.path, scene.collision_resolution / 2.0).is_ok());
        } else {
            assert!(c.path.is_empty() && c.cost.is_none());
        }
    }
    assert!(certified >= 8, "{certified} of 10 certified");
    // A second run finds the file and does nothing.
    let again = certify(&["--samples", "2000"]);
    expect_success(&again);
    let err = String::from_utf8_lossy(&again.stderr);
    assert!(
        err.contains("0 workspaces certified, 1 already done"),
        "{err}"
    );
    // Evaluate adds success over the certified problems.
    let rec = dir.path().join("r.json");
    let out = evaluate(&set_dir, &rec, &["--max-samples", "50"]);
    expect_success(&out);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("success on certified problems"), "{text}");
    assert!(text.contains("| birrt-star | 10 | "), "{text}");
    // ... and the learned planner paired with BiRRT* on the same plans.
    assert!(text.contains("failures removed"), "{text}");
    assert!(
        text.contains(&format!("| sil-rrt-star | {certified} | ")),
        "{text}"
    );
    // A zero cap is refused, naming the flag.
    let bad = certify(&["--samples", "0"]);
    assert!(!bad.status.success());
    assert!(String::from_utf8_lossy(&bad.stderr).contains("--samples"));
}

#[test]
fn train_takes_several_sets_and_the_head_options_and_the_model_plans() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("a"), dir.path().join("b"));
    for (set, kind) in [(&a, "train"), (&b, "train-hard")] {
        let out = generate("2d", kind, 2, set);
        expect_success(&out);
        expect_success(&quick_demos(set));
    }
    let model = dir.path().join("m");
    let train = |extra: &[&str]| {
        silrrt()
            .args([
                "train",
                "--env",
                "2d",
                "--backend",
                "cpu",
                "--iterations",
                "2",
            ])
            .args(["--batch", "8", "--clouds-per-batch", "2", "--data"])
            .arg(&a)
            .arg("--also-data")
            .arg(&b)
            .arg("--out")
            .arg(&model)
            .args(extra)
            .output()
            .unwrap()
    };
    // A context of no branch nodes is refused by the flag's name, and
    // nothing is written.
    let refused = train(&["--context-nodes", "0"]);
    assert!(!refused.status.success());
    let err = String::from_utf8_lossy(&refused.stderr);
    assert!(err.contains("--context-nodes"), "{err}");
    assert!(!model.exists());
    expect_success(&train(&[
        "--components",
        "3",
        "--local-points",
        "8",
        "--decoder-blocks",
        "1",
        "--context-nodes",
        "2",
        "--width",
        "32",
        "--figure-format",
        "svg",
        "--set-weights",
        "1,3",
    ]));
    // The loss log: a row per iteration, and its curves as a vector figure.
    let csv = std::fs::read_to_string(model.join("losses.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 2, "{csv}");
    let svg = std::fs::read_to_string(model.join("losses.svg")).unwrap();
    let doc = roxmltree::Document::parse(&svg).unwrap();
    let texts: Vec<&str> = doc
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .filter_map(|n| n.text())
        .map(str::trim)
        .collect();
    for want in ["Sampler NLL", "Estimator loss", "Iteration", "Loss"] {
        assert!(texts.contains(&want), "{want} not in {texts:?}");
    }
    let meta: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(model.join("model.json")).unwrap()).unwrap();
    assert_eq!(meta["sampler"]["components"], 3);
    assert_eq!(meta["sampler"]["local_points"], 8);
    assert_eq!(meta["sampler"]["decoder_blocks"], 1);
    assert_eq!(meta["sampler"]["context_nodes"], 2);
    assert_eq!(meta["sampler"]["width"], 32);
    let prov: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(model.join("provenance.json")).unwrap())
            .unwrap();
    assert_eq!(prov["also_data"][0], b.display().to_string());
    assert_eq!(prov["options"]["sampler"]["components"], 3);
    assert_eq!(
        prov["options"]["set_weights"],
        serde_json::json!([1.0, 3.0])
    );
    // The data of both sets: every demonstration of each is in it.
    let demos = |s: &std::path::Path| -> usize {
        (0..2)
            .map(|i| {
                let f = s.join(format!("ws-{i:04}/demos.json"));
                let v: serde_json::Value =
                    serde_json::from_str(&std::fs::read_to_string(f).unwrap()).unwrap();
                v["demos"].as_array().unwrap().len()
            })
            .sum()
    };
    assert_eq!(prov["data_paths"], demos(&a) + demos(&b));
    // The mixture model plans.
    let out = silrrt()
        .args(["plan", "--scene", &root("scenes/2d-forest.json")])
        .args([
            "--planner",
            "sil-rrt-star",
            "--backend",
            "cpu",
            "--json",
            "--model",
        ])
        .arg(&model)
        .output()
        .unwrap();
    expect_success(&out);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["planner"], "sil-rrt-star");
    // Bad options are refused by name.
    let bad = train(&["--components", "0"]);
    assert!(!bad.status.success());
    assert!(String::from_utf8_lossy(&bad.stderr).contains("--components"));
    let bad = train(&["--width", "30"]);
    assert!(!bad.status.success());
    let err = String::from_utf8_lossy(&bad.stderr);
    assert!(err.contains("--width") && err.contains("heads"), "{err}");
    let bad = train(&["--set-weights", "1"]);
    assert!(!bad.status.success());
    let err = String::from_utf8_lossy(&bad.stderr);
    assert!(
        err.contains("--set-weights") && err.contains("2 train sets"),
        "{err}"
    );
    let other = dir.path().join("3d");
    let out = generate("3d", "train", 1, &other);
    expect_success(&out);
    let out = silrrt()
        .args(["train", "--env", "2d", "--iterations", "1", "--data"])
        .arg(&a)
        .arg("--also-data")
        .arg(&other)
        .arg("--out")
        .arg(dir.path().join("x"))
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("3d") && err.contains("--env"), "{err}");
}

#[test]
fn train_fine_tunes_a_model_and_records_what_it_started_from() {
    let dir = tempfile::tempdir().unwrap();
    let set = dir.path().join("train");
    expect_success(&generate("2d", "train", 2, &set));
    expect_success(&quick_demos(&set));
    let train = |out_dir: &std::path::Path, extra: &[&str]| {
        silrrt()
            .args(["train", "--env", "2d", "--backend", "cpu"])
            .args([
                "--iterations",
                "2",
                "--batch",
                "8",
                "--clouds-per-batch",
                "2",
            ])
            .arg("--data")
            .arg(&set)
            .arg("--out")
            .arg(out_dir)
            .args(extra)
            .output()
            .unwrap()
    };
    // A run that must fail: its error message.
    let refused = |out_dir: &std::path::Path, extra: &[&str]| -> String {
        let out = train(out_dir, extra);
        assert!(!out.status.success(), "{extra:?} was not refused");
        String::from_utf8_lossy(&out.stderr).into_owned()
    };
    let base = dir.path().join("base");
    expect_success(&train(&base, &["--components", "2", "--width", "32"]));
    let base_arg = base.display().to_string();
    let tuned_base = dir.path().join("tuned-base");
    expect_success(&train(&tuned_base, &["--init-model", &base_arg]));
    let json = |p: std::path::PathBuf| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
    };
    // The fine-tuned model keeps the base model's architecture, and its
    // provenance names the weights it started from.
    let meta = json(tuned_base.join("model.json"));
    assert_eq!(meta["sampler"]["components"], 2);
    assert_eq!(meta["sampler"]["width"], 32);
    let prov = json(tuned_base.join("provenance.json"));
    assert_eq!(prov["options"]["sampler"]["components"], 2);
    assert_eq!(prov["options"]["init_model"]["path"], base_arg);
    let sum = prov["options"]["init_model"]["checksum_sha256"]
        .as_str()
        .unwrap();
    assert_eq!(sum.len(), 64, "{sum}");
    // The run moved the weights.
    let weights = |d: &std::path::Path| std::fs::read(d.join("sampler.bpk")).unwrap();
    assert_ne!(weights(&tuned_base), weights(&base));
    // A shipped model fine-tunes too, and keeps its architecture.
    let tuned = dir.path().join("tuned");
    let shipped = root("assets/models/2d");
    expect_success(&train(&tuned, &["--init-model", &shipped]));
    let shipped_meta = json(std::path::Path::new(&shipped).join("model.json"));
    assert_eq!(
        json(tuned.join("model.json"))["sampler"],
        shipped_meta["sampler"]
    );
    // --local-points beside --init-model changes only how many points a
    // model that reads them reads: the weights fit, and the run moves them.
    let points = dir.path().join("points");
    expect_success(&train(&points, &["--local-points", "4", "--width", "32"]));
    let (points_arg, fewer) = (points.display().to_string(), dir.path().join("fewer"));
    expect_success(&train(
        &fewer,
        &["--init-model", &points_arg, "--local-points", "2"],
    ));
    assert_eq!(json(fewer.join("model.json"))["sampler"]["local_points"], 2);
    assert_eq!(json(fewer.join("model.json"))["sampler"]["width"], 32);
    let prov = json(fewer.join("provenance.json"));
    assert_eq!(prov["options"]["sampler"]["local_points"], 2);
    assert_eq!(prov["options"]["init_model"]["path"], points_arg);
    assert_ne!(weights(&fewer), weights(&points));
    // Without the flag the model's own count is kept.
    let same = dir.path().join("same");
    expect_success(&train(&same, &["--init-model", &points_arg]));
    assert_eq!(json(same.join("model.json"))["sampler"]["local_points"], 4);
    // A model without local points cannot gain them, nor one drop them.
    for (from, k) in [(&base_arg, "4"), (&points_arg, "0")] {
        let err = refused(
            &dir.path().join("x"),
            &["--init-model", from, "--local-points", k],
        );
        assert!(
            err.contains(from.as_str()) && err.contains("local points"),
            "{err}"
        );
    }
    // Without the flag the model's own count of decoder blocks is kept.
    assert_eq!(
        json(same.join("model.json"))["sampler"]["decoder_blocks"],
        2
    );
    // An architecture flag beside --init-model, a missing model, the output
    // folder itself and a model of another robot are refused by name.
    for flag in [["--components", "4"], ["--decoder-blocks", "1"]] {
        let mut args = vec!["--init-model", base_arg.as_str()];
        args.extend(flag);
        let err = refused(&dir.path().join("x"), &args);
        assert!(
            err.contains("--init-model") && err.contains(flag[0]),
            "{err}"
        );
    }
    let missing = dir.path().join("nowhere").display().to_string();
    let err = refused(&dir.path().join("x"), &["--init-model", &missing]);
    assert!(err.contains("nowhere"), "{err}");
    let err = refused(&base, &["--init-model", &base_arg]);
    assert!(err.contains("--init-model and --out"), "{err}");
    let rigid = root("assets/models/rigid");
    let err = refused(&dir.path().join("x"), &["--init-model", &rigid]);
    assert!(
        err.contains("assets/models/rigid") && err.contains("`2d`"),
        "{err}"
    );
}

#[test]
fn the_paper_faithful_planner_plans_with_its_shipped_model_under_its_own_name() {
    let out = silrrt()
        .args(["plan", "--scene", &root("scenes/2d-forest.json")])
        .args([
            "--planner",
            "sil-rrt-star-paper",
            "--backend",
            "cpu",
            "--json",
        ])
        .output()
        .unwrap();
    expect_success(&out);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["planner"], "sil-rrt-star-paper");
    assert_eq!(v["solved"], true);
}

/// `silrrt import` as a user runs it: both importers write a scene that
/// loads, plans and passes `silrrt check`; bad input exits non-zero naming
/// the file and field, and writes nothing.
#[test]
fn import_writes_scenes_that_plan_and_refuses_bad_input() {
    let dir = tempfile::tempdir().unwrap();
    let tiny = dir.path().join("tiny.json");
    let out = silrrt()
        .args(["import", "omplapp"])
        .arg(root("crates/silrrt-import/tests/data/tiny.cfg"))
        .arg("--out")
        .arg(&tiny)
        .output()
        .unwrap();
    expect_success(&out);
    let notes = String::from_utf8_lossy(&out.stderr);
    assert!(
        notes.contains("note: the robot tiny_robot.dae is not a rectangle"),
        "{notes}"
    );
    let office = dir.path().join("office.json");
    let out = silrrt()
        .args(["import", "ros-map"])
        .arg(root("scenes/maps/office/map.yaml"))
        .arg("--out")
        .arg(&office)
        .output()
        .unwrap();
    expect_success(&out);
    assert!(String::from_utf8_lossy(&out.stderr).contains("merged exactly"));
    for scene in [&tiny, &office] {
        let out = silrrt()
            .args([
                "plan",
                "--planner",
                "rrt-connect",
                "--max-samples",
                "100000",
                "--scene",
            ])
            .arg(scene)
            .output()
            .unwrap();
        expect_success(&out);
        let said = String::from_utf8_lossy(&out.stdout);
        assert!(
            said.contains(": solved, cost"),
            "{}: {said}",
            scene.display()
        );
        expect_success(&silrrt().arg("check").arg(scene).output().unwrap());
    }
    // A robot spec that is not one, and a map without its image.
    let bad = dir.path().join("bad.json");
    let out = silrrt()
        .args(["import", "ros-map"])
        .arg(root("scenes/maps/office/map.yaml"))
        .args(["--robot", "tank", "--out"])
        .arg(&bad)
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("--robot"));
    std::fs::write(dir.path().join("map.yaml"), "image: gone.pgm\nresolution: 0.1\norigin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.2\n").unwrap();
    let out = silrrt()
        .args(["import", "ros-map"])
        .arg(dir.path().join("map.yaml"))
        .arg("--out")
        .arg(&bad)
        .output()
        .unwrap();
    assert!(!out.status.success());
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(
        e.contains("map.yaml: image: cannot read") && e.contains("gone.pgm"),
        "{e}"
    );
    assert!(!bad.exists());
}

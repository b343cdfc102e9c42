//! `silrrt bench` as a user runs it: records, table, figure, resume, and
//! reproducibility.

use silrrt::eval::csv::from_csv;
use std::process::Command;

fn bench(sets: &std::path::Path, out: &std::path::Path, planners: &str) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_silrrt"))
        .args(["bench", "--env", "2d", "--set", "test", "--workspaces", "1"])
        .args(["--trials", "2", "--planners", planners])
        .arg("--sets")
        .arg(sets)
        // No models here: learned planners are listed as absent.
        .arg("--models")
        .arg(sets.join("no-models"))
        .arg("--out")
        .arg(out)
        .output()
        .unwrap()
}

#[test]
fn bench_writes_records_table_and_figure_and_resumes() {
    let dir = tempfile::tempdir().unwrap();
    let (sets, out) = (dir.path().join("sets"), dir.path().join("out"));
    let run = bench(&sets, &out, "rrt-star,birrt-star,sil-rrt-star");
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let csv = std::fs::read_to_string(out.join("2d/records.csv")).unwrap();
    let (records, bad) = from_csv(&csv);
    // 1 workspace × 10 scenarios × 2 planners × 2 seeds.
    assert_eq!((records.len(), bad), (40, 0));
    let table = std::fs::read_to_string(out.join("table.md")).unwrap();
    assert!(table.contains("| rrt-star | 20 |"), "{table}");
    assert!(
        table.contains("| sil-rrt-star | absent: no model at"),
        "absent planners are listed as absent"
    );
    let png = image::open(out.join("success-vs-budget.png")).unwrap();
    assert_eq!(png.width(), silrrt::render::chart::PANEL.0);
    assert!(image::open(out.join("success-vs-time.png")).is_ok());

    // A second run finds every plan done and adds nothing.
    let again = bench(&sets, &out, "rrt-star,birrt-star");
    assert!(again.status.success());
    assert!(String::from_utf8_lossy(&again.stderr).contains("40 already done"));
    assert_eq!(
        std::fs::read_to_string(out.join("2d/records.csv")).unwrap(),
        csv
    );

    // The same seeds give the same samples and costs in a fresh run.
    let out2 = dir.path().join("out2");
    assert!(bench(&sets, &out2, "rrt-star,birrt-star").status.success());
    let (fresh, _) = from_csv(&std::fs::read_to_string(out2.join("2d/records.csv")).unwrap());
    let key = |r: &silrrt::eval::PlanRecord| {
        (
            r.planner.clone(),
            r.scenario,
            r.seed,
            r.samples,
            r.cost.to_bits(),
        )
    };
    let mut a: Vec<_> = records.iter().map(key).collect();
    let mut b: Vec<_> = fresh.iter().map(key).collect();
    a.sort();
    b.sort();
    assert_eq!(a, b);
}

#[test]
fn bench_resumes_after_a_cut_records_file() {
    let dir = tempfile::tempdir().unwrap();
    let (sets, out) = (dir.path().join("sets"), dir.path().join("out"));
    assert!(bench(&sets, &out, "rrt-star").status.success());
    let path = out.join("2d/records.csv");
    let csv = std::fs::read_to_string(&path).unwrap();
    // Keep the header and 5 records, and half of a sixth line: as after a kill.
    let lines: Vec<&str> = csv.lines().collect();
    let cut = format!("{}\n{}", lines[..6].join("\n"), &lines[6][..10]);
    std::fs::write(&path, cut).unwrap();
    let run = bench(&sets, &out, "rrt-star");
    assert!(run.status.success());
    let err = String::from_utf8_lossy(&run.stderr);
    assert!(
        err.contains("5 already done") && err.contains("1 unreadable"),
        "{err}"
    );
    let (records, bad) = from_csv(&std::fs::read_to_string(&path).unwrap());
    assert_eq!((records.len(), bad), (20, 0));
}

#[test]
fn bench_on_the_clock_times_every_planner_against_rrt_connect() {
    let dir = tempfile::tempdir().unwrap();
    let (sets, out) = (dir.path().join("sets"), dir.path().join("out"));
    let models = concat!(env!("CARGO_MANIFEST_DIR"), "/assets/models");
    let run = Command::new(env!("CARGO_BIN_EXE_silrrt"))
        .args(["bench", "--env", "2d", "--set", "test", "--workspaces", "1"])
        .args([
            "--trials",
            "2",
            "--planners",
            "rrt-connect,sil-connect,birrt-star",
        ])
        .args([
            "--time-limit-ms",
            "200",
            "--backend",
            "cpu",
            "--models",
            models,
        ])
        .arg("--sets")
        .arg(&sets)
        .arg("--out")
        .arg(&out)
        .arg("--ompl-log")
        .arg(out.join("ompl"))
        .output()
        .unwrap();
    assert_ran(&run);
    // Single query by default on the clock, in a file of its own.
    let csv = std::fs::read_to_string(out.join("2d/records-time-200ms-single.csv")).unwrap();
    let (records, bad) = from_csv(&csv);
    assert_eq!((records.len(), bad), (60, 0));
    // No sample cap: BiRRT* is not stopped at the protocol's 200.
    assert!(records.iter().all(|r| r.solved || r.time_ms >= 200.0));
    assert!(records.iter().all(|r| r.time_ms < 10_000.0));
    let table = std::fs::read_to_string(out.join("table.md")).unwrap();
    assert!(
        table.contains("On the clock (200 ms per plan, single query"),
        "{table}"
    );
    assert!(
        table.contains("| ≤ 1 ms | ≤ 3 ms | ≤ 10 ms | ≤ 30 ms | ≤ 100 ms |"),
        "{table}"
    );
    assert!(table.contains("Against rrt-connect"), "{table}");
    assert!(table.contains("| sil-connect | "), "{table}");
    // Where RRT-Connect solves within sil-connect's uniform draws, sil-connect
    // plans as RRT-Connect does and never runs the network.
    let uniform_first = silrrt::planner::bidir::SIL_CONNECT_UNIFORM_FIRST_2D;
    let find = |name: &str, r: &silrrt::eval::PlanRecord| {
        records
            .iter()
            .find(|o| o.planner == name && (o.scenario, o.seed) == (r.scenario, r.seed))
            .unwrap()
    };
    let mut same = 0;
    for r in records.iter().filter(|r| r.planner == "rrt-connect") {
        if r.solved && r.samples <= uniform_first {
            let s = find("sil-connect", r);
            assert_eq!((s.samples, s.cost.to_bits()), (r.samples, r.cost.to_bits()));
            assert_eq!(s.decodes, 0);
            same += 1;
        }
    }
    assert!(same >= 10, "{same}");
    let log = std::fs::read_to_string(out.join("ompl/2d.log")).unwrap();
    assert!(log.contains("time limit REAL"), "{log}");
    assert!(log.contains("\n0.2 seconds per run\n"), "{log}");
    // A bad limit is refused by name.
    let bad = Command::new(env!("CARGO_BIN_EXE_silrrt"))
        .args(["bench", "--env", "2d", "--time-limit-ms=0"])
        .output()
        .unwrap();
    assert!(!bad.status.success());
    assert!(String::from_utf8_lossy(&bad.stderr).contains("--time-limit-ms"));
}

/// OMPL's own parser of benchmark logs: `$OMPL_BENCHMARK_STATISTICS`, or
/// Debian's (`ompl-demos`). `.ci/run` provides it and sets
/// `SILRRT_REQUIRE_OMPL_STATISTICS`, so that there a missing script fails.
fn ompl_statistics_script() -> Option<std::path::PathBuf> {
    let script = std::env::var_os("OMPL_BENCHMARK_STATISTICS")
        .map(std::path::PathBuf::from)
        .or_else(|| Some("/usr/bin/ompl_benchmark_statistics".into()))
        .filter(|p| p.is_file());
    if script.is_none() {
        assert!(
            std::env::var_os("SILRRT_REQUIRE_OMPL_STATISTICS").is_none(),
            "ompl_benchmark_statistics not found (set OMPL_BENCHMARK_STATISTICS)"
        );
        eprintln!("skipped: no ompl_benchmark_statistics on this machine");
    }
    script
}

/// Fails with the command's output unless it exited with success.
fn assert_ran(out: &std::process::Output) {
    assert!(
        out.status.success(),
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}

/// Runs `silrrt bench` on the 2D test set with `args`, writing its OMPL log
/// under `out/ompl`, then OMPL's script on that log into `db`, and returns
/// what the Python `query` (given the database's path) prints as JSON.
fn bench_into_database(
    script: &std::path::Path,
    sets: &std::path::Path,
    out: &std::path::Path,
    args: &[&str],
    query: &str,
) -> serde_json::Value {
    let run = Command::new(env!("CARGO_BIN_EXE_silrrt"))
        .args(["bench", "--env", "2d", "--set", "test"])
        .args(args)
        .arg("--sets")
        .arg(sets)
        .arg("--out")
        .arg(out)
        .arg("--ompl-log")
        .arg(out.join("ompl"))
        .output()
        .unwrap();
    assert_ran(&run);
    let db = out.join("bench.db");
    let parsed = Command::new("python3")
        .arg(script)
        .arg(out.join("ompl/2d.log"))
        .arg("-d")
        .arg(&db)
        .output()
        .unwrap();
    assert_ran(&parsed);
    let read = Command::new("python3")
        .args(["-c", query])
        .arg(&db)
        .output()
        .unwrap();
    assert_ran(&read);
    serde_json::from_slice(&read.stdout).unwrap()
}

#[test]
fn ompls_script_turns_the_benchmark_logs_into_a_planner_arena_database() {
    let Some(script) = ompl_statistics_script() else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let (sets, out) = (dir.path().join("sets"), dir.path().join("out"));
    // Read the database back with Python's sqlite3: one JSON row per run.
    let query = r#"
import json, sqlite3, sys
c = sqlite3.connect(sys.argv[1]).cursor()
print(json.dumps({
  "experiments": c.execute("select name, runcount, environment, problems, seeds from experiments").fetchall(),
  "runs": c.execute("select p.name, r.workspace, r.scenario, r.seed, r.time, r.solved, r.solution_length, r.samples, r.collision_checks, r.graph_states, r.correct_solution from runs r join plannerConfigs p on r.plannerid = p.id").fetchall(),
}))
"#;
    let args = [
        "--workspaces",
        "2",
        "--trials",
        "2",
        "--planners",
        "birrt-star,rrt-connect",
    ];
    let v = bench_into_database(&script, &sets, &out, &args, query);
    // 2 workspaces × 10 scenarios × 2 seeds per planner.
    assert_eq!(
        v["experiments"],
        serde_json::json!([["silrrt-2d-test", 40, "2d", 20, 2]])
    );
    let (records, _) = from_csv(&std::fs::read_to_string(out.join("2d/records.csv")).unwrap());
    let runs = v["runs"].as_array().unwrap();
    assert_eq!((runs.len(), records.len()), (80, 80));
    for row in runs {
        let r = records
            .iter()
            .find(|r| {
                r.planner == row[0]
                    && r.workspace as u64 == row[1]
                    && r.scenario as u64 == row[2]
                    && r.seed == row[3]
            })
            .unwrap_or_else(|| panic!("no record for {row}"));
        assert!((row[4].as_f64().unwrap() - r.time_ms / 1e3).abs() < 1e-12);
        assert_eq!(row[5], r.solved as u8);
        assert_eq!(row[7], r.samples as u64);
        assert_eq!(row[8], r.collision_checks);
        assert_eq!(row[9], r.nodes as u64);
        if r.solved {
            assert!((row[6].as_f64().unwrap() - r.cost).abs() < 1e-9);
            // Every solved path passes the validator.
            assert_eq!(row[10], 1, "{row}");
        } else {
            assert!(row[6].is_null() && row[10].is_null(), "{row}");
        }
    }

    // Anytime runs: their cost over time becomes the progress table.
    let anytime_out = dir.path().join("anytime");
    let query = r#"
import json, sqlite3, sys
c = sqlite3.connect(sys.argv[1]).cursor()
print(json.dumps({
  "solved": c.execute("select count(*) from runs where solved = 1").fetchone()[0],
  "progress": c.execute("select runid, time, best_cost from progress order by runid, time").fetchall(),
}))
"#;
    let args = [
        "--workspaces",
        "1",
        "--trials",
        "1",
        "--planners",
        "birrt-star",
        "--anytime",
    ];
    let v = bench_into_database(&script, &sets, &anytime_out, &args, query);
    let progress = v["progress"].as_array().unwrap();
    let runs: std::collections::BTreeSet<u64> =
        progress.iter().map(|p| p[0].as_u64().unwrap()).collect();
    assert_eq!(runs.len() as u64, v["solved"].as_u64().unwrap());
    // Refinement finds more than one solution somewhere in 10 problems.
    assert!(progress.len() > runs.len(), "{progress:?}");
    for w in progress.windows(2) {
        if w[0][0] == w[1][0] {
            assert!(w[1][1].as_f64() > w[0][1].as_f64(), "time goes forward");
            assert!(
                w[1][2].as_f64() < w[0][2].as_f64(),
                "each new best is lower"
            );
        }
    }
}

/// `silrrt bench --scenes`: scene files, a folder of them, on the clock;
/// one row per scene and planner, the validator's count, and a clear error
/// for a path that is not there.
#[test]
fn bench_on_scene_files_reports_each_scene() {
    let dir = tempfile::tempdir().unwrap();
    let root = env!("CARGO_MANIFEST_DIR");
    let run = Command::new(env!("CARGO_BIN_EXE_silrrt"))
        .arg("bench")
        .arg("--scenes")
        .arg(format!("{root}/scenes/maps,{root}/scenes/2d-polygons.json"))
        .args(["--planners", "rrt-connect,birrt-star", "--trials", "2"])
        .args(["--time-limit-ms", "500", "--backend", "cpu", "--out"])
        .arg(dir.path())
        .output()
        .unwrap();
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let table = std::fs::read_to_string(dir.path().join("table.md")).unwrap();
    assert!(
        table.contains("3 scenes × 2 seeds, 500 ms per plan"),
        "{table}"
    );
    assert!(table.contains("0 solved paths rejected"), "{table}");
    for scene in ["office", "warehouse", "2d-polygons"] {
        for planner in ["rrt-connect", "birrt-star"] {
            let row = format!("| {scene} | {planner} | 2 |");
            assert!(table.contains(&row), "no {row} in\n{table}");
        }
    }
    let records = std::fs::read_to_string(dir.path().join("records-scenes.csv")).unwrap();
    let (records, bad) = from_csv(&records);
    assert_eq!((records.len(), bad), (12, 0));
    let missing = Command::new(env!("CARGO_BIN_EXE_silrrt"))
        .args(["bench", "--scenes", "no/such/folder", "--out"])
        .arg(dir.path())
        .output()
        .unwrap();
    assert!(!missing.status.success());
    assert!(
        String::from_utf8_lossy(&missing.stderr).contains("no/such/folder is no file or folder")
    );
    // The flags are checked as they are for the test sets.
    let zero_cap = Command::new(env!("CARGO_BIN_EXE_silrrt"))
        .arg("bench")
        .arg("--scenes")
        .arg(format!("{root}/scenes/2d-polygons.json"))
        .args(["--max-samples", "0", "--out"])
        .arg(dir.path())
        .output()
        .unwrap();
    assert!(!zero_cap.status.success());
    assert!(String::from_utf8_lossy(&zero_cap.stderr).contains("--max-samples must be at least 1"));
}

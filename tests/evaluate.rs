//! `silrrt evaluate` as a user runs it: the table, the per-plan records, and
//! the `--max-samples` study of success against the budget.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn silrrt() -> Command {
    Command::new(env!("CARGO_BIN_EXE_silrrt"))
}

fn model_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/models/2d")
}

fn expect_success(out: &Output) {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// The first workspace of the 2D test set (10 scenarios), in `dir`.
fn one_workspace_set(dir: &Path) -> PathBuf {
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

fn evaluate(set: &Path, records: &Path, extra: &[&str]) -> Output {
    silrrt()
        .arg("evaluate")
        .arg("--set")
        .arg(set)
        .arg("--model")
        .arg(model_dir())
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

    let provenance = model_dir().join("provenance.json");
    let before = std::fs::read(&provenance).unwrap();
    let both = evaluate(&set, &rec, &["--max-samples", "50", "--update-provenance"]);
    assert!(!both.status.success());
    let err = String::from_utf8_lossy(&both.stderr);
    assert!(err.contains("--update-provenance"), "{err}");
    assert_eq!(std::fs::read(&provenance).unwrap(), before);
    assert!(!rec.exists(), "a refused run writes no records");
}

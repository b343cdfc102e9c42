//! `silrrt dagger` end to end on a tiny set: rounds label the problems the
//! model fails or finds slow with validated expert paths, fine-tune on them,
//! write a loadable model with provenance, and a rerun resumes instead of
//! planning again.

mod common;

use silrrt::model::Models;
use silrrt::planner::validate::validate_path;
use silrrt::train::dagger::RoundLabels;
use std::process::Command;

fn dagger(
    rounds: &str,
    model: &std::path::Path,
    data: &std::path::Path,
    out: &std::path::Path,
) -> Command {
    let mut c = common::fine_tune_command("dagger", model, data, out);
    c.args(["--rounds", rounds])
        .args(["--problems", "6", "--iterations", "3", "--batch", "8"])
        .args(["--clouds-per-batch", "2", "--expert-samples", "600"])
        // Every solved problem counts as slow, so that labels are made.
        .args(["--slow-samples", "0"]);
    c
}

#[test]
fn rounds_label_hard_problems_fine_tune_and_resume() {
    let dir = tempfile::tempdir().unwrap();
    // A base model whose architecture is not the flags' defaults.
    let set = common::tiny_train_set(dir.path());
    let sampler = silrrt::model::ModelMeta::for_env(set.manifest.env)
        .sampler
        .with_components(2)
        .with_local_points(4)
        .with_decoder_blocks(1);
    let architecture = silrrt::train::TrainOptions {
        sampler: Some(sampler),
        ..common::tiny_training()
    };
    let base = common::tiny_model(&set, dir.path(), architecture);
    let out = dir.path().join("dagger-model");
    let run = dagger("2", &base, &set.dir, &out)
        .args(["--set-weights", "1"])
        .output()
        .unwrap();
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );

    // Each round's labels: validated expert paths of the set's own problems.
    let mut labelled = 0;
    for round in 1..=2 {
        let text =
            std::fs::read_to_string(out.join(format!("dagger/labels-{round}.json"))).unwrap();
        let labels: RoundLabels = serde_json::from_str(&text).unwrap();
        assert_eq!(labels.round, round);
        assert_eq!(labels.tried, 6, "the tiny set has 6 problems");
        for l in &labels.labels {
            let scene = set.scene(l.workspace, l.scenario).unwrap();
            let res = scene.collision_resolution / 2.0;
            validate_path(&scene, &l.path, res).unwrap();
            assert!(l.cost > 0.0);
        }
        labelled += labels.labels.len();
        assert!(
            out.join(format!("dagger/round-{round}/round.json"))
                .exists()
        );
    }
    assert!(labelled > 0, "no problem was labelled");
    let m = Models::load(&out, &silrrt::model::BackendKind::Cpu.device()).unwrap();
    assert_eq!(m.meta.env, silrrt::generate::Env::TwoD);
    let prov: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("provenance.json")).unwrap())
            .unwrap();
    assert_eq!(prov["report"]["rounds"].as_array().unwrap().len(), 2);
    assert!(prov["command"].as_str().unwrap().contains("dagger"));
    assert_eq!(
        prov["options"]["train"]["set_weights"],
        serde_json::json!([1.0])
    );
    // The recorded training options are the base model's architecture.
    let train = &prov["options"]["train"]["sampler"];
    assert_eq!(train["components"], 2);
    assert_eq!(train["local_points"], 4);
    assert_eq!(train["decoder_blocks"], 1);
    assert_eq!(m.meta.sampler.components, 2);

    // Interrupt round 2 after its labels: a rerun trains it again but does
    // not plan again (its labels file is kept byte for byte).
    let labels2 = out.join("dagger/labels-2.json");
    let before = std::fs::read(&labels2).unwrap();
    std::fs::remove_file(out.join("dagger/round-2/round.json")).unwrap();
    let again = dagger("2", &base, &set.dir, &out).output().unwrap();
    assert!(
        again.status.success(),
        "{}",
        String::from_utf8_lossy(&again.stderr)
    );
    let log = String::from_utf8_lossy(&again.stderr);
    assert!(
        !log.contains("round 2: SIL-RRT* on"),
        "round 2 planned again:\n{log}"
    );
    assert!(log.contains("round 2: SIL-RRT* solved"), "{log}");
    assert_eq!(std::fs::read(&labels2).unwrap(), before);
    assert!(out.join("dagger/round-2/round.json").exists());

    // Bad input is refused by name.
    let bad = dagger("0", &base, &set.dir, &out).output().unwrap();
    assert!(!bad.status.success());
    let err = String::from_utf8_lossy(&bad.stderr);
    assert!(
        err.contains("--rounds") && err.contains("positive"),
        "{err}"
    );
}

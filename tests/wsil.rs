//! `silrrt wsil` end to end: a short run on a tiny set writes a loadable
//! model, its provenance and a Rerun stream with the documented entities on
//! the `iteration` timeline, and resumes after a kill.

mod common;

use silrrt::generate::{Env, ProblemSet};
use silrrt::model::Models;
use std::process::Command;

/// `silrrt wsil --env 2d --backend cpu` on these folders; tests add the rest.
fn wsil_command(model: &std::path::Path, data: &std::path::Path, out: &std::path::Path) -> Command {
    common::fine_tune_command("wsil", model, data, out)
}

#[test]
fn a_short_wsil_run_writes_a_model_and_a_rerun_stream() {
    let dir = tempfile::tempdir().unwrap();
    let (data, base) = common::tiny_set_and_model(dir.path());
    let out = dir.path().join("tuned");
    let rrd = dir.path().join("wsil.rrd");
    let run = wsil_command(&base, &data, &out)
        .args([
            "--iterations",
            "6",
            "--batch",
            "8",
            "--clouds-per-batch",
            "2",
        ])
        .args([
            "--k-every",
            "2",
            "--log-episode-every",
            "2",
            "--buffer",
            "8",
            "--waypoint-spacing",
            "2",
            "--augment-symmetry",
            "--collect-free-draw-tries",
            "3",
        ])
        .arg("--record")
        .arg(&rrd)
        .output()
        .unwrap();
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let m = Models::load(&out, &burn::tensor::Device::flex()).unwrap();
    assert_eq!(m.meta.env, Env::TwoD);
    let prov: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("provenance.json")).unwrap())
            .unwrap();
    assert_eq!(prov["options"]["k_start"], 8.0);
    assert_eq!(prov["options"]["waypoint_spacing"], 2.0);
    assert_eq!(prov["options"]["augment_symmetry"], true);
    assert_eq!(prov["options"]["collect_extend_steps"], 1);
    assert_eq!(prov["options"]["collect_free_draw_tries"], 3);
    assert_eq!(prov["report"]["iterations"], 6);
    // The loss log and its curves: one row per iteration, a parsable SVG.
    let csv = std::fs::read_to_string(out.join("losses.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 6, "{csv}");
    assert!(csv.starts_with("iteration,sampler_loss,estimator_loss\n1,"));
    assert!(out.join("losses.png").exists());
    let stats = silrrt::record::readback::read_rrd(&rrd).unwrap();
    let all: Vec<i64> = (0..6).collect();
    for path in [
        "wsil/loss/sampler",
        "wsil/loss/estimator",
        "wsil/epsilon",
        "wsil/k",
    ] {
        assert_eq!(stats.times_of(path, "iteration"), all, "{path}: {stats:?}");
    }
    assert_eq!(stats.times_of("wsil/weights", "iteration"), all);
    assert_eq!(
        stats.times_of("wsil/buffer/cost_real_vs_est", "iteration"),
        vec![0]
    );
    // Episodes 0, 2 and 4 are drawn in full.
    let drawn = stats.times_of("wsil/episode/scene/obstacles/boxes", "iteration");
    assert_eq!(drawn, vec![0, 2, 4], "{stats:?}");
    assert!(stats.has("wsil/episode/search/forward_tree"));
}

#[test]
fn wsil_refuses_a_negative_waypoint_spacing() {
    let dir = tempfile::tempdir().unwrap();
    let (data, base) = common::tiny_set_and_model(dir.path());
    let run = wsil_command(&base, &data, &dir.path().join("x"))
        .args(["--iterations", "2", "--waypoint-spacing=-1"])
        .output()
        .unwrap();
    assert!(!run.status.success());
    let err = String::from_utf8_lossy(&run.stderr);
    assert!(err.contains("--waypoint-spacing must be"), "{err}");
    assert!(!dir.path().join("x").join("sampler.bpk").exists());
}

#[test]
fn wsil_refuses_a_model_of_another_environment() {
    let dir = tempfile::tempdir().unwrap();
    let (data, _) = common::tiny_set_and_model(dir.path());
    let other = std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/assets/models/3d"));
    let run = wsil_command(other, &data, &dir.path().join("x"))
        .args(["--iterations", "2"])
        .output()
        .unwrap();
    assert!(!run.status.success());
    let err = String::from_utf8_lossy(&run.stderr);
    assert!(
        err.contains("assets/models/3d") && err.contains("3d"),
        "{err}"
    );
}

#[test]
fn wsil_resumes_from_its_checkpoint() {
    use silrrt::train::wsil::{WsilOptions, WsilTick, wsil};
    let dir = tempfile::tempdir().unwrap();
    let (data, base) = common::tiny_set_and_model(dir.path());
    let set = ProblemSet::open(&data).unwrap();
    let out = dir.path().join("tuned");
    let opts = WsilOptions {
        iterations: 4,
        batch: 8,
        clouds_per_batch: 2,
        checkpoint_every: 2,
        buffer: 10,
        ..WsilOptions::default()
    };
    let killed = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        let mut stop = |t: WsilTick| {
            if t.iteration == 3 {
                panic!("simulated kill");
            }
        };
        wsil(&set, &base, &out, &opts, &mut stop)
    }));
    assert!(killed.is_err());
    assert!(out.join("checkpoint/buffer.json").is_file());
    let mut seen = Vec::new();
    let mut log = |t: WsilTick| {
        assert!(t.sampler_loss.is_finite() && t.estimator_loss.is_finite());
        seen.push(t.iteration);
    };
    let report = wsil(&set, &base, &out, &opts, &mut log).unwrap();
    assert!(report.resumed);
    assert_eq!(seen, vec![3, 4]);
    let episodes = report.episodes;
    assert_eq!(
        episodes.rrt + episodes.sil,
        4,
        "episodes survive the resume"
    );
    assert!(!out.join("checkpoint").exists());
}

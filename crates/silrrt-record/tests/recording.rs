//! A recording written to a `.rrd` file and read back: a scene and a
//! search as `silrrt record` and the workbench log them, and a WSIL run's
//! frames on the `iteration` timeline, all from plain data.

use silrrt_core::planner::replay::SearchSnapshot;
use silrrt_core::planner::{PlanSettings, bidir, plan_uniform};
use silrrt_core::scene::Scene;
use silrrt_record::wsil::{EpisodeFrame, WsilFrame, WsilRecording, entities};
use silrrt_record::{Recorder, Sink, readback, search};

fn forest() -> Scene {
    Scene::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenes/2d-forest.json"
    ))
    .unwrap()
}

#[test]
fn a_search_and_a_wsil_run_read_back_with_their_entities_and_steps() {
    let dir = tempfile::tempdir().unwrap();
    let rrd = dir.path().join("run.rrd");
    let rec = Recorder::open("silrrt-test", Some(&Sink::File(rrd.clone()))).unwrap();
    let scene = forest();
    let settings = PlanSettings {
        record_events: true,
        ..PlanSettings::default()
    };
    let out = plan_uniform(&scene, &bidir::BiRrtStar, &settings);
    assert!(out.solved);
    search::log_scene(&rec, "scene", &scene, true);
    let snap = SearchSnapshot::after_all(scene.start, scene.goal, &out.events);
    search::log_snapshot(&rec, "search", &scene, &snap);
    search::log_path(&rec, "search", &scene, &out.path);

    let mut wsil = WsilRecording::new(&rec, 2);
    let weights = [0.1f32, 0.5, 0.9];
    let costs = [(20.0f32, 22.0f32), (30.0, 29.0)];
    for iteration in 1..=4 {
        let keep = wsil.wants_episode(iteration - 1);
        wsil.log(WsilFrame {
            iteration,
            epsilon: 0.5,
            k: 1.0,
            sampler_loss: 1.0 / iteration as f64,
            estimator_loss: 2.0,
            batch_weights: &weights,
            buffer_len: 10 * iteration,
            batch_costs: &costs,
            episode: keep.then_some(EpisodeFrame {
                scene: &scene,
                outcome: &out,
                weight: Some(0.7),
            }),
        });
    }
    let written = rec.finish().unwrap().expect("a file recording");
    assert_eq!(written, rrd);

    let stats = readback::read_rrd(&rrd).unwrap();
    for path in [
        "scene/obstacles/boxes",
        "search/forward_tree",
        "search/path",
        entities::EPSILON,
        entities::BUFFER_LEN,
        entities::WEIGHTS,
    ] {
        assert!(stats.has(path), "{path}: {stats:?}");
    }
    // One loss per iteration, on steps 0..3; episodes at iterations 0 and 2.
    let loss = format!("{}/sampler", entities::LOSS);
    assert_eq!(stats.times_of(&loss, "iteration"), vec![0, 1, 2, 3]);
    let episode = format!("{}/weight", entities::EPISODE);
    assert_eq!(stats.times_of(&episode, "iteration"), vec![0, 2]);
}

#[test]
fn a_disabled_recorder_writes_nothing_and_wants_no_episode() {
    let rec = Recorder::disabled();
    let wsil = WsilRecording::new(&rec, 1);
    assert!(!wsil.wants_episode(0));
    assert_eq!(rec.finish().unwrap(), None);
}

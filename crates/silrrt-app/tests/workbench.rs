//! The workbench without a window: its panel laid out headlessly over
//! several states, the keys, the Rerun stream, and a short WSIL session in
//! its view. The window itself (Xvfb, lavapipe) is tested through the
//! binary, in the repository's `tests/workbench.rs`.

use silrrt_app::edit::Edit;
use silrrt_app::panel::run_headless;
use silrrt_app::{App, Workbench};
use std::path::Path;

fn root(p: &str) -> String {
    format!("{}/../../{p}", env!("CARGO_MANIFEST_DIR"))
}

fn app(scene: &str) -> App {
    App::new(Workbench::open(Path::new(&root(scene))).unwrap())
}

fn input() -> egui::RawInput {
    egui::RawInput {
        screen_rect: Some(egui::Rect::from_min_size(
            egui::Pos2::ZERO,
            egui::vec2(1280.0, 800.0),
        )),
        ..Default::default()
    }
}

#[test]
fn the_panel_lays_out_for_2d_3d_invalid_and_replaying_states() {
    for scene in [
        "scenes/2d-two-rooms.json",
        "scenes/3d-window.json",
        "scenes/rigid-slot.json",
        "scenes/snake-gap.json",
    ] {
        let mut a = app(scene);
        let out = run_headless(&mut a, input());
        assert!(!out.shapes.is_empty(), "{scene}: nothing drawn");
        assert!(
            a.canvas_px[0] > 100 && a.canvas_px[1] > 100,
            "{scene}: {:?}",
            a.canvas_px
        );
        // Replaying.
        a.workbench.step();
        assert!(
            a.workbench.replay.is_some(),
            "{scene}: {:?}",
            a.workbench.status
        );
        run_headless(&mut a, input());
        // An invalid start.
        let c = silrrt_app::edit::center_of(&a.workbench.parts().obstacles[0]);
        let mut q = a.workbench.parts().start;
        q[0] = c[0];
        q[1] = c[1];
        if a.workbench.parts().robot.workspace_dims() == 3 {
            q[2] = c[2];
        }
        a.workbench.apply(&Edit::SetStart(q)).unwrap();
        assert!(a.workbench.flags().start.is_some(), "{scene}");
        run_headless(&mut a, input());
        // The help overlay.
        a.workbench.show_help = true;
        run_headless(&mut a, input());
    }
}

#[test]
fn messages_and_a_selection_leave_the_panel_sections_where_they_were() {
    use silrrt_app::edit::Selection;
    let mut a = app("scenes/2d-forest.json");
    run_headless(&mut a, input());
    let before = a.section_tops.clone();
    assert_eq!(before.len(), 8, "{before:?}");
    assert!(before.windows(2).all(|w| w[0].1 < w[1].1), "{before:?}");
    // A message appears and an obstacle is selected: its details show.
    a.workbench
        .say("a long message that used to push the panel down", true);
    a.workbench.selection = Selection::Obstacle(0);
    run_headless(&mut a, input());
    assert_eq!(a.section_tops, before);
    // A box's details (three rows) and a ball's (two) take the same place.
    let ball = a
        .workbench
        .parts()
        .obstacles
        .iter()
        .position(|o| matches!(o, silrrt_core::geometry::Obstacle::Ball2d { .. }))
        .expect("2d-forest has a ball");
    a.workbench.selection = Selection::Obstacle(ball);
    run_headless(&mut a, input());
    assert_eq!(a.section_tops, before);
}

/// One frame in which `key` is pressed with `modifiers`.
fn press(a: &mut App, key: egui::Key, modifiers: egui::Modifiers) {
    let mut i = input();
    i.events.push(egui::Event::Key {
        key,
        physical_key: None,
        pressed: true,
        repeat: false,
        modifiers,
    });
    run_headless(a, i);
}

#[test]
fn space_key_runs_the_planner_and_ctrl_z_undoes() {
    let mut a = app("scenes/2d-forest.json");
    press(&mut a, egui::Key::Space, egui::Modifiers::NONE);
    assert!(a.workbench.replay.as_ref().is_some_and(|r| r.playing));
    let n = a.workbench.parts().obstacles.len();
    press(&mut a, egui::Key::B, egui::Modifiers::NONE);
    assert_eq!(a.workbench.parts().obstacles.len(), n + 1, "B adds a box");
    press(&mut a, egui::Key::Z, egui::Modifiers::COMMAND);
    assert_eq!(a.workbench.parts().obstacles.len(), n, "Ctrl+Z undoes it");
}

#[test]
fn streaming_logs_the_scene_and_the_growing_search() {
    let dir = tempfile::tempdir().unwrap();
    let rrd = dir.path().join("screen.rrd");
    let mut a = app("scenes/2d-forest.json");
    a.start_stream(&silrrt_record::Sink::File(rrd.clone()));
    assert!(a.rerun.is_some(), "{:?}", a.workbench.status);
    a.stream();
    a.workbench.step();
    a.stream();
    a.workbench.replay.as_mut().unwrap().finish();
    a.workbench.dirty = true;
    a.stream();
    a.stop_stream();
    let stats = silrrt_record::readback::read_rrd(&rrd).unwrap();
    for path in [
        "scene/obstacles/boxes",
        "search/forward_tree",
        "search/path",
    ] {
        assert!(stats.has(path), "{path}: {stats:?}");
    }
    let samples = stats.times_of("search/forward_tree", "sample");
    assert!(
        samples.len() >= 2 && samples.windows(2).all(|w| w[0] < w[1]),
        "{samples:?}"
    );
}

#[test]
fn the_wsil_view_runs_a_short_session_and_lists_its_episodes() {
    use silrrt_core::demos::{DemoOptions, run_demos};
    use silrrt_core::generate::set::generate_set;
    use silrrt_core::generate::{Env, ProblemSet, SetKind, SetSpec, Shard};
    let dir = tempfile::tempdir().unwrap();
    // One workspace of three scenarios with short demonstrations, and the
    // shipped paper-faithful model to fine-tune.
    let data = dir.path().join("train");
    let one = SetSpec {
        workspaces: 1,
        scenarios: 3,
        ..SetKind::Train.spec()
    };
    generate_set(&data, Env::TwoD, SetKind::Train, one, Shard::ALL).unwrap();
    let demos = DemoOptions {
        samples: 300,
        ..DemoOptions::default()
    };
    run_demos(&ProblemSet::open(&data).unwrap(), demos).unwrap();
    let mut v = silrrt_app::wsil_view::WsilView::default();
    v.config.data = data;
    v.config.base = Path::new(&root("assets/models/2d-paper")).to_path_buf();
    v.config.out = dir.path().join("tuned");
    v.config.iterations = 3;
    v.config.batch = 8;
    v.config.clouds_per_batch = 2;
    v.start();
    let started = std::time::Instant::now();
    while v.running() && started.elapsed().as_secs() < 300 {
        v.poll();
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    let done = v.outcome.clone().expect("the session ended");
    assert!(done.is_ok(), "{done:?}");
    let t = v.latest.as_ref().unwrap();
    assert_eq!((t.iteration, t.iterations), (3, 3));
    assert_eq!(v.weight_histogram().iter().sum::<usize>(), 8);
    assert_eq!(v.episodes.len(), 3);
    assert_eq!(v.episodes[0].iteration, 3, "newest first");
    // The panel lays out the WSIL view with its episodes and weight plot.
    let mut a = app("scenes/2d-forest.json");
    a.wsil = v;
    run_headless(&mut a, input());
    assert!(dir.path().join("tuned/model.json").is_file());
}

//! The workbench: its panel laid out headlessly over several states, the
//! message without a display, and the scripted window under Xvfb with
//! lavapipe writing a screenshot that shows trees and a path.

mod common;

use silrrt::app::edit::Edit;
use silrrt::app::panel::run_headless;
use silrrt::app::{App, Workbench};
use silrrt::render::palette::{self, Rgba};
use std::path::Path;
use std::process::Command;

fn root(p: &str) -> String {
    format!("{}/{p}", env!("CARGO_MANIFEST_DIR"))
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
        let c = silrrt::app::edit::center_of(&a.workbench.parts().obstacles[0]);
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
    use silrrt::app::edit::Selection;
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
        .position(|o| matches!(o, silrrt::geometry::Obstacle::Ball2d { .. }))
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
fn without_a_display_the_gui_says_so_and_points_to_record() {
    let out = Command::new(env!("CARGO_BIN_EXE_silrrt"))
        .args(["gui", "--scene", &root("scenes/2d-forest.json")])
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("no display") && err.contains("silrrt record"),
        "{err}"
    );
}

fn close(a: [u8; 4], b: Rgba, tol: i32) -> bool {
    (0..3).all(|i| (a[i] as i32 - b[i] as i32).abs() <= tol)
}

#[test]
fn scripted_window_under_xvfb_writes_a_screenshot_with_trees_and_path() {
    let have_xvfb = Command::new("sh")
        .args(["-c", "command -v xvfb-run"])
        .output()
        .is_ok_and(|o| o.status.success());
    if !have_xvfb {
        assert!(
            !silrrt::render::gpu_required(),
            "xvfb-run is missing (apt-get install xvfb) and SILRRT_REQUIRE_GPU=1"
        );
        eprintln!("skipped: xvfb-run is not installed");
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let shot = dir.path().join("workbench.png");
    let out = Command::new("xvfb-run")
        .args(["-a", "-s", "-screen 0 1280x800x24"])
        .arg(env!("CARGO_BIN_EXE_silrrt"))
        .args(["gui", "--scene", &root("scenes/2d-forest.json")])
        .args(["--planner", "birrt-star", "--seed", "2", "--autorun"])
        .args(["--exit-after-frames", "8", "--screenshot"])
        .arg(&shot)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    if !out.status.success() && err.contains("no GPU") && !silrrt::render::gpu_required() {
        eprintln!("skipped: {err}");
        return;
    }
    assert!(out.status.success(), "{err}");
    let img = image::open(&shot).unwrap().to_rgba8();
    assert!(
        img.width() >= 640 && img.height() >= 400,
        "{:?}",
        img.dimensions()
    );
    let mut colours = std::collections::HashSet::new();
    let (mut forward, mut backward, mut path) = (0, 0, 0);
    for p in img.pixels() {
        colours.insert(p.0);
        forward += close(p.0, palette::FORWARD_TREE, 12) as usize;
        backward += close(p.0, palette::BACKWARD_TREE, 12) as usize;
        path += close(p.0, palette::PATH, 12) as usize;
    }
    assert!(
        colours.len() > 50,
        "blank screenshot: {} colours",
        colours.len()
    );
    assert!(forward > 20, "forward-tree pixels: {forward}");
    assert!(backward > 20, "backward-tree pixels: {backward}");
    assert!(path > 50, "path pixels: {path}");
}

#[test]
fn streaming_logs_the_scene_and_the_growing_search() {
    let dir = tempfile::tempdir().unwrap();
    let rrd = dir.path().join("screen.rrd");
    let mut a = app("scenes/2d-forest.json");
    a.start_stream(&silrrt::record::Sink::File(rrd.clone()));
    assert!(a.rerun.is_some(), "{:?}", a.workbench.status);
    a.stream();
    a.workbench.step();
    a.stream();
    a.workbench.replay.as_mut().unwrap().finish();
    a.workbench.dirty = true;
    a.stream();
    a.stop_stream();
    let stats = silrrt::record::readback::read_rrd(&rrd).unwrap();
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
    let dir = tempfile::tempdir().unwrap();
    let set = common::tiny_train_set(dir.path());
    let base = common::tiny_model(&set, dir.path(), common::tiny_training());
    let mut v = silrrt::app::wsil_view::WsilView::default();
    v.config.data = set.dir.clone();
    v.config.base = base;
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

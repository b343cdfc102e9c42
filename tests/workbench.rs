//! The workbench window through the binary: the message without a display,
//! and the scripted window under Xvfb with lavapipe writing a screenshot
//! that shows trees and a path. The panel, keys, stream and WSIL view are
//! silrrt-app's own tests (`crates/silrrt-app/tests/workbench.rs`).

use silrrt::render::palette::{self, Rgba};
use std::process::Command;

fn root(p: &str) -> String {
    format!("{}/{p}", env!("CARGO_MANIFEST_DIR"))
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

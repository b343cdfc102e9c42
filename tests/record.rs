//! `silrrt record`: the `.rrd` it writes read back, and its refusals; the
//! renderer's own pixel tests are silrrt-render's
//! (`crates/silrrt-render/tests/pixels.rs`).

mod common;

use common::has_adapter;
use std::process::Command;

fn silrrt() -> Command {
    Command::new(env!("CARGO_BIN_EXE_silrrt"))
}

fn root(p: &str) -> String {
    format!("{}/{p}", env!("CARGO_MANIFEST_DIR"))
}

fn samples_of(scene: &str, planner: &str) -> u64 {
    let out = silrrt()
        .args(["plan", "--scene", scene, "--planner", planner, "--json"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    v["samples"].as_u64().unwrap()
}

#[test]
fn record_writes_an_rrd_with_every_layer_and_one_frame_per_n_samples() {
    if !has_adapter() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    for (scene, planner, every, learned) in [
        ("scenes/2d-forest.json", "sil-rrt-star", 2, true),
        ("scenes/3d-clutter.json", "birrt-star", 3, false),
        ("scenes/snake-garden.json", "birrt-star", 10, false),
        ("scenes/rigid-polygons.json", "birrt-star", 5, false),
    ] {
        let scene = root(scene);
        let samples = samples_of(&scene, planner);
        let rrd = dir.path().join(format!("{planner}-{every}.rrd"));
        let out = silrrt()
            .args(["record", "--scene", &scene, "--planner", planner])
            .args(["--every", &every.to_string(), "--size", "96"])
            .arg("--out")
            .arg(&rrd)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(rrd.with_extension("png").exists());
        let stats = silrrt::record::readback::read_rrd(&rrd).unwrap();
        let frames = samples.div_ceil(every) as usize;
        assert_eq!(stats.rows("render/frame"), frames, "{planner}: {stats:?}");
        for path in [
            "scene/bounds",
            "scene/obstacles/boxes",
            "scene/start",
            "scene/goal",
            "search/forward_tree",
            "search/backward_tree",
            "search/sample",
            "search/path",
            "metrics/nodes/forward",
        ] {
            assert!(stats.has(path), "{planner}: no {path} in {stats:?}");
        }
        assert_eq!(stats.has("search/gaussian"), learned, "{planner}");
        let polygons = scene.ends_with("polygons.json");
        assert_eq!(stats.has("scene/obstacles/polygons"), polygons, "{scene}");
    }
}

#[test]
fn record_refuses_bad_input_without_writing() {
    let dir = tempfile::tempdir().unwrap();
    let rrd = dir.path().join("x.rrd");
    let out = silrrt()
        .args(["record", "--scene", &root("tests/data/missing.json")])
        .arg("--out")
        .arg(&rrd)
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("missing.json"));
    assert!(!rrd.exists());
    let out = silrrt()
        .args([
            "record",
            "--scene",
            &root("scenes/2d-forest.json"),
            "--every",
            "0",
        ])
        .arg("--out")
        .arg(&rrd)
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("--every"));
}

#[test]
fn record_without_any_adapter_names_the_package_to_install() {
    // DX12 does not exist on Linux: wgpu then finds no adapter at all.
    if cfg!(target_os = "windows") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let rrd = dir.path().join("x.rrd");
    let out = silrrt()
        .env("WGPU_BACKEND", "dx12")
        .args([
            "record",
            "--scene",
            &root("scenes/2d-forest.json"),
            "--planner",
            "birrt-star",
        ])
        .arg("--out")
        .arg(&rrd)
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("no GPU adapter") && err.contains("mesa-vulkan-drivers"),
        "{err}"
    );
    assert!(!rrd.exists());
}

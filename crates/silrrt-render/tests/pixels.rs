//! The wgpu renderer, off screen: pixel checks in 2D and 3D, and a golden
//! image.
//!
//! Without a GPU adapter these tests skip with a message, unless
//! `SILRRT_REQUIRE_GPU=1` (set by `.ci/run`), which makes a missing adapter
//! a failure. `SILRRT_UPDATE_GOLDEN=1 cargo test --release -p silrrt-render
//! --test pixels` rewrites the golden image (check it by eye before
//! committing).

use silrrt_core::config::Config;
use silrrt_core::planner::replay::SearchSnapshot;
use silrrt_core::scene::Scene;
use silrrt_render::frame::{Frame, Layers, Style};
use silrrt_render::palette::{self, Rgba};
use silrrt_render::view::{View2, View3};
use silrrt_render::{Offscreen, gpu_required};

fn renderer() -> Option<Offscreen> {
    match Offscreen::headless() {
        Ok(r) => Some(r),
        Err(e) if gpu_required() => panic!("SILRRT_REQUIRE_GPU=1 but: {e}"),
        Err(e) => {
            eprintln!("skipped: {e}");
            None
        }
    }
}

fn q(v: &[f64]) -> Config {
    Config::from_slice(v).unwrap()
}

fn scene(json: &str) -> Scene {
    Scene::from_json("test.json", json).unwrap()
}

const SCENE_2D: &str = r#"{
  "version": 1, "name": "pixels-2d", "robot": { "kind": "point2d" },
  "bounds": { "min": [0, 0], "max": [20, 20] },
  "obstacles": [
    { "box": { "center": [10, 10], "half_extents": [2.5, 2.5] } },
    { "ball": { "center": [15, 5], "radius": 1.5 } }
  ],
  "start": [2, 2], "goal": [18, 18]
}"#;

const SCENE_3D: &str = r#"{
  "version": 1, "name": "pixels-3d", "robot": { "kind": "point3d" },
  "bounds": { "min": [0, 0, 0], "max": [20, 20, 20] },
  "obstacles": [
    { "box": { "center": [10, 10, 10], "half_extents": [3, 3, 3] } }
  ],
  "start": [2, 2, 2], "goal": [18, 18, 18]
}"#;

fn pixel(img: &image::RgbaImage, (x, y): (u32, u32)) -> [u8; 4] {
    img.get_pixel(x, y).0
}

fn close(a: [u8; 4], b: Rgba, tol: u8) -> bool {
    a.iter().zip(b).all(|(x, y)| x.abs_diff(y) <= tol)
}

fn no_msaa(size: u32) -> Style {
    Style {
        width: size,
        height: size,
        msaa: false,
        ..Default::default()
    }
}

#[test]
fn pixels_2d_show_obstacles_background_and_path() {
    let Some(mut r) = renderer() else { return };
    let s = scene(SCENE_2D);
    let path = [q(&[2.0, 2.0]), q(&[2.0, 18.0]), q(&[18.0, 18.0])];
    let snap = SearchSnapshot::new(s.start, s.goal);
    let frame = Frame {
        scene: &s,
        search: Some(&snap),
        path: &path,
        bodies: &[],
        layers: Layers::default(),
    };
    let style = no_msaa(200);
    let img = r.render(&frame, &style).unwrap();
    assert_eq!(img.dimensions(), (200, 200));
    let view = View2::fit(&s.bounds, [200, 200]);
    let at = |x: f32, y: f32| pixel(&img, view.pixel_of(glam::Vec2::new(x, y)));
    for (x, y) in [(10.0, 10.0), (8.0, 11.5), (15.0, 5.0)] {
        assert!(
            close(at(x, y), palette::OBSTACLE, 2),
            "obstacle at ({x},{y}): {:?}",
            at(x, y)
        );
    }
    for (x, y) in [(6.0, 12.0), (15.0, 10.0), (12.0, 2.0)] {
        assert!(
            close(at(x, y), palette::BACKGROUND, 2),
            "empty at ({x},{y}): {:?}",
            at(x, y)
        );
    }
    for (x, y) in [(2.0, 8.0), (2.0, 12.0), (8.0, 18.0), (14.0, 18.0)] {
        assert!(
            close(at(x, y), palette::PATH, 2),
            "path at ({x},{y}): {:?}",
            at(x, y)
        );
    }
    // Outside the bounds: the margin colour.
    assert!(close(img.get_pixel(0, 0).0, palette::MARGIN, 2));
}

#[test]
fn pixels_3d_show_a_shaded_box_background_and_path() {
    let Some(mut r) = renderer() else { return };
    let s = scene(SCENE_3D);
    let path = [
        q(&[2.0, 2.0, 2.0]),
        q(&[2.0, 18.0, 18.0]),
        q(&[18.0, 18.0, 18.0]),
    ];
    let frame = Frame {
        scene: &s,
        search: None,
        path: &path,
        bodies: &[],
        layers: Layers::default(),
    };
    let style = no_msaa(240);
    let img = r.render(&frame, &style).unwrap();
    let view = View3::new(&style.camera, &s.bounds, [240, 240]);
    let centre = pixel(&img, view.pixel_of(glam::Vec3::splat(10.0)).unwrap());
    // Lambert-shaded obstacle colour: darker than or equal to the base colour, same hue.
    let o = palette::OBSTACLE;
    assert!(
        centre[0] <= o[0] + 2 && centre[2] <= o[2] + 2 && centre[2] > centre[0],
        "box centre {centre:?}"
    );
    assert!(!close(centre, palette::BACKGROUND, 30));
    assert!(close(img.get_pixel(3, 3).0, palette::BACKGROUND, 2));
    // The path is drawn over the scene.
    for (a, b) in [(0, 1), (1, 2)] {
        let mid = (glam::DVec3::from_slice(path[a].as_slice())
            + glam::DVec3::from_slice(path[b].as_slice()))
        .as_vec3()
            * 0.5;
        let p = pixel(&img, view.pixel_of(mid).unwrap());
        assert!(close(p, palette::PATH, 2), "path at {mid}: {p:?}");
    }
}

#[test]
fn msaa_frames_have_the_requested_size_and_smooth_edges() {
    let Some(mut r) = renderer() else { return };
    let s = scene(SCENE_2D);
    let ends = [s.start, s.goal];
    let style = Style {
        width: 160,
        height: 120,
        ..Default::default()
    };
    let img = r.render(&Frame::scene_only(&s, &ends), &style).unwrap();
    assert_eq!(img.dimensions(), (160, 120));
    // Anti-aliasing blends edge pixels: some are neither obstacle nor background.
    let blended = img
        .pixels()
        .filter(|p| {
            !close(p.0, palette::OBSTACLE, 3)
                && !close(p.0, palette::BACKGROUND, 3)
                && !close(p.0, palette::MARGIN, 3)
        })
        .count();
    assert!(blended > 20, "{blended} blended pixels");
    let bad = r.render(&Frame::scene_only(&s, &ends), &Style { width: 0, ..style });
    assert!(bad.unwrap_err().to_string().contains("0×120"));
}

/// A golden image of one small scene with a search on it.
#[test]
fn golden_image_2d() {
    let Some(mut r) = renderer() else { return };
    let s: Scene = Scene::load(concat!(
        concat!(env!("CARGO_MANIFEST_DIR"), "/../.."),
        "/scenes/2d-two-rooms.json"
    ))
    .unwrap();
    let settings = silrrt_core::planner::PlanSettings {
        max_samples: 60,
        record_events: true,
        ..Default::default()
    };
    let out =
        silrrt_core::planner::plan_uniform(&s, &silrrt_core::planner::bidir::BiRrtStar, &settings);
    let snap = SearchSnapshot::after_all(s.start, s.goal, &out.events);
    let frame = Frame {
        scene: &s,
        search: Some(&snap),
        path: &out.path,
        bodies: &[],
        layers: Layers::default(),
    };
    let img = r.render(&frame, &no_msaa(128)).unwrap();
    let golden = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/golden/2d-two-rooms-128.png"
    );
    let update = std::env::var_os("SILRRT_UPDATE_GOLDEN").is_some();
    silrrt_render::golden::check_golden(&img, std::path::Path::new(golden), update).unwrap();
}

//! The figures as a user makes them: `silrrt figure` as PNG and SVG, the
//! SVG checked element by element and, rendered by `rsvg-convert`, against
//! the PNG; a golden image of a PNG grid; `silrrt bench --format svg`.

mod common;

use common::has_adapter;
use std::path::Path;
use std::process::{Command, Output};

fn silrrt() -> Command {
    Command::new(env!("CARGO_BIN_EXE_silrrt"))
}

fn root(p: &str) -> String {
    format!("{}/{p}", env!("CARGO_MANIFEST_DIR"))
}

fn expect_success(out: &Output) {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// `silrrt figure` with the classic planners (no model needed).
fn figure_command(scenes: &[&str], out: &Path, extra: &[&str]) -> Command {
    let scenes: Vec<String> = scenes.iter().map(|s| root(s)).collect();
    let mut c = silrrt();
    c.current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(["figure", "--scenes", &scenes.join(",")])
        .args(["--planners", "rrt-star,birrt-star", "--size", "160"])
        .arg("--out")
        .arg(out)
        .args(extra);
    c
}

fn figure(scenes: &[&str], out: &Path, extra: &[&str]) -> Output {
    figure_command(scenes, out, extra).output().unwrap()
}

fn texts(doc: &roxmltree::Document) -> Vec<String> {
    doc.descendants()
        .filter(|n| n.has_tag_name("text"))
        .map(|n| n.text().unwrap_or("").trim().to_string())
        .collect()
}

fn with_class<'a>(
    node: roxmltree::Node<'a, 'a>,
    class: &str,
) -> impl Iterator<Item = roxmltree::Node<'a, 'a>> {
    let class = class.to_string();
    node.descendants()
        .filter(move |n| n.attribute("class") == Some(class.as_str()))
}

#[test]
fn a_2d_svg_grid_is_vector_shapes_and_text_and_needs_no_gpu() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("grid");
    // No adapter at all (DX12 does not exist on Linux): 2D cells as
    // vectors need none.
    let run = figure_command(
        &["scenes/2d-forest.json", "scenes/rigid-warehouse.json"],
        &out,
        &["--format", "svg"],
    )
    .env("WGPU_BACKEND", "dx12")
    .output()
    .unwrap();
    expect_success(&run);
    let svg = std::fs::read_to_string(out.with_extension("svg")).unwrap();
    let doc = roxmltree::Document::parse(&svg).expect("the SVG parses");
    let t = texts(&doc);
    // 3 column titles, 2 row titles and 6 captions, each one text element.
    assert_eq!(t.len(), 3 + 2 + 6, "{t:?}");
    assert_eq!(&t[..3], ["Scene", "RRT*", "BiRRT*"]);
    assert!(
        t.contains(&"12 scattered boxes and balls (2D point)".to_string()),
        "{t:?}"
    );
    assert!(t.contains(&"12 obstacles".to_string()), "{t:?}");
    let plans: Vec<&String> = t
        .iter()
        .filter(|s| s.contains(" samples, length ") || s.starts_with("failed after "))
        .collect();
    assert_eq!(plans.len(), 4, "{t:?}");
    assert!(
        doc.descendants()
            .filter(|n| n.has_tag_name("text"))
            .all(|n| n.attribute("font-family") == Some("Noto Sans, sans-serif"))
    );
    // Six vector frames, no raster image; each frame's obstacle layer has
    // one element per obstacle of its scene.
    let frames: Vec<_> = with_class(doc.root(), "frame").collect();
    assert_eq!(frames.len(), 6);
    assert_eq!(
        doc.descendants()
            .filter(|n| n.has_tag_name("image"))
            .count(),
        0
    );
    let obstacles: Vec<usize> = frames
        .iter()
        .map(|f| {
            with_class(*f, "obstacle")
                .next()
                .map_or(0, |g| g.children().filter(|c| c.is_element()).count())
        })
        .collect();
    assert_eq!(obstacles, [12, 12, 12, 6, 6, 6]);
    // The planner cells have both trees as paths (edges, then nodes), and a
    // solved one its path as one polyline; the scene cells have no tree.
    for (i, f) in frames.iter().enumerate() {
        let trees =
            with_class(*f, "forward-tree").count() + with_class(*f, "backward-tree").count();
        assert_eq!(trees, if i % 3 == 0 { 0 } else { 2 }, "frame {i}");
    }
    let paths = frames
        .iter()
        .filter_map(|f| with_class(*f, "path").next())
        .filter(|g| g.children().any(|c| c.has_tag_name("polyline")))
        .count();
    assert_eq!(
        paths,
        t.iter().filter(|s| s.contains(" samples, length ")).count()
    );
    // Printed at 144 dpi: the width in points is half the pixel width.
    let root = doc.root_element();
    let vb: Vec<f64> = root
        .attribute("viewBox")
        .unwrap()
        .split(' ')
        .map(|v| v.parse().unwrap())
        .collect();
    assert_eq!(
        root.attribute("width"),
        Some(format!("{}pt", vb[2] / 2.0).as_str())
    );
}

#[test]
fn a_3d_row_is_embedded_as_an_image_in_the_svg() {
    if !has_adapter() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("grid.svg");
    expect_success(&figure(&["scenes/3d-clutter.json"], &out, &[]));
    let doc_text = std::fs::read_to_string(&out).unwrap();
    let doc = roxmltree::Document::parse(&doc_text).unwrap();
    let images: Vec<_> = doc
        .descendants()
        .filter(|n| n.has_tag_name("image"))
        .collect();
    assert_eq!(images.len(), 3);
    assert!(images.iter().all(|i| {
        i.attribute("href")
            .unwrap()
            .starts_with("data:image/png;base64,")
    }));
    assert_eq!(texts(&doc).len(), 3 + 1 + 3);
}

#[test]
fn the_format_flag_and_the_extension_must_agree() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("grid.png");
    let run = figure(&["scenes/2d-forest.json"], &out, &["--format", "svg"]);
    assert!(!run.status.success());
    let err = String::from_utf8_lossy(&run.stderr);
    assert!(
        err.contains("grid.png") && err.contains("--format"),
        "{err}"
    );
    assert!(!out.exists() && !out.with_extension("svg").exists());
    let bad = figure(&["scenes/2d-forest.json"], &out, &["--format", "pdf"]);
    assert!(String::from_utf8_lossy(&bad.stderr).contains("png, svg"));
}

/// A PNG grid (renderer cells, real type) against its golden image.
#[test]
fn golden_png_grid() {
    if !has_adapter() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("grid.png");
    expect_success(&figure(&["scenes/2d-two-rooms.json"], &out, &[]));
    let img = image::open(&out).unwrap().to_rgba8();
    let golden = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/golden/figure-2d-two-rooms-160.png"
    );
    let update = std::env::var_os("SILRRT_UPDATE_GOLDEN").is_some();
    silrrt::render::golden::check_golden(&img, std::path::Path::new(golden), update).unwrap();
}

/// `rsvg-convert` on the PATH; `.ci/run` installs it and sets
/// `SILRRT_REQUIRE_RSVG=1`, so CI cannot skip this comparison.
fn rsvg() -> bool {
    let found = Command::new("rsvg-convert")
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success());
    if !found && std::env::var("SILRRT_REQUIRE_RSVG").is_ok_and(|v| v == "1") {
        panic!("rsvg-convert is not installed (apt-get install librsvg2-bin)");
    }
    found
}

/// Renders `svg` with `rsvg-convert` at 144 dpi (the PNGs' 2 px per point),
/// with a fontconfig that knows only the shipped fonts, so that text is
/// compared too.
fn rsvg_render(svg: &Path, dir: &Path) -> image::RgbaImage {
    let conf = dir.join("fonts.conf");
    std::fs::write(
        &conf,
        format!(
            r#"<?xml version="1.0"?><!DOCTYPE fontconfig SYSTEM "fonts.dtd">
<fontconfig><dir>{}</dir><cachedir>{}</cachedir></fontconfig>"#,
            root("assets/fonts"),
            dir.join("fc-cache").display()
        ),
    )
    .unwrap();
    let drawn = svg.with_extension("rsvg.png");
    let run = Command::new("rsvg-convert")
        .env("FONTCONFIG_FILE", &conf)
        .args(["--dpi-x", "144", "--dpi-y", "144", "-o"])
        .arg(&drawn)
        .arg(svg)
        .output()
        .unwrap();
    expect_success(&run);
    image::open(&drawn).unwrap().to_rgba8()
}

/// Mean and share over 64 of the per-pixel difference (max over RGB).
fn difference(a: &image::RgbaImage, b: &image::RgbaImage) -> (f64, f64) {
    assert_eq!(a.dimensions(), b.dimensions());
    let (mut sum, mut far) = (0u64, 0usize);
    for (p, q) in a.pixels().zip(b.pixels()) {
        let d = (0..3).map(|c| p.0[c].abs_diff(q.0[c])).max().unwrap();
        sum += d as u64;
        far += (d > 64) as usize;
    }
    let n = (a.width() * a.height()) as f64;
    (sum as f64 / n, far as f64 / n)
}

/// The SVG grid, rendered by librsvg at the PNG's resolution, shows what the
/// PNG shows: the same size, and pixels that differ only at anti-aliased
/// edges.
#[test]
fn the_svg_grid_rendered_by_rsvg_matches_the_png() {
    if !has_adapter() || !rsvg() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let scenes = ["scenes/2d-forest.json", "scenes/rigid-warehouse.json"];
    let (png, svg) = (dir.path().join("g.png"), dir.path().join("g.svg"));
    expect_success(&figure(&scenes, &png, &[]));
    expect_success(&figure(&scenes, &svg, &[]));
    let (mean, far) = difference(
        &image::open(&png).unwrap().to_rgba8(),
        &rsvg_render(&svg, dir.path()),
    );
    eprintln!(
        "grid, SVG vs PNG: mean difference {mean:.2}, {:.2}% over 64",
        100.0 * far
    );
    // Measured 1.81 and 0.48% (2026-12-16, librsvg 2.54.7).
    assert!(mean < 3.0, "mean difference {mean:.2}");
    assert!(
        far < 0.01,
        "{:.2}% of pixels differ by more than 64",
        100.0 * far
    );
}

/// A chart's SVG, rendered by librsvg, against its PNG: the same layout.
#[test]
fn a_chart_svg_rendered_by_rsvg_matches_its_png() {
    use silrrt::render::chart::{self, Axis, Chart, Mark, Panel, Series};
    if !rsvg() {
        return;
    }
    let panel = |title: &str, shift: f64| Panel {
        title: title.into(),
        series: (0..3)
            .map(|c| Series {
                name: format!("Planner {c}"),
                points: (0..=200)
                    .map(|b| {
                        (
                            b as f64,
                            1.0 - (-(b as f64) / (20.0 + 30.0 * (c as f64 + shift))).exp(),
                        )
                    })
                    .collect(),
                color: c,
                faint: false,
            })
            .collect(),
        marks: vec![Mark {
            series: 1,
            at: (200.0, 0.7),
        }],
        y_scale: None,
    };
    let c = Chart {
        panels: vec![panel("2D point", 0.0), panel("Rigid body", 1.0)],
        x: Axis::linear("Sample budget (samples)"),
        y: Axis::success(),
        marks_label: Some("Paper, Table 1".into()),
    };
    let dir = tempfile::tempdir().unwrap();
    let svg = dir.path().join("chart.svg");
    std::fs::write(&svg, chart::svg(&c).unwrap()).unwrap();
    let (mean, far) = difference(&chart::png(&c).unwrap(), &rsvg_render(&svg, dir.path()));
    eprintln!(
        "chart, SVG vs PNG: mean difference {mean:.2}, {:.2}% over 64",
        100.0 * far
    );
    // Measured 4.33 and 1.47% (2026-12-16, librsvg 2.54.7). The test set's
    // success chart rendered with no font at all (its text missing) gave
    // 7.3 and 3.6%.
    assert!(mean < 6.0, "mean difference {mean:.2}");
    assert!(
        far < 0.025,
        "{:.2}% of pixels differ by more than 64",
        100.0 * far
    );
}

#[test]
fn bench_writes_its_figures_as_svg_with_the_papers_marks() {
    let dir = tempfile::tempdir().unwrap();
    let (sets, out) = (dir.path().join("sets"), dir.path().join("out"));
    let run = silrrt()
        .args(["bench", "--env", "2d", "--set", "test", "--workspaces", "1"])
        .args(["--trials", "1", "--planners", "rrt-star,birrt-star"])
        .args(["--format", "svg"])
        .arg("--sets")
        .arg(&sets)
        .arg("--models")
        .arg(sets.join("no-models"))
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    expect_success(&run);
    let budget = std::fs::read_to_string(out.join("success-vs-budget.svg")).unwrap();
    let doc = roxmltree::Document::parse(&budget).unwrap();
    let t = texts(&doc);
    for want in [
        "2D point",
        "Sample budget (samples)",
        "Success rate",
        "RRT*",
        "BiRRT*",
        "Paper, Table 1",
    ] {
        assert!(t.iter().any(|s| s == want), "{want} not in {t:?}");
    }
    // RRT*'s published 2D rate (71.6 %) at its cap, and the legend's circle.
    let circles = doc
        .descendants()
        .filter(|n| n.has_tag_name("circle"))
        .count();
    assert_eq!(circles, 2);
    let time = std::fs::read_to_string(out.join("success-vs-time.svg")).unwrap();
    let doc = roxmltree::Document::parse(&time).unwrap();
    assert!(texts(&doc).iter().any(|s| s == "Wall-clock budget (ms)"));
    assert!(!out.join("success-vs-budget.png").exists());
}

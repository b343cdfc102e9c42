use super::*;

fn two_panels() -> Chart {
    let rising = |c| Series {
        name: "SIL-RRT*".into(),
        points: (0..=200)
            .map(|i| (i as f64, (i as f64 / 100.0).min(1.0)))
            .collect(),
        color: c,
        faint: false,
    };
    Chart {
        panels: vec![
            Panel {
                title: "2D point".into(),
                series: vec![rising(0)],
                marks: vec![Mark {
                    series: 0,
                    at: (200.0, 0.993),
                }],
                y_scale: None,
            },
            Panel {
                title: "Rigid body".into(),
                series: vec![rising(1)],
                marks: vec![],
                y_scale: None,
            },
        ],
        x: Axis::linear("Sample budget (samples)"),
        y: Axis::success(),
        marks_label: Some("Paper, Table I".into()),
    }
}

#[test]
fn the_png_draws_each_series_in_its_colour() {
    let chart = two_panels();
    let img = png(&chart).unwrap();
    assert_eq!(img.dimensions(), (2 * PANEL.0, PANEL.1 + LEGEND_H));
    let near = |p: &image::Rgba<u8>, c: Rgba| (0..3).all(|i| p.0[i].abs_diff(c[i]) < 40);
    // Above the legend strip (whose samples hold both colours).
    let (left, right): (Vec<_>, Vec<_>) = img
        .enumerate_pixels()
        .filter(|(_, y, _)| *y < PANEL.1)
        .filter(|(_, _, p)| near(p, SERIES[0]) || near(p, SERIES[1]))
        .partition(|(x, _, _)| *x < PANEL.0);
    // Blue only in the first panel, orange only in the second.
    assert!(left.iter().filter(|(_, _, p)| near(p, SERIES[0])).count() > 200);
    assert!(right.iter().filter(|(_, _, p)| near(p, SERIES[1])).count() > 200);
    assert_eq!(
        left.iter().filter(|(_, _, p)| near(p, SERIES[1])).count(),
        0
    );
    // Text is anti-aliased: the label colour's blends with the paper.
    let greys = img
        .pixels()
        .filter(|p| {
            let (lo, hi) = (
                p.0[..3].iter().min().unwrap(),
                p.0[..3].iter().max().unwrap(),
            );
            hi - lo < 8 && (60..200).contains(&p.0[0])
        })
        .count();
    assert!(greys > 50, "{greys}");
}

#[test]
fn the_svg_holds_the_lines_labels_and_marks() {
    let chart = two_panels();
    let doc = svg(&chart).unwrap();
    let tree = roxmltree::Document::parse(&doc).expect("the SVG parses");
    let root = tree.root_element();
    assert_eq!(root.attribute("width"), Some("440pt"));
    let texts: Vec<String> = tree
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .map(|n| n.text().unwrap_or("").trim().to_string())
        .collect();
    for want in [
        "2D point",
        "Rigid body",
        "Sample budget (samples)",
        "Success rate",
        "SIL-RRT*",
        "Paper, Table I",
        "100%",
    ] {
        assert!(texts.iter().any(|t| t == want), "{want} not in {texts:?}");
    }
    assert!(
        tree.descendants()
            .filter(|n| n.has_tag_name("text"))
            .all(|n| n.attribute("font-family") == Some(FAMILY))
    );
    // One polyline per series, one circle per mark plus its legend entry;
    // the legend names each series once.
    let lines = tree
        .descendants()
        .filter(|n| n.has_tag_name("polyline"))
        .filter(|n| {
            n.attribute("points")
                .is_some_and(|p| p.split(' ').count() > 100)
        })
        .count();
    assert_eq!(lines, 2);
    let circles = tree
        .descendants()
        .filter(|n| n.has_tag_name("circle"))
        .count();
    assert_eq!(circles, 2);
    assert_eq!(texts.iter().filter(|t| *t == "SIL-RRT*").count(), 1);
}

#[test]
fn log_axes_and_plain_ticks() {
    let chart = Chart {
        panels: vec![Panel {
            title: "3D point".into(),
            series: vec![Series {
                name: "BiRRT*".into(),
                points: vec![(0.01, 0.2), (0.1, 0.5), (10.0, 1.0)],
                color: 2,
                faint: false,
            }],
            marks: vec![],
            y_scale: Some(Scale::Log),
        }],
        x: Axis {
            scale: Scale::Log,
            ..Axis::linear("Wall time (ms)")
        },
        y: Axis::success(),
        marks_label: None,
    };
    assert_eq!(
        png(&chart).unwrap().dimensions(),
        (PANEL.0, PANEL.1 + LEGEND_H)
    );
    assert!(svg(&chart).unwrap().contains("Wall time (ms)"));
    assert_eq!(tick_label(0.5, Ticks::Percent), "50%");
    assert_eq!(tick_label(2.0, Ticks::Number), "2");
    assert_eq!(tick_label(2.5, Ticks::Number), "2.5");
    assert_eq!(tick_label(0.05, Ticks::Number), "0.05");
    assert_eq!(tick_label(1500.0, Ticks::Number), "1500");
    assert_eq!(range_of(&Axis::success(), [5.0].into_iter()), (0.0, 1.0));
}

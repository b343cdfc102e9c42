//! Vector figures: a 2D frame's [`Shape2`]s as SVG elements, text set in
//! the figures' font, and raster pictures (3D panels) embedded as PNG.
//!
//! Coordinates are the raster figure's pixels, and the document's printed
//! size is those pixels at [`PX_PER_PT`], so a figure's SVG and PNG match
//! in layout and in size on the page.

use super::draw2d::{self, Part, Shape2};
use super::frame::{Frame, Style};
use super::palette::{self, Rgba};
use super::text::{Align, FALLBACK, FAMILY, PX_PER_PT, TextStyle};
use super::view::View2;
use base64::Engine;
use glam::Vec2;
use svg::node::element::path::Data;
use svg::node::element::{
    ClipPath, Definitions, Ellipse, Group, Image, Path, Polygon, Polyline, Rectangle, Text,
};
use svg::{Document, Node};

/// A number for an attribute: two decimals are a hundredth of a pixel.
fn n(v: f32) -> String {
    let s = format!("{:.2}", v);
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".into() } else { s.into() }
}

/// A coordinate rounded to a hundredth of a pixel.
fn r2(v: f32) -> f32 {
    (v * 100.0).round() / 100.0
}

fn points(pts: impl IntoIterator<Item = [f32; 2]>) -> String {
    pts.into_iter()
        .map(|p| format!("{},{}", n(p[0]), n(p[1])))
        .collect::<Vec<_>>()
        .join(" ")
}

/// `#rrggbb` of a colour.
pub fn hex(c: Rgba) -> String {
    format!("#{:02x}{:02x}{:02x}", c[0], c[1], c[2])
}

/// The colour's alpha as an opacity, if it is not opaque.
fn opacity(c: Rgba) -> Option<String> {
    (c[3] < 255).then(|| n(c[3] as f32 / 255.0))
}

fn filled<T: svg::Node>(mut e: T, c: Rgba) -> T {
    e.assign("fill", hex(c));
    if let Some(o) = opacity(c) {
        e.assign("fill-opacity", o);
    }
    e
}

fn stroked<T: svg::Node>(mut e: T, c: Rgba, width: f32) -> T {
    e.assign("fill", "none");
    e.assign("stroke", hex(c));
    e.assign("stroke-width", n(width));
    e.assign("stroke-linejoin", "round");
    if let Some(o) = opacity(c) {
        e.assign("stroke-opacity", o);
    }
    e
}

/// One shape as an SVG element in pixel coordinates (`to_px` maps world
/// points, `px_per_world` scales widths and radii).
fn element(
    shape: &Shape2,
    to_px: &dyn Fn(Vec2) -> [f32; 2],
    px_per_world: f32,
) -> Box<dyn svg::Node> {
    match shape {
        Shape2::Convex { corners, fill } => Box::new(filled(
            Polygon::new().set("points", points(corners.iter().map(|&p| to_px(p)))),
            *fill,
        )),
        Shape2::Discs {
            centers,
            radius,
            fill,
        } => {
            // One path of circles: a tree's hundreds of nodes stay one element.
            let r = radius * px_per_world;
            let mut d = String::new();
            for &c in centers {
                let [x, y] = to_px(c);
                d.push_str(&format!(
                    "M{},{}a{r},{r} 0 1,0 {d2},0a{r},{r} 0 1,0 -{d2},0",
                    n(x - r),
                    n(y),
                    r = n(r),
                    d2 = n(2.0 * r)
                ));
            }
            Box::new(filled(Path::new().set("d", d), *fill))
        }
        Shape2::Outline {
            corners,
            width,
            color,
        } => Box::new(stroked(
            Polygon::new().set("points", points(corners.iter().map(|&p| to_px(p)))),
            *color,
            width * px_per_world,
        )),
        Shape2::Polyline {
            points: pts,
            width,
            color,
        } => Box::new(stroked(
            Polyline::new().set("points", points(pts.iter().map(|&p| to_px(p)))),
            *color,
            width * px_per_world,
        )),
        Shape2::Segments {
            segments,
            width,
            color,
        } => {
            let mut d = Data::new();
            for [a, b] in segments {
                let (a, b) = (to_px(*a), to_px(*b));
                d = d
                    .move_to((r2(a[0]), r2(a[1])))
                    .line_to((r2(b[0]), r2(b[1])));
            }
            Box::new(stroked(
                Path::new().set("d", d),
                *color,
                width * px_per_world,
            ))
        }
        Shape2::EllipseRing {
            center,
            half_axes,
            width,
            color,
        } => {
            let [x, y] = to_px(*center);
            Box::new(stroked(
                Ellipse::new()
                    .set("cx", n(x))
                    .set("cy", n(y))
                    .set("rx", n(half_axes.x * px_per_world))
                    .set("ry", n(half_axes.y * px_per_world)),
                *color,
                width * px_per_world,
            ))
        }
    }
}

/// A 2D frame drawn as vector shapes into a `style.width`×`style.height`
/// box at (`x`, `y`), clipped to it, over the margin colour. `id` names the
/// clip path (unique within a document).
pub fn frame(frame: &Frame, style: &Style, x: f32, y: f32, id: &str) -> Group {
    let size = [style.width, style.height];
    let view = View2::fit(&frame.scene.bounds, size).pan_zoom(style.pan_zoom);
    let k = view.world_per_px();
    let to_px = |p: Vec2| {
        let [px, py] = view.px_of(p);
        [px + x, py + y]
    };
    let (w, h) = (style.width as f32, style.height as f32);
    let clip = ClipPath::new().set("id", id).add(
        Rectangle::new()
            .set("x", n(x))
            .set("y", n(y))
            .set("width", n(w))
            .set("height", n(h)),
    );
    let mut g = Group::new()
        .set("clip-path", format!("url(#{id})"))
        .set("class", "frame")
        .add(Definitions::new().add(clip))
        .add(filled(
            Rectangle::new()
                .set("x", n(x))
                .set("y", n(y))
                .set("width", n(w))
                .set("height", n(h)),
            palette::MARGIN,
        ));
    let mut current: Option<(Part, Group)> = None;
    for (part, shape) in draw2d::shapes(frame, k) {
        let el = element(&shape, &to_px, 1.0 / k);
        match &mut current {
            Some((p, layer)) if *p == part => layer.append(el),
            _ => {
                if let Some((_, layer)) = current.take() {
                    g = g.add(layer);
                }
                let mut layer = Group::new().set("class", part.name());
                layer.append(el);
                current = Some((part, layer));
            }
        }
    }
    if let Some((_, layer)) = current {
        g = g.add(layer);
    }
    g
}

/// A raster picture embedded as a PNG at (`x`, `y`), one pixel per unit.
pub fn raster(img: &image::RgbaImage, x: f32, y: f32) -> Result<Image, image::ImageError> {
    let png = super::encode_png(img)?;
    Ok(Image::new()
        .set("x", n(x))
        .set("y", n(y))
        .set("width", img.width())
        .set("height", img.height())
        .set(
            "href",
            format!(
                "data:image/png;base64,{}",
                base64::engine::general_purpose::STANDARD.encode(png)
            ),
        ))
}

/// One line of text with its baseline at `y`, set in the figures' font.
pub fn text(x: f32, y: f32, align: Align, content: &str, style: &TextStyle) -> Text {
    let t = Text::new(content)
        .set("x", n(x))
        .set("y", n(y))
        .set("font-family", format!("{FAMILY}, {FALLBACK}"))
        .set("font-size", n(style.size_px()))
        .set("font-weight", style.weight.css())
        .set("text-anchor", align.svg());
    filled(t, style.color)
}

/// A document of `width`×`height` raster pixels, on a white page, printed
/// at [`PX_PER_PT`] pixels per point.
pub fn document(width: u32, height: u32) -> Document {
    Document::new()
        .set("width", format!("{}pt", n(width as f32 / PX_PER_PT)))
        .set("height", format!("{}pt", n(height as f32 / PX_PER_PT)))
        .set("viewBox", (0, 0, width, height))
        .add(
            Rectangle::new()
                .set("width", width)
                .set("height", height)
                .set("fill", "#ffffff"),
        )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frame::Layers;
    use silrrt_core::config::Config;
    use silrrt_core::planner::events::{Gaussian, TreeSide};
    use silrrt_core::planner::replay::{LastSample, SearchSnapshot};
    use silrrt_core::planner::{PlanSettings, bidir::BiRrtStar, plan_uniform};
    use silrrt_core::scene::Scene;

    /// The SVG text of one 200 × 200 cell drawing `f` at (`x`, `y`).
    fn svg_of(f: &Frame, x: f32, y: f32, id: &str) -> String {
        let style = Style {
            width: 200,
            height: 200,
            ..Style::default()
        };
        Document::new().add(frame(f, &style, x, y, id)).to_string()
    }

    #[test]
    fn polygon_obstacles_are_svg_polygons_with_their_corners() {
        let scene = Scene::load(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../scenes/2d-polygons.json"
        ))
        .unwrap();
        let f = Frame {
            scene: &scene,
            search: None,
            path: &[],
            bodies: &[],
            layers: Layers::default(),
        };
        let text = svg_of(&f, 0.0, 0.0, "p");
        let doc = roxmltree::Document::parse(&text).unwrap();
        let layer = doc
            .descendants()
            .find(|n| n.attribute("class") == Some("obstacle"))
            .unwrap();
        let corners = |fill: bool| -> Vec<usize> {
            layer
                .children()
                .filter(|n| n.has_tag_name("polygon"))
                .filter(|n| (n.attribute("fill") != Some("none")) == fill)
                .map(|n| n.attribute("points").unwrap().split_whitespace().count())
                .collect()
        };
        // Five polygons (4, 5, 3, 6 and 4 corners) and the box are filled;
        // the ball is a path; each polygon also has its outline, so that a
        // wall thinner than a pixel shows.
        let want: Vec<usize> = scene
            .obstacles
            .iter()
            .filter_map(|o| match o {
                silrrt_core::geometry::Obstacle::Polygon2d { vertices } => Some(vertices.len()),
                silrrt_core::geometry::Obstacle::Box2d { .. } => Some(4),
                _ => None,
            })
            .collect();
        assert_eq!(corners(true), want);
        let polygons: Vec<usize> = scene
            .obstacles
            .iter()
            .filter_map(|o| match o {
                silrrt_core::geometry::Obstacle::Polygon2d { vertices } => Some(vertices.len()),
                _ => None,
            })
            .collect();
        assert_eq!(corners(false), polygons);
    }

    #[test]
    fn a_frame_is_one_group_per_layer_in_the_meshs_order() {
        let scene = Scene::load(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../scenes/2d-two-rooms.json"
        ))
        .unwrap();
        let settings = PlanSettings {
            record_events: true,
            ..Default::default()
        };
        let out = plan_uniform(&scene, &BiRrtStar, &settings);
        let mut snap = SearchSnapshot::after_all(scene.start, scene.goal, &out.events);
        snap.last_sample = Some(LastSample {
            tree: TreeSide::Forward,
            config: scene.start,
            gaussian: Some(Gaussian {
                mean: scene.goal,
                std: Config::from_slice(&[1.0, 2.0]).unwrap(),
            }),
            accepted: true,
        });
        let f = Frame {
            scene: &scene,
            search: Some(&snap),
            path: &out.path,
            bodies: &[],
            layers: Layers::default(),
        };
        let text = svg_of(&f, 10.0, 20.0, "c1");
        let doc = roxmltree::Document::parse(&text).unwrap();
        let layers: Vec<&str> = doc
            .root_element()
            .first_element_child()
            .unwrap()
            .children()
            .filter(|n| n.has_tag_name("g"))
            .filter_map(|n| n.attribute("class"))
            .collect();
        assert_eq!(
            layers,
            [
                "workspace",
                "goal",
                "obstacle",
                "backward-tree",
                "forward-tree",
                "gaussian",
                "path",
                "marker",
                "sample"
            ]
        );
        let layer = |class: &str| {
            doc.descendants()
                .find(|n| n.attribute("class") == Some(class))
                .unwrap()
        };
        let kids = |class: &str| -> Vec<String> {
            layer(class)
                .children()
                .filter(|n| n.is_element())
                .map(|n| n.tag_name().name().to_string())
                .collect()
        };
        assert_eq!(kids("obstacle").len(), scene.obstacles.len());
        assert_eq!(kids("gaussian"), ["ellipse", "ellipse"]);
        assert_eq!(kids("forward-tree"), ["path", "path"]);
        assert_eq!(kids("path"), ["polyline"]);
        assert_eq!(kids("workspace"), ["polygon", "polygon"]);
        // The 2σ ring is twice the 1σ ring, in pixels of the 200-px frame.
        let rx: Vec<f64> = layer("gaussian")
            .children()
            .filter_map(|n| n.attribute("rx"))
            .map(|v| v.parse().unwrap())
            .collect();
        assert!((rx[1] - 2.0 * rx[0]).abs() < 0.02, "{rx:?}");
        // Clipped to its box at (10, 20).
        let clip = doc
            .descendants()
            .find(|n| n.has_tag_name("clipPath"))
            .unwrap();
        let r = clip.first_element_child().unwrap();
        assert_eq!(
            (r.attribute("x"), r.attribute("y")),
            (Some("10"), Some("20"))
        );
    }

    #[test]
    fn numbers_are_short_and_exact_to_a_hundredth() {
        assert_eq!(n(1.0), "1");
        assert_eq!(n(1.256), "1.26");
        assert_eq!(n(-0.001), "0");
        assert_eq!(n(12.50), "12.5");
        assert_eq!(hex([255, 0, 16, 255]), "#ff0010");
        assert_eq!(opacity([0, 0, 0, 255]), None);
    }
}

//! A small line chart drawn on the CPU (axes, ticks, legend), for the
//! benchmark's success-against-budget figure. Panels sit side by side, one
//! per environment.

use super::label::{draw_text, text_height, text_width};
use super::palette;
use image::{Rgba, RgbaImage};

/// Colours of the series, in order.
pub const SERIES: [[u8; 4]; 6] = [
    [37, 110, 220, 255],
    [236, 133, 0, 255],
    [214, 30, 90, 255],
    [20, 150, 70, 255],
    [130, 60, 230, 255],
    [90, 90, 90, 255],
];

/// One line: a name and y values at x = 0, 1, 2, ...
pub struct Series {
    /// Legend text.
    pub name: String,
    /// Values in [0, 1].
    pub values: Vec<f64>,
}

/// One panel: a title and its lines.
pub struct Panel {
    /// Title above the panel.
    pub title: String,
    /// Lines; the x axis runs to the longest one's length − 1.
    pub series: Vec<Series>,
}

const W: u32 = 360;
const H: u32 = 260;
const LEFT: u32 = 44;
const BOTTOM: u32 = 30;
const TOP: u32 = 26;
const RIGHT: u32 = 12;

fn thick_line(img: &mut RgbaImage, a: (f64, f64), b: (f64, f64), color: [u8; 4]) {
    let steps = ((b.0 - a.0).abs().max((b.1 - a.1).abs()).ceil() as usize).max(1) * 2;
    for i in 0..=steps {
        let t = i as f64 / steps as f64;
        let (x, y) = (a.0 + (b.0 - a.0) * t, a.1 + (b.1 - a.1) * t);
        for dx in -1i64..=1 {
            for dy in -1i64..=1 {
                let (px, py) = (x.round() as i64 + dx, y.round() as i64 + dy);
                if px >= 0 && py >= 0 && (px as u32) < img.width() && (py as u32) < img.height() {
                    img.put_pixel(px as u32, py as u32, Rgba(color));
                }
            }
        }
    }
}

fn panel(img: &mut RgbaImage, x0: u32, p: &Panel, x_label: &str) {
    let (pw, ph) = (W - LEFT - RIGHT, H - TOP - BOTTOM);
    let (ox, oy) = (x0 + LEFT, TOP + ph);
    let axis = palette::BOUNDS;
    draw_text(img, x0 + LEFT, 6, &p.title, 2, palette::TEXT);
    let n = p
        .series
        .iter()
        .map(|s| s.values.len())
        .max()
        .unwrap_or(1)
        .max(2)
        - 1;
    for k in 0..=4u32 {
        let y = oy - ph * k / 4;
        for x in ox..ox + pw {
            img.put_pixel(x, y, Rgba(if k == 0 { axis } else { [225, 225, 228, 255] }));
        }
        let t = format!("{}%", 25 * k);
        draw_text(
            img,
            x0 + LEFT - 4 - text_width(&t, 1),
            y - 3,
            &t,
            1,
            palette::TEXT,
        );
    }
    for y in TOP..=oy {
        img.put_pixel(ox, y, Rgba(axis));
    }
    for k in 0..=4usize {
        let x = ox + (pw as usize * k / 4) as u32;
        let t = format!("{}", n * k / 4);
        draw_text(
            img,
            x.saturating_sub(text_width(&t, 1) / 2),
            oy + 5,
            &t,
            1,
            palette::TEXT,
        );
    }
    draw_text(
        img,
        ox + pw.saturating_sub(text_width(x_label, 1)),
        oy + 7 + text_height(1),
        x_label,
        1,
        palette::TEXT,
    );
    let at = |i: usize, v: f64| {
        (
            ox as f64 + pw as f64 * i as f64 / n as f64,
            oy as f64 - ph as f64 * v.clamp(0.0, 1.0),
        )
    };
    for (k, s) in p.series.iter().enumerate() {
        let c = SERIES[k % SERIES.len()];
        for i in 1..s.values.len() {
            thick_line(img, at(i - 1, s.values[i - 1]), at(i, s.values[i]), c);
        }
        // Legend, bottom right, above the axis.
        let ly = oy - 12 - (p.series.len() - 1 - k) as u32 * 11;
        let lx = ox + pw - 130;
        thick_line(
            img,
            (lx as f64, ly as f64 + 3.0),
            (lx as f64 + 14.0, ly as f64 + 3.0),
            c,
        );
        let last = s.values.last().copied().unwrap_or(0.0);
        draw_text(
            img,
            lx + 18,
            ly,
            &format!("{} {:.1}%", s.name, 100.0 * last),
            1,
            palette::TEXT,
        );
    }
}

/// Panels side by side, each `W`×`H` pixels.
pub fn line_chart(panels: &[Panel], x_label: &str) -> RgbaImage {
    let mut img = RgbaImage::from_pixel(W * panels.len().max(1) as u32, H, Rgba([255; 4]));
    for (i, p) in panels.iter().enumerate() {
        panel(&mut img, i as u32 * W, p, x_label);
    }
    img
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn series_are_drawn_in_their_colours() {
        let p = Panel {
            title: "2D".into(),
            series: vec![Series {
                name: "A".into(),
                values: vec![0.0, 0.5, 1.0],
            }],
        };
        let img = line_chart(
            &[
                p,
                Panel {
                    title: "3D".into(),
                    series: vec![],
                },
            ],
            "SAMPLES",
        );
        assert_eq!(img.dimensions(), (2 * W, H));
        let blue = img.pixels().filter(|p| p.0 == SERIES[0]).count();
        assert!(blue > 100, "{blue}");
    }
}

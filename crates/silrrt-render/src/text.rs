//! Text in figures: Noto Sans (shipped in `assets/fonts`, SIL Open Font
//! License), shaped by `rustybuzz` (kerning and ligatures from the font's
//! GPOS and GSUB tables) and rasterised with anti-aliasing by `ab_glyph`.
//!
//! Sizes are in points. Raster figures are drawn at [`PX_PER_PT`] pixels per
//! point (144 dpi), and the SVG figures give the same sizes, so a PNG and its
//! SVG print alike.

use ab_glyph::{Font, FontRef, GlyphId, PxScale, point};
use image::RgbaImage;
use std::sync::OnceLock;

/// The family name that SVG figures ask for; the files are in `assets/fonts`.
pub const FAMILY: &str = "Noto Sans";
/// The fallback an SVG renderer uses when it has no Noto Sans.
pub const FALLBACK: &str = "sans-serif";
/// The colour of labels.
pub const TEXT_COLOR: [u8; 4] = super::palette::TEXT;
/// Pixels per point in raster figures (144 dpi).
pub const PX_PER_PT: f32 = 2.0;

/// Noto Sans Regular, as shipped (the workbench's egui text uses it too).
pub const REGULAR: &[u8] = include_bytes!("../../../assets/fonts/NotoSans-Regular.ttf");
/// Noto Sans Bold, as shipped.
pub const BOLD: &[u8] = include_bytes!("../../../assets/fonts/NotoSans-Bold.ttf");

/// The two weights figures use.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Weight {
    /// Body text: captions, ticks, legends.
    Regular,
    /// Titles.
    Bold,
}

impl Weight {
    /// The CSS `font-weight` of this weight.
    pub fn css(self) -> &'static str {
        match self {
            Weight::Regular => "normal",
            Weight::Bold => "bold",
        }
    }
}

/// How a piece of text looks.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TextStyle {
    /// Size of the em square, points.
    pub size_pt: f32,
    /// Weight.
    pub weight: Weight,
    /// sRGB colour with alpha.
    pub color: [u8; 4],
}

impl TextStyle {
    /// Regular text of `size_pt` points in the label colour.
    pub fn regular(size_pt: f32) -> Self {
        TextStyle {
            size_pt,
            weight: Weight::Regular,
            color: TEXT_COLOR,
        }
    }

    /// Bold text of `size_pt` points in the label colour.
    pub fn bold(size_pt: f32) -> Self {
        TextStyle {
            weight: Weight::Bold,
            ..Self::regular(size_pt)
        }
    }

    /// The em size in raster pixels.
    pub fn size_px(&self) -> f32 {
        self.size_pt * PX_PER_PT
    }
}

/// The size of a line of text, in pixels at the style's size.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Metrics {
    /// The advance of the whole line (kerning included).
    pub width: f32,
    /// Height of the font's ascender above the baseline.
    pub ascent: f32,
    /// Depth of the font's descender below the baseline (positive).
    pub descent: f32,
    /// Height of a lower-case x (what SVG calls `1ex`).
    pub x_height: f32,
}

/// One weight's font, loaded once.
struct Face {
    shaper: rustybuzz::Face<'static>,
    outlines: FontRef<'static>,
    units_per_em: f32,
    x_height: f32,
}

fn face(weight: Weight) -> &'static Face {
    static FACES: [OnceLock<Face>; 2] = [OnceLock::new(), OnceLock::new()];
    let (slot, bytes) = match weight {
        Weight::Regular => (&FACES[0], REGULAR),
        Weight::Bold => (&FACES[1], BOLD),
    };
    slot.get_or_init(|| {
        // The bytes are compiled in and tested, so these cannot fail at run time.
        let shaper = rustybuzz::Face::from_slice(bytes, 0).expect("shipped font parses");
        let outlines = FontRef::try_from_slice(bytes).expect("shipped font parses");
        let units_per_em = shaper.units_per_em() as f32;
        let x_height = shaper.x_height().map_or(0.5 * units_per_em, |h| h as f32);
        Face {
            shaper,
            outlines,
            units_per_em,
            x_height,
        }
    })
}

/// A glyph placed on the line, pixels from the pen's start on the baseline.
struct Placed {
    id: u16,
    x: f32,
    y: f32,
}

fn shape(text: &str, style: &TextStyle) -> (Vec<Placed>, f32) {
    let f = face(style.weight);
    let k = style.size_px() / f.units_per_em;
    let mut buffer = rustybuzz::UnicodeBuffer::new();
    buffer.push_str(text);
    let glyphs = rustybuzz::shape(&f.shaper, &[], buffer);
    let mut pen = 0.0;
    let placed = glyphs
        .glyph_infos()
        .iter()
        .zip(glyphs.glyph_positions())
        .map(|(info, pos)| {
            let p = Placed {
                id: info.glyph_id as u16,
                x: pen + pos.x_offset as f32 * k,
                y: -pos.y_offset as f32 * k,
            };
            pen += pos.x_advance as f32 * k;
            p
        })
        .collect();
    (placed, pen)
}

/// The metrics of a line `width` pixels wide.
fn metrics(width: f32, style: &TextStyle) -> Metrics {
    let f = face(style.weight);
    let k = style.size_px() / f.units_per_em;
    Metrics {
        width,
        ascent: f.outlines.ascent_unscaled() * k,
        descent: -f.outlines.descent_unscaled() * k,
        x_height: f.x_height * k,
    }
}

/// Measures one line of `text`.
pub fn measure(text: &str, style: &TextStyle) -> Metrics {
    metrics(shape(text, style).1, style)
}

/// A line of text rasterised to coverage: `alpha[row * width + col]` in
/// [0, 1], pixel (0, 0) at (`left`, `top`) from the pen's start on the
/// baseline, with the line's metrics.
pub struct Coverage {
    /// The line's metrics (as [`measure`] gives them).
    pub metrics: Metrics,
    /// Offset of the first column from the pen's start.
    pub left: i32,
    /// Offset of the first row from the baseline (negative: above it).
    pub top: i32,
    /// Columns.
    pub width: u32,
    /// Rows.
    pub height: u32,
    /// Coverage, row by row.
    pub alpha: Vec<f32>,
}

/// Rasterises one line of `text`, with the pen's start at a sub-pixel
/// offset `frac` ∈ [0, 1)² so that it lands exactly where asked.
pub fn rasterise(text: &str, style: &TextStyle, frac: (f32, f32)) -> Coverage {
    let (placed, width) = shape(text, style);
    cover(placed, metrics(width, style), style, frac)
}

/// The coverage of shaped glyphs (see [`rasterise`]).
fn cover(placed: Vec<Placed>, metrics: Metrics, style: &TextStyle, frac: (f32, f32)) -> Coverage {
    let f = face(style.weight);
    let scale = PxScale::from(style.size_px() * f.outlines.height_unscaled() / f.units_per_em);
    let outlined: Vec<_> = placed
        .into_iter()
        .filter_map(|g| {
            f.outlines.outline_glyph(
                GlyphId(g.id).with_scale_and_position(scale, point(g.x + frac.0, g.y + frac.1)),
            )
        })
        .collect();
    let Some(first) = outlined.first() else {
        return Coverage {
            metrics,
            left: 0,
            top: 0,
            width: 0,
            height: 0,
            alpha: Vec::new(),
        };
    };
    let mut bounds = first.px_bounds();
    for g in &outlined {
        let b = g.px_bounds();
        bounds.min.x = bounds.min.x.min(b.min.x);
        bounds.min.y = bounds.min.y.min(b.min.y);
        bounds.max.x = bounds.max.x.max(b.max.x);
        bounds.max.y = bounds.max.y.max(b.max.y);
    }
    let (left, top) = (bounds.min.x.floor() as i32, bounds.min.y.floor() as i32);
    let width = (bounds.max.x.ceil() as i32 - left).max(0) as u32;
    let height = (bounds.max.y.ceil() as i32 - top).max(0) as u32;
    let mut alpha = vec![0.0f32; (width * height) as usize];
    for g in &outlined {
        let b = g.px_bounds();
        let (gx, gy) = (b.min.x as i32 - left, b.min.y as i32 - top);
        g.draw(|x, y, c| {
            let (px, py) = (gx + x as i32, gy + y as i32);
            if px >= 0 && py >= 0 && (px as u32) < width && (py as u32) < height {
                let a = &mut alpha[(py as u32 * width + px as u32) as usize];
                *a = (*a + c).min(1.0);
            }
        });
    }
    Coverage {
        metrics,
        left,
        top,
        width,
        height,
        alpha,
    }
}

/// Where a line of text sits against its anchor point.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Align {
    /// The anchor is the line's start.
    Start,
    /// The anchor is the line's middle.
    Middle,
    /// The anchor is the line's end.
    End,
}

impl Align {
    /// The SVG `text-anchor` of this alignment.
    pub fn svg(self) -> &'static str {
        match self {
            Align::Start => "start",
            Align::Middle => "middle",
            Align::End => "end",
        }
    }

    /// How far left of the anchor a line of `width` starts.
    pub fn shift(self, width: f32) -> f32 {
        match self {
            Align::Start => 0.0,
            Align::Middle => 0.5 * width,
            Align::End => width,
        }
    }
}

/// Blends `color` at `coverage` over the pixel (`x`, `y`), if it is inside.
pub fn blend(img: &mut RgbaImage, x: i64, y: i64, color: [u8; 4], coverage: f32) {
    if x < 0 || y < 0 || x >= img.width() as i64 || y >= img.height() as i64 {
        return;
    }
    let a = coverage.clamp(0.0, 1.0) * color[3] as f32 / 255.0;
    let p = img.get_pixel_mut(x as u32, y as u32);
    for (dst, src) in p.0.iter_mut().zip(color).take(3) {
        *dst = (*dst as f32 * (1.0 - a) + src as f32 * a).round() as u8;
    }
    p.0[3] = (p.0[3] as f32 + (255.0 - p.0[3] as f32) * a).round() as u8;
}

/// Draws one line of `text` with its baseline at `y` and `align` deciding
/// where `x` falls on it; pixels outside the image are skipped.
pub fn draw(img: &mut RgbaImage, x: f32, y: f32, align: Align, text: &str, style: &TextStyle) {
    // Shaped once: the width places the line, then the glyphs are drawn.
    let (placed, width) = shape(text, style);
    let x0 = x - align.shift(width);
    let (ix, iy) = (x0.floor(), y.floor());
    let cov = cover(placed, metrics(width, style), style, (x0 - ix, y - iy));
    for row in 0..cov.height {
        for col in 0..cov.width {
            let a = cov.alpha[(row * cov.width + col) as usize];
            if a > 0.0 {
                blend(
                    img,
                    ix as i64 + (cov.left + col as i32) as i64,
                    iy as i64 + (cov.top + row as i32) as i64,
                    style.color,
                    a,
                );
            }
        }
    }
}

/// Shrinks `style` until `text` fits in `width` pixels, down to `min_pt`.
pub fn fit(text: &str, style: TextStyle, width: f32, min_pt: f32) -> TextStyle {
    let w = measure(text, &style).width;
    if w <= width || w <= 0.0 {
        return style;
    }
    TextStyle {
        size_pt: (style.size_pt * width / w).max(min_pt),
        ..style
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use image::Rgba;

    #[test]
    fn text_lands_where_measured() {
        let style = TextStyle::regular(9.0);
        let m = measure("Sample budget", &style);
        assert!(m.width > 50.0 && m.width < 250.0, "{m:?}");
        let mut img = RgbaImage::from_pixel(300, 60, Rgba([255; 4]));
        draw(&mut img, 10.0, 40.0, Align::Start, "Sample budget", &style);
        let inked: Vec<(u32, u32)> = img
            .enumerate_pixels()
            .filter(|(_, _, p)| p.0[0] < 128)
            .map(|(x, y, _)| (x, y))
            .collect();
        assert!(inked.len() > 100, "{}", inked.len());
        let (min_x, max_x) = (
            inked.iter().map(|p| p.0).min().unwrap(),
            inked.iter().map(|p| p.0).max().unwrap(),
        );
        let (min_y, max_y) = (
            inked.iter().map(|p| p.1).min().unwrap(),
            inked.iter().map(|p| p.1).max().unwrap(),
        );
        assert!((min_x as f32 - 10.0).abs() < 3.0, "{min_x}");
        assert!(
            (max_x as f32 - (10.0 + m.width)).abs() < 4.0,
            "{max_x} {}",
            m.width
        );
        // Ascenders above the baseline, the descender of the g and p below it.
        assert!(
            min_y as f32 >= 40.0 - m.ascent - 1.0 && min_y < 30,
            "{min_y}"
        );
        assert!(
            max_y > 40 && max_y as f32 <= 40.0 + m.descent + 1.0,
            "{max_y}"
        );
        // Off-image text is clipped, not a panic.
        draw(
            &mut img,
            290.0,
            58.0,
            Align::Start,
            "Wide",
            &TextStyle::bold(30.0),
        );
    }

    #[test]
    fn the_font_kerns_and_alignment_shifts() {
        let style = TextStyle::regular(20.0);
        // GPOS kerning pulls "AV" together: narrower than its letters apart.
        let pair = measure("AV", &style).width;
        let apart = measure("A", &style).width + measure("V", &style).width;
        assert!(pair < apart - 0.5, "{pair} vs {apart}");
        // Sizes scale linearly and bold is wider.
        let w9 = measure("Length", &TextStyle::regular(9.0)).width;
        let w18 = measure("Length", &TextStyle::regular(18.0)).width;
        assert!((w18 - 2.0 * w9).abs() < 0.01);
        assert!(measure("Length", &TextStyle::bold(9.0)).width > w9);
        assert_eq!(Align::Middle.shift(10.0), 5.0);
        assert_eq!(Align::End.shift(10.0), 10.0);
    }

    #[test]
    fn fit_shrinks_only_what_overflows() {
        let s = TextStyle::regular(10.0);
        assert_eq!(fit("ok", s, 500.0, 5.0), s);
        let shrunk = fit("a rather long caption", s, 60.0, 1.0);
        assert!(measure("a rather long caption", &shrunk).width <= 60.5);
        assert_eq!(fit("a rather long caption", s, 1.0, 6.0).size_pt, 6.0);
    }
}

//! A plotters backend wrapper that measures every label with the figures'
//! font and, on raster backends, draws it with the kerned, anti-aliased
//! glyphs of [`crate::text`] (plotters' own text needs a system font).
//!
//! On a raster backend it also supersamples: plotters lays the chart out
//! at 1× (so the layout equals the SVG's, pixel for pixel), and every
//! primitive lands on the bitmap `scale`× larger, to be scaled down after.

use crate::text::{self, TextStyle, Weight};
use plotters_backend::text_anchor::{HPos, VPos};
use plotters_backend::{
    BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingBackend, DrawingErrorKind,
    FontStyle,
};

/// plotters' SVG backend writes `font-size` as the style's size / 1.24;
/// both outputs read sizes that way.
pub const PLOTTERS_SIZE_PER_EM: f64 = 1.24;

/// The figures' text style of a plotters text style.
fn style_of<S: BackendTextStyle>(s: &S) -> TextStyle {
    let em_px = (s.size() / PLOTTERS_SIZE_PER_EM) as f32;
    TextStyle {
        size_pt: em_px / text::PX_PER_PT,
        weight: match s.style() {
            FontStyle::Bold => Weight::Bold,
            _ => Weight::Regular,
        },
        color: text::TEXT_COLOR,
    }
}

/// `inner` with its text measured (and, if `rasterise`, drawn) by silrrt.
pub struct Typeset<B> {
    /// The wrapped backend.
    pub inner: B,
    /// Whether to draw glyphs here (raster) or pass text on (SVG).
    pub rasterise: bool,
    /// How many of `inner`'s pixels a layout pixel is, per side (1 for SVG).
    pub scale: i32,
}

/// A style `k`× as wide.
struct Wide<'a, S>(&'a S, u32);

impl<S: BackendStyle> BackendStyle for Wide<'_, S> {
    fn color(&self) -> BackendColor {
        self.0.color()
    }

    fn stroke_width(&self) -> u32 {
        self.0.stroke_width() * self.1
    }
}

impl<B> Typeset<B> {
    fn at(&self, p: BackendCoord) -> BackendCoord {
        (p.0 * self.scale, p.1 * self.scale)
    }

    fn k(&self) -> u32 {
        self.scale.max(1) as u32
    }
}

impl<B: DrawingBackend> DrawingBackend for Typeset<B> {
    type ErrorType = B::ErrorType;

    fn get_size(&self) -> (u32, u32) {
        let (w, h) = self.inner.get_size();
        (w / self.k(), h / self.k())
    }

    fn ensure_prepared(&mut self) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.ensure_prepared()
    }

    fn present(&mut self) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.present()
    }

    fn draw_pixel(
        &mut self,
        point: BackendCoord,
        color: BackendColor,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        let (x, y) = self.at(point);
        for dy in 0..self.scale {
            for dx in 0..self.scale {
                self.inner.draw_pixel((x + dx, y + dy), color)?;
            }
        }
        Ok(())
    }

    fn draw_line<S: BackendStyle>(
        &mut self,
        from: BackendCoord,
        to: BackendCoord,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        let (a, b) = (self.at(from), self.at(to));
        self.inner.draw_line(a, b, &Wide(style, self.k()))
    }

    fn draw_rect<S: BackendStyle>(
        &mut self,
        upper_left: BackendCoord,
        bottom_right: BackendCoord,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        let (a, b) = (self.at(upper_left), self.at(bottom_right));
        self.inner.draw_rect(a, b, &Wide(style, self.k()), fill)
    }

    fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        let k = self.scale;
        let path = path.into_iter().map(|p| (p.0 * k, p.1 * k));
        self.inner.draw_path(path, &Wide(style, self.k()))
    }

    fn draw_circle<S: BackendStyle>(
        &mut self,
        center: BackendCoord,
        radius: u32,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        let c = self.at(center);
        self.inner
            .draw_circle(c, radius * self.k(), &Wide(style, self.k()), fill)
    }

    fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        vert: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        let k = self.scale;
        let vert = vert.into_iter().map(|p| (p.0 * k, p.1 * k));
        self.inner.fill_polygon(vert, &Wide(style, self.k()))
    }

    fn estimate_text_size<S: BackendTextStyle>(
        &self,
        content: &str,
        style: &S,
    ) -> Result<(u32, u32), DrawingErrorKind<Self::ErrorType>> {
        let m = text::measure(content, &style_of(style));
        Ok((m.width.ceil() as u32, (m.ascent + m.descent).ceil() as u32))
    }

    fn draw_text<S: BackendTextStyle>(
        &mut self,
        content: &str,
        style: &S,
        pos: BackendCoord,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        if !self.rasterise {
            return self.inner.draw_text(content, style, pos);
        }
        let color = style.color();
        if color.alpha == 0.0 {
            return Ok(());
        }
        let mut ts = style_of(style);
        ts.size_pt *= self.scale as f32;
        let cov = text::rasterise(content, &ts, (0.0, 0.0));
        let m = cov.metrics;
        // The anchors of plotters' SVG text (`text-anchor`, and `dy` of
        // 0.76em, 0.5ex or −0.5ex), so that the PNG and the SVG agree.
        let dx = match style.anchor().h_pos {
            HPos::Left => 0.0,
            HPos::Center => -0.5 * m.width,
            HPos::Right => -m.width,
        };
        let baseline = match style.anchor().v_pos {
            VPos::Top => 0.76 * ts.size_px(),
            VPos::Center => 0.5 * m.x_height,
            VPos::Bottom => -0.5 * m.x_height,
        };
        let turn = style.transform();
        let pos = self.at(pos);
        let (w, h) = self.inner.get_size();
        for row in 0..cov.height {
            for col in 0..cov.width {
                let a = cov.alpha[(row * cov.width + col) as usize];
                if a <= 0.0 {
                    continue;
                }
                let u = (dx.round() as i32) + cov.left + col as i32;
                let v = (baseline.round() as i32) + cov.top + row as i32;
                let (tx, ty) = turn.transform(u, v);
                let (x, y) = (pos.0 + tx, pos.1 + ty);
                if x >= 0 && y >= 0 && (x as u32) < w && (y as u32) < h {
                    self.inner.draw_pixel(
                        (x, y),
                        BackendColor {
                            alpha: color.alpha * a as f64,
                            rgb: color.rgb,
                        },
                    )?;
                }
            }
        }
        Ok(())
    }
}

//! Line charts for the benchmark's and the trainers' figures, drawn by
//! `plotters` with the figures' font: panels side by side, each with its
//! axes, units, legend and, where the paper published a value, a marker
//! for it. [`png`] and [`svg`] draw the same [`Chart`].

mod typeset;

use super::palette::Rgba;
use super::text::{FAMILY, PX_PER_PT};
use plotters::coord::Shift;
use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use typeset::{PLOTTERS_SIZE_PER_EM, Typeset};

/// Colours of the series, in order.
pub const SERIES: [Rgba; 6] = [
    [37, 110, 220, 255],
    [236, 133, 0, 255],
    [214, 30, 90, 255],
    [20, 150, 70, 255],
    [130, 60, 230, 255],
    [90, 90, 90, 255],
];

/// One line of a panel.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    /// Legend text.
    pub name: String,
    /// (x, y) points, in x order.
    pub points: Vec<(f64, f64)>,
    /// Index into [`SERIES`] of its colour.
    pub color: usize,
    /// Drawn thin and light (raw values under their running mean).
    pub faint: bool,
}

/// A published value, drawn as a hollow circle in its series' colour.
#[derive(Clone, Debug, PartialEq)]
pub struct Mark {
    /// Index of the series it belongs to (its colour).
    pub series: usize,
    /// Where.
    pub at: (f64, f64),
}

/// One panel: a title, its lines and marks.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Panel {
    /// Title above the panel.
    pub title: String,
    /// Lines.
    pub series: Vec<Series>,
    /// Published values.
    pub marks: Vec<Mark>,
    /// This panel's vertical mapping, if not the chart's (a loss that is
    /// always positive reads best on a log axis).
    pub y_scale: Option<Scale>,
}

/// How an axis maps values.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scale {
    /// Evenly spaced.
    Linear,
    /// Logarithmic (all values > 0).
    Log,
}

/// How tick labels read.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Ticks {
    /// The value as a plain number.
    Number,
    /// A fraction in [0, 1] as a percentage.
    Percent,
}

/// An axis: its title (with the unit) and mapping.
#[derive(Clone, Debug, PartialEq)]
pub struct Axis {
    /// Title, units in parentheses (`Wall time (ms)`).
    pub title: String,
    /// Mapping.
    pub scale: Scale,
    /// Tick labels.
    pub ticks: Ticks,
    /// Fixed range; `None` fits the data.
    pub range: Option<(f64, f64)>,
}

impl Axis {
    /// A linear axis fitted to the data.
    pub fn linear(title: &str) -> Self {
        Axis {
            title: title.into(),
            scale: Scale::Linear,
            ticks: Ticks::Number,
            range: None,
        }
    }

    /// The success-rate axis: 0–100 %.
    pub fn success() -> Self {
        Axis {
            title: "Success rate".into(),
            scale: Scale::Linear,
            ticks: Ticks::Percent,
            range: Some((0.0, 1.0)),
        }
    }
}

/// A figure: panels side by side sharing their axes' titles and mapping.
#[derive(Clone, Debug, PartialEq)]
pub struct Chart {
    /// Panels, left to right.
    pub panels: Vec<Panel>,
    /// The horizontal axis.
    pub x: Axis,
    /// The vertical axis.
    pub y: Axis,
    /// The legend entry of the marks (shown when a panel has some).
    pub marks_label: Option<String>,
}

/// Why a chart could not be drawn.
#[derive(Debug, thiserror::Error)]
pub enum ChartError {
    /// plotters reported an error.
    #[error("drawing the chart: {0}")]
    Draw(String),
}

fn draw_err<E: std::error::Error + Send + Sync>(e: DrawingAreaErrorKind<E>) -> ChartError {
    ChartError::Draw(e.to_string())
}

/// Size of one panel, pixels (at 1×).
pub const PANEL: (u32, u32) = (440, 330);

fn color(c: Rgba) -> RGBAColor {
    RGBColor(c[0], c[1], c[2]).mix(c[3] as f64 / 255.0)
}

/// A font `pt` points high.
fn font(pt: f64) -> FontDesc<'static> {
    FontDesc::new(
        FontFamily::Name(FAMILY),
        pt * PX_PER_PT as f64 * PLOTTERS_SIZE_PER_EM,
        FontStyle::Normal,
    )
}

fn tick_label(v: f64, ticks: Ticks) -> String {
    match ticks {
        Ticks::Percent => format!("{:.0}%", 100.0 * v),
        Ticks::Number => {
            let a = v.abs();
            if a == 0.0 {
                "0".into()
            } else if a >= 100.0 {
                format!("{v:.0}")
            } else if a >= 1.0 {
                let s = format!("{v:.1}");
                s.trim_end_matches(".0").into()
            } else {
                let s = format!("{v:.3}");
                s.trim_end_matches('0').into()
            }
        }
    }
}

/// The data's range along one axis, padded a little (or the fixed one).
fn range_of(axis: &Axis, values: impl Iterator<Item = f64>) -> (f64, f64) {
    if let Some(r) = axis.range {
        return r;
    }
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite() && (axis.scale == Scale::Linear || *v > 0.0)) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return match axis.scale {
            Scale::Linear => (0.0, 1.0),
            Scale::Log => (0.1, 10.0),
        };
    }
    match axis.scale {
        Scale::Log => (lo / 1.5, hi * 1.5),
        Scale::Linear => {
            let pad = ((hi - lo) * 0.05).max(1e-9);
            (lo - pad, hi + pad)
        }
    }
}

/// A series' colour and line width, pixels.
fn series_style(s: &Series) -> (RGBAColor, u32) {
    let base = SERIES[s.color % SERIES.len()];
    if s.faint {
        (RGBColor(base[0], base[1], base[2]).mix(0.3), 1)
    } else {
        (color(base), 2)
    }
}

/// A mark's radius and line width, pixels.
const MARK: (u32, u32) = (5, 2);

/// Height of the legend strip under the panels, pixels at 1×.
const LEGEND_H: u32 = 30;

/// The legend's entries: every series name once (first colour wins), in
/// panel order, then the marks' label.
fn legend_entries(chart: &Chart) -> Vec<(String, Option<&Series>)> {
    let mut seen = std::collections::HashSet::new();
    let mut out: Vec<(String, Option<&Series>)> = chart
        .panels
        .iter()
        .flat_map(|p| &p.series)
        .filter(|s| seen.insert(s.name.clone()))
        .map(|s| (s.name.clone(), Some(s)))
        .collect();
    if let Some(label) = &chart.marks_label
        && chart.panels.iter().any(|p| !p.marks.is_empty())
    {
        out.push((label.clone(), None));
    }
    out
}

/// The legend, one row centred in `area`: a line sample (or a hollow
/// circle for the marks) before each name.
fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    chart: &Chart,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let entries = legend_entries(chart);
    if entries.is_empty() {
        return Ok(());
    }
    let label = font(7.0).color(&color(super::palette::TEXT));
    let (sample, gap, pad) = (20, 16, 5);
    let widths: Vec<i32> = entries
        .iter()
        .map(|(name, _)| area.estimate_text_size(name, &label).map(|(w, _)| w as i32))
        .collect::<Result<_, _>>()?;
    let total: i32 =
        widths.iter().map(|w| sample + pad + w).sum::<i32>() + gap * (entries.len() as i32 - 1);
    let (w, h) = area.dim_in_pixel();
    let y = h as i32 / 2;
    let mut x = (w as i32 - total) / 2;
    for ((name, series), tw) in entries.iter().zip(widths) {
        match series {
            Some(s) => {
                let (c, width) = series_style(s);
                area.draw(&PathElement::new(
                    vec![(x, y), (x + sample, y)],
                    c.stroke_width(width),
                ))?;
            }
            None => {
                let (r, width) = MARK;
                area.draw(&Circle::new(
                    (x + sample / 2, y),
                    r,
                    color(super::palette::TEXT).stroke_width(width),
                ))?;
            }
        }
        area.draw(&Text::new(
            name.clone(),
            (x + sample + pad, y),
            label.clone().pos(Pos::new(HPos::Left, VPos::Center)),
        ))?;
        x += sample + pad + tw + gap;
    }
    Ok(())
}

fn draw_panel<DB, X, Y>(
    area: &DrawingArea<DB, Shift>,
    chart: &Chart,
    panel: &Panel,
    x: X,
    y: Y,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>>
where
    DB: DrawingBackend,
    X: AsRangedCoord<Value = f64>,
    X::CoordDescType: ValueFormatter<f64>,
    Y: AsRangedCoord<Value = f64>,
    Y::CoordDescType: ValueFormatter<f64>,
{
    let text = color(super::palette::TEXT);
    let mut ctx = ChartBuilder::on(area)
        .caption(&panel.title, font(9.0).style(FontStyle::Bold).color(&text))
        .margin(10)
        .x_label_area_size(44)
        .y_label_area_size(56)
        .build_cartesian_2d(x, y)?;
    let (xt, yt) = (chart.x.ticks, chart.y.ticks);
    ctx.configure_mesh()
        .x_desc(&chart.x.title)
        .y_desc(&chart.y.title)
        .x_label_formatter(&|v| tick_label(*v, xt))
        .y_label_formatter(&|v| tick_label(*v, yt))
        .x_labels(6)
        .y_labels(6)
        .label_style(font(7.0).color(&text))
        .axis_desc_style(font(8.0).color(&text))
        .axis_style(color(super::palette::BOUNDS).stroke_width(1))
        .bold_line_style(RGBColor(222, 222, 226).stroke_width(1))
        .light_line_style(RGBColor(240, 240, 243).stroke_width(1))
        .draw()?;
    for s in &panel.series {
        let (c, width) = series_style(s);
        ctx.draw_series(LineSeries::new(
            s.points.iter().copied(),
            c.stroke_width(width),
        ))?;
    }
    let (r, w) = MARK;
    ctx.draw_series(panel.marks.iter().map(|m| {
        Circle::new(
            m.at,
            r,
            color(SERIES[m.series % SERIES.len()]).stroke_width(w),
        )
    }))?;
    Ok(())
}

/// Draws `chart` on `root`, whose size is [`size`]`(chart)`.
fn draw_on<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    chart: &Chart,
) -> Result<(), ChartError> {
    root.fill(&WHITE).map_err(draw_err)?;
    let (_, h) = root.dim_in_pixel();
    let (plots, legend) = root.split_vertically(h - LEGEND_H);
    draw_legend(&legend, chart).map_err(draw_err)?;
    let areas = plots.split_evenly((1, chart.panels.len().max(1)));
    for (panel, area) in chart.panels.iter().zip(&areas) {
        let xs = range_of(
            &chart.x,
            panel
                .series
                .iter()
                .flat_map(|s| s.points.iter().map(|p| p.0))
                .chain(panel.marks.iter().map(|m| m.at.0)),
        );
        let y_axis = Axis {
            scale: panel.y_scale.unwrap_or(chart.y.scale),
            ..chart.y.clone()
        };
        let ys = range_of(
            &y_axis,
            panel
                .series
                .iter()
                .flat_map(|s| s.points.iter().map(|p| p.1))
                .chain(panel.marks.iter().map(|m| m.at.1)),
        );
        let drawn = match (chart.x.scale, y_axis.scale) {
            (Scale::Linear, Scale::Linear) => {
                draw_panel(area, chart, panel, xs.0..xs.1, ys.0..ys.1)
            }
            (Scale::Log, Scale::Linear) => {
                draw_panel(area, chart, panel, (xs.0..xs.1).log_scale(), ys.0..ys.1)
            }
            (Scale::Linear, Scale::Log) => {
                draw_panel(area, chart, panel, xs.0..xs.1, (ys.0..ys.1).log_scale())
            }
            (Scale::Log, Scale::Log) => draw_panel(
                area,
                chart,
                panel,
                (xs.0..xs.1).log_scale(),
                (ys.0..ys.1).log_scale(),
            ),
        };
        drawn.map_err(draw_err)?;
    }
    root.present().map_err(draw_err)
}

/// The chart's size in pixels at 1×: the panels and the legend under them.
pub fn size(chart: &Chart) -> (u32, u32) {
    (
        PANEL.0 * chart.panels.len().max(1) as u32,
        PANEL.1 + LEGEND_H,
    )
}

/// Raster charts are drawn at this multiple of their layout and scaled
/// down, which anti-aliases plotters' lines.
const SUPERSAMPLE: u32 = 2;

/// The chart as an image, [`PX_PER_PT`] pixels per point.
pub fn png(chart: &Chart) -> Result<image::RgbaImage, ChartError> {
    let (w, h) = size(chart);
    let (sw, sh) = (w * SUPERSAMPLE, h * SUPERSAMPLE);
    let mut rgb = vec![255u8; (sw * sh * 3) as usize];
    {
        let backend = Typeset {
            inner: BitMapBackend::with_buffer(&mut rgb, (sw, sh)),
            rasterise: true,
            scale: SUPERSAMPLE as i32,
        };
        draw_on(backend.into_drawing_area(), chart)?;
    }
    let big = image::RgbImage::from_raw(sw, sh, rgb)
        .ok_or_else(|| ChartError::Draw("the chart's buffer has the wrong size".into()))?;
    let big = image::DynamicImage::ImageRgb8(big).to_rgba8();
    Ok(image::imageops::resize(
        &big,
        w,
        h,
        image::imageops::FilterType::Triangle,
    ))
}

/// The chart as an SVG document: lines as paths, labels as text in the
/// figures' font, printed at [`PX_PER_PT`] pixels per point.
pub fn svg(chart: &Chart) -> Result<String, ChartError> {
    let (w, h) = size(chart);
    let mut out = String::new();
    {
        let backend = Typeset {
            inner: SVGBackend::with_string(&mut out, (w, h)),
            rasterise: false,
            scale: 1,
        };
        draw_on(backend.into_drawing_area(), chart)?;
    }
    // Print at the PNG's size: width and height in points, the pixels as the viewBox.
    let sized = out.replacen(
        &format!(r#"width="{w}" height="{h}""#),
        &format!(
            r#"width="{}pt" height="{}pt""#,
            w as f32 / PX_PER_PT,
            h as f32 / PX_PER_PT
        ),
        1,
    );
    Ok(sized)
}

#[cfg(test)]
mod tests;

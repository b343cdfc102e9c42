//! Lays rendered cells out as a captioned grid, like the paper's Fig. 4: a
//! title row of column names, then one row per scenario. The same
//! [`Layout`] places a PNG's pixels ([`compose`]) and an SVG's elements
//! ([`compose_svg`]).

use super::svg as vector;
use super::text::{self, Align, TextStyle};
use image::{Rgba, RgbaImage, imageops};

/// One cell: a picture and a caption under it.
pub struct Cell<P> {
    /// The rendered frame: an image for the PNG, a [`Picture`] for the SVG.
    pub picture: P,
    /// A caption (e.g. `58 samples, length 21.3`).
    pub caption: String,
}

/// A cell's picture in an SVG grid.
pub enum Picture {
    /// A 2D frame as vector shapes, drawn at (0, 0); the grid moves it.
    Vector(svg::node::element::Group),
    /// A raster frame (3D panels), embedded as PNG.
    Raster(RgbaImage),
}

/// Column titles.
pub fn title_style() -> TextStyle {
    TextStyle::bold(10.0)
}

/// Row titles.
pub fn row_title_style() -> TextStyle {
    TextStyle::bold(8.0)
}

/// Captions under cells; long ones shrink to fit, down to 5 pt.
pub fn caption_style() -> TextStyle {
    TextStyle::regular(7.5)
}

const MIN_CAPTION_PT: f32 = 5.0;

/// Gap between cells, pixels.
const PAD: f32 = 8.0;

/// A line's ascent, and its height in whole pixels so that pictures sit
/// on the pixel grid (an SVG viewer then shows embedded images
/// unresampled).
fn line(style: &TextStyle) -> (f32, f32) {
    let m = text::measure("", style);
    (m.ascent, (m.ascent + m.descent).ceil())
}

/// Where everything in a grid goes, in pixels.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Layout {
    /// Size of every cell's picture.
    pub cell: (u32, u32),
    /// Columns.
    pub columns: usize,
    /// Rows.
    pub rows: usize,
    /// (ascent, height) of a column title, a row title and a caption.
    title: (f32, f32),
    row_title: (f32, f32),
    caption: (f32, f32),
}

impl Layout {
    /// The layout of `rows`×`columns` cells of `cell` pixels.
    pub fn new(cell: (u32, u32), columns: usize, rows: usize) -> Self {
        Layout {
            cell,
            columns,
            rows,
            title: line(&title_style()),
            row_title: line(&row_title_style()),
            caption: line(&caption_style()),
        }
    }

    fn title_h(&self) -> f32 {
        self.title.1 + 2.0 * PAD
    }

    fn row_title_h(&self) -> f32 {
        self.row_title.1 + PAD
    }

    fn row_h(&self) -> f32 {
        self.row_title_h() + self.cell.1 as f32 + self.caption.1 + PAD + PAD
    }

    /// The whole figure's size.
    pub fn size(&self) -> (u32, u32) {
        (
            (PAD + self.columns as f32 * (self.cell.0 as f32 + PAD)).ceil() as u32,
            (self.title_h() + self.rows as f32 * self.row_h()).ceil() as u32,
        )
    }

    fn x(&self, column: usize) -> f32 {
        PAD + column as f32 * (self.cell.0 as f32 + PAD)
    }

    fn row_y(&self, row: usize) -> f32 {
        self.title_h() + row as f32 * self.row_h()
    }

    /// The centre of column `j`'s title, on its baseline.
    pub fn column_title(&self, j: usize) -> (f32, f32) {
        (self.x(j) + self.cell.0 as f32 * 0.5, PAD + self.title.0)
    }

    /// The start of row `i`'s title, on its baseline.
    pub fn row_title(&self, i: usize) -> (f32, f32) {
        (PAD, self.row_y(i) + self.row_title.0)
    }

    /// The top-left corner of cell (`i`, `j`)'s picture.
    pub fn picture(&self, i: usize, j: usize) -> (f32, f32) {
        (self.x(j), self.row_y(i) + self.row_title_h())
    }

    /// The start of cell (`i`, `j`)'s caption, on its baseline.
    pub fn caption(&self, i: usize, j: usize) -> (f32, f32) {
        let (x, y) = self.picture(i, j);
        (x, y + self.cell.1 as f32 + PAD * 0.5 + self.caption.0)
    }

    /// The caption's style: the default size, or smaller so that it fits.
    pub fn caption_style(&self, caption: &str) -> TextStyle {
        text::fit(caption, caption_style(), self.cell.0 as f32, MIN_CAPTION_PT)
    }
}

fn layout_of<P>(cell: (u32, u32), columns: &[String], rows: &[(String, Vec<Cell<P>>)]) -> Layout {
    let ncols = columns
        .len()
        .max(rows.iter().map(|(_, r)| r.len()).max().unwrap_or(0));
    Layout::new(cell, ncols, rows.len())
}

/// Composes `rows` (all cells the same size) under `columns` titles into a
/// PNG-ready image; each row's title sits above its pictures.
pub fn compose(columns: &[String], rows: &[(String, Vec<Cell<RgbaImage>>)]) -> RgbaImage {
    let cell = rows
        .iter()
        .flat_map(|(_, r)| r.first())
        .map(|c| c.picture.dimensions())
        .next()
        .unwrap_or((1, 1));
    let layout = layout_of(cell, columns, rows);
    let (width, height) = layout.size();
    let mut img = RgbaImage::from_pixel(width, height, Rgba([255, 255, 255, 255]));
    for (j, name) in columns.iter().enumerate() {
        let (x, y) = layout.column_title(j);
        text::draw(&mut img, x, y, Align::Middle, name, &title_style());
    }
    for (i, (title, cells)) in rows.iter().enumerate() {
        let (x, y) = layout.row_title(i);
        text::draw(&mut img, x, y, Align::Start, title, &row_title_style());
        for (j, cell) in cells.iter().enumerate() {
            let (x, y) = layout.picture(i, j);
            imageops::overlay(&mut img, &cell.picture, x as i64, y as i64);
            let (x, y) = layout.caption(i, j);
            let style = layout.caption_style(&cell.caption);
            text::draw(&mut img, x, y, Align::Start, &cell.caption, &style);
        }
    }
    img
}

/// The same grid as [`compose`] as an SVG document: vector cells stay
/// vector, raster cells are embedded, and every title and caption is text.
pub fn compose_svg(
    cell: (u32, u32),
    columns: &[String],
    rows: Vec<(String, Vec<Cell<Picture>>)>,
) -> Result<svg::Document, image::ImageError> {
    let layout = layout_of(cell, columns, &rows);
    let (width, height) = layout.size();
    let mut doc = vector::document(width, height);
    for (j, name) in columns.iter().enumerate() {
        let (x, y) = layout.column_title(j);
        doc = doc.add(vector::text(x, y, Align::Middle, name, &title_style()));
    }
    for (i, (title, cells)) in rows.into_iter().enumerate() {
        let (x, y) = layout.row_title(i);
        doc = doc.add(vector::text(x, y, Align::Start, &title, &row_title_style()));
        for (j, cell) in cells.into_iter().enumerate() {
            let (x, y) = layout.picture(i, j);
            doc = match cell.picture {
                Picture::Vector(g) => doc.add(g.set("transform", format!("translate({x},{y})"))),
                Picture::Raster(img) => doc.add(vector::raster(&img, x, y)?),
            };
            let (x, y) = layout.caption(i, j);
            let style = layout.caption_style(&cell.caption);
            doc = doc.add(vector::text(x, y, Align::Start, &cell.caption, &style));
        }
    }
    Ok(doc)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cells_land_in_their_slots() {
        let red = RgbaImage::from_pixel(40, 30, Rgba([255, 0, 0, 255]));
        let blue = RgbaImage::from_pixel(40, 30, Rgba([0, 0, 255, 255]));
        let rows = vec![(
            "Row".to_string(),
            vec![
                Cell {
                    picture: red,
                    caption: "a".into(),
                },
                Cell {
                    picture: blue,
                    caption: "b".into(),
                },
            ],
        )];
        let img = compose(&["X".into(), "Y".into()], &rows);
        let layout = Layout::new((40, 30), 2, 1);
        assert_eq!(img.dimensions(), layout.size());
        let (x0, y0) = layout.picture(0, 0);
        let (x1, y1) = layout.picture(0, 1);
        assert_eq!(
            img.get_pixel(x0 as u32 + 20, y0 as u32 + 15).0,
            [255, 0, 0, 255]
        );
        assert_eq!(
            img.get_pixel(x1 as u32 + 20, y1 as u32 + 15).0,
            [0, 0, 255, 255]
        );
        // The title row holds ink (the column names), above the pictures.
        let inked = (0..y0 as u32)
            .flat_map(|y| (0..img.width()).map(move |x| (x, y)))
            .filter(|&(x, y)| img.get_pixel(x, y).0[0] < 100)
            .count();
        assert!(inked > 10, "{inked}");
    }

    #[test]
    fn long_captions_shrink_to_the_cell() {
        let layout = Layout::new((100, 100), 1, 1);
        let long = "1234 samples, length 123.4, a long caption";
        let s = layout.caption_style(long);
        assert!(s.size_pt < caption_style().size_pt);
        assert!(text::measure(long, &s).width <= 100.5 || s.size_pt == MIN_CAPTION_PT);
        assert_eq!(layout.caption_style("short"), caption_style());
    }
}

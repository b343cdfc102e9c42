//! Lays rendered cells out as a captioned grid, like the paper's Fig. 4: a
//! title row of column names, then one row per scenario.

use super::label::{draw_text, text_height, text_width};
use super::palette;
use image::{Rgba, RgbaImage, imageops};

/// One cell: the picture and a caption under it.
pub struct Cell {
    /// The rendered frame.
    pub image: RgbaImage,
    /// A caption (e.g. `58 SAMPLES, COST 21.3`).
    pub caption: String,
}

/// Gaps and text sizes, in pixels.
const PAD: u32 = 8;
const TITLE_SCALE: u32 = 3;
const CAPTION_SCALE: u32 = 2;

/// Composes `rows` (all cells the same size) under `columns` titles; each
/// row's first cell carries that row's title above its picture.
pub fn compose(columns: &[String], rows: &[(String, Vec<Cell>)]) -> RgbaImage {
    let (cw, ch) = rows
        .iter()
        .flat_map(|(_, r)| r.first())
        .map(|c| c.image.dimensions())
        .next()
        .unwrap_or((1, 1));
    let ncols = columns
        .len()
        .max(rows.iter().map(|(_, r)| r.len()).max().unwrap_or(0)) as u32;
    let title_h = text_height(TITLE_SCALE) + 2 * PAD;
    let row_title_h = text_height(CAPTION_SCALE) + PAD;
    let caption_h = text_height(CAPTION_SCALE) + PAD;
    let row_h = row_title_h + ch + caption_h + PAD;
    let width = PAD + ncols * (cw + PAD);
    let height = title_h + rows.len() as u32 * row_h;
    let mut img = RgbaImage::from_pixel(width, height, Rgba([255, 255, 255, 255]));
    for (j, name) in columns.iter().enumerate() {
        let x0 = PAD + j as u32 * (cw + PAD);
        let tw = text_width(name, TITLE_SCALE);
        draw_text(
            &mut img,
            x0 + cw.saturating_sub(tw) / 2,
            PAD,
            name,
            TITLE_SCALE,
            palette::TEXT,
        );
    }
    for (i, (title, cells)) in rows.iter().enumerate() {
        let y0 = title_h + i as u32 * row_h;
        draw_text(&mut img, PAD, y0, title, CAPTION_SCALE, palette::TEXT);
        for (j, cell) in cells.iter().enumerate() {
            let x0 = PAD + j as u32 * (cw + PAD);
            let y_img = y0 + row_title_h;
            imageops::overlay(&mut img, &cell.image, x0 as i64, y_img as i64);
            // Long captions drop to the small size rather than spill over.
            let scale = if text_width(&cell.caption, CAPTION_SCALE) <= cw {
                CAPTION_SCALE
            } else {
                1
            };
            draw_text(
                &mut img,
                x0,
                y_img + ch + PAD / 2,
                &cell.caption,
                scale,
                palette::TEXT,
            );
        }
    }
    img
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cells_land_in_their_slots() {
        let red = RgbaImage::from_pixel(40, 30, Rgba([255, 0, 0, 255]));
        let blue = RgbaImage::from_pixel(40, 30, Rgba([0, 0, 255, 255]));
        let rows = vec![(
            "ROW".to_string(),
            vec![
                Cell {
                    image: red,
                    caption: "A".into(),
                },
                Cell {
                    image: blue,
                    caption: "B".into(),
                },
            ],
        )];
        let img = compose(&["X".into(), "Y".into()], &rows);
        assert_eq!(img.width(), PAD + 2 * (40 + PAD));
        let y = text_height(TITLE_SCALE) + 2 * PAD + text_height(CAPTION_SCALE) + PAD + 15;
        assert_eq!(img.get_pixel(PAD + 20, y).0, [255, 0, 0, 255]);
        assert_eq!(img.get_pixel(2 * PAD + 40 + 20, y).0, [0, 0, 255, 255]);
    }
}

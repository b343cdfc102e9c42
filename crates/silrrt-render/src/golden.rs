//! Golden images: a rendered image against a PNG kept beside the tests,
//! with a tolerance for the last bits that drivers and anti-aliasing move.
//! The renderer's own tests and the figure tests check against them.

use image::RgbaImage;
use std::path::Path;

/// How far a channel may move before a pixel counts as different.
pub const CHANNEL_TOLERANCE: u8 = 8;

/// Checks `img` against the golden PNG at `path`: at most one in 200 of its
/// pixels may differ by more than [`CHANNEL_TOLERANCE`] in a channel.
/// With `update`, writes `img` there instead (look at it before
/// committing). The error says what differs, or why the file did not read.
pub fn check_golden(img: &RgbaImage, path: &Path, update: bool) -> Result<(), String> {
    let name = path.display();
    if update {
        return crate::save_png(img, path).map_err(|e| format!("{name}: {e}"));
    }
    let want = image::open(path)
        .map_err(|e| format!("{name}: {e} (regenerate it with the update switch)"))?
        .to_rgba8();
    if want.dimensions() != img.dimensions() {
        return Err(format!(
            "{name}: {:?}, the image is {:?}",
            want.dimensions(),
            img.dimensions()
        ));
    }
    let off = img
        .pixels()
        .zip(want.pixels())
        .filter(|(a, b)| (0..3).any(|c| a.0[c].abs_diff(b.0[c]) > CHANNEL_TOLERANCE))
        .count();
    let total = (img.width() * img.height()) as usize;
    if off * 200 > total {
        return Err(format!(
            "{off} of {total} pixels differ from {name} by more than {CHANNEL_TOLERANCE}"
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_image_matches_itself_and_not_another() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("g.png");
        let grey = RgbaImage::from_pixel(20, 10, image::Rgba([100, 100, 100, 255]));
        check_golden(&grey, &path, true).unwrap();
        check_golden(&grey, &path, false).unwrap();
        let mut near = grey.clone();
        near.put_pixel(0, 0, image::Rgba([255, 0, 0, 255]));
        check_golden(&near, &path, false).unwrap();
        let white = RgbaImage::from_pixel(20, 10, image::Rgba([255, 255, 255, 255]));
        let e = check_golden(&white, &path, false).unwrap_err();
        assert!(e.contains("200 of 200 pixels"), "{e}");
        let e = check_golden(&RgbaImage::new(5, 5), &path, false).unwrap_err();
        assert!(e.contains("(20, 10)"), "{e}");
    }
}

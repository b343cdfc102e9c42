//! The file formats a figure can be written in, and writing them safely.

use silrrt_core::named::Named;
use std::path::{Path, PathBuf};

/// A figure's file format (`--format png|svg`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum Format {
    /// A raster image, [`crate::text::PX_PER_PT`] pixels per point.
    #[default]
    Png,
    /// A vector document with text as text.
    Svg,
}

impl Named for Format {
    const ALL: &'static [Format] = &[Format::Png, Format::Svg];

    /// The name on the command line, which is also the file extension.
    fn name(self) -> &'static str {
        match self {
            Format::Png => "png",
            Format::Svg => "svg",
        }
    }
}

impl Format {
    /// The format a path's extension names (any case), if any.
    pub fn of_path(path: &Path) -> Option<Format> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        Format::from_name(&ext)
    }

    /// `path` with this format's extension.
    pub fn apply(self, path: &Path) -> PathBuf {
        path.with_extension(self.name())
    }
}

/// Writes an SVG document atomically (a temporary name, then a rename).
pub fn save_svg(svg: &str, path: &Path) -> std::io::Result<()> {
    silrrt_core::io::write_atomic(path, svg.as_bytes())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_and_extensions_round_trip() {
        for &f in Format::ALL {
            assert_eq!(Format::from_name(f.name()), Some(f));
            assert_eq!(
                Format::of_path(&f.apply(Path::new("out/grid.png"))),
                Some(f)
            );
        }
        assert_eq!(Format::of_path(Path::new("a/b.SVG")), Some(Format::Svg));
        assert_eq!(Format::from_name("pdf"), None);
        assert_eq!(Format::of_path(Path::new("grid")), None);
    }
}

//! Pictures in two formats from one drawing: SVG (a string) and PNG (an RGB
//! buffer, encoded when written). A [`Figure`] draws on any plotters backend,
//! so both formats show the same titles, labels and marks.

use super::font;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// A picture format, chosen by a file's extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    Svg,
    Png,
}

impl Format {
    /// Both formats, in the order `spanrod solve --plots` writes them.
    pub const ALL: [Format; 2] = [Format::Svg, Format::Png];

    /// The file extension, without the dot.
    pub fn extension(self) -> &'static str {
        match self {
            Format::Svg => "svg",
            Format::Png => "png",
        }
    }

    /// The format of `path` by its extension (`.svg` or `.png`, any case).
    pub fn of_path(path: &Path) -> Option<Format> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        Format::ALL.into_iter().find(|f| f.extension() == ext)
    }
}

/// A rendered picture, not yet written.
pub enum Picture {
    Svg(String),
    /// Rows of RGB pixels, top row first.
    Png {
        size: (u32, u32),
        rgb: Vec<u8>,
    },
}

/// Something drawn on a root area of a fixed pixel size.
pub trait Figure {
    /// Width and height in pixels.
    fn size(&self) -> (u32, u32);
    /// Draws the figure; the area is already filled white.
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String>;
}

/// A plotting error as the message of a failed picture.
pub fn err<E: std::fmt::Display>(e: E) -> String {
    format!("plot: {e}")
}

/// Renders `figure` in `format`, in memory.
pub fn render<F: Figure + ?Sized>(figure: &F, format: Format) -> Result<Picture, String> {
    font::register()?;
    let size = figure.size();
    match format {
        Format::Svg => {
            let mut svg = String::new();
            {
                let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
                root.fill(&WHITE).map_err(err)?;
                figure.draw(&root)?;
                root.present().map_err(err)?;
            }
            Ok(Picture::Svg(svg))
        }
        Format::Png => {
            let mut rgb = vec![255u8; 3 * size.0 as usize * size.1 as usize];
            {
                let root = BitMapBackend::with_buffer(&mut rgb, size).into_drawing_area();
                root.fill(&WHITE).map_err(err)?;
                figure.draw(&root)?;
                root.present().map_err(err)?;
            }
            Ok(Picture::Png { size, rgb })
        }
    }
}

impl Picture {
    /// Writes the picture to `path` directly (a PNG's path must end in `.png`);
    /// [`crate::batch::Batch::picture`] gives it a temporary path.
    pub(crate) fn write_unstaged(&self, path: &Path) -> Result<(), String> {
        match self {
            Picture::Svg(svg) => std::fs::write(path, svg.as_bytes()).map_err(|e| e.to_string()),
            Picture::Png { size, rgb } => {
                let mut backend = BitMapBackend::new(path, *size);
                backend.blit_bitmap((0, 0), *size, rgb).map_err(err)?;
                backend.present().map_err(err)
                // The backend is dropped here, before the caller renames or
                // removes the file (its drop retries a failed save).
            }
        }
    }
}

//! The one font of every plot: DejaVu Sans, embedded in the binary
//! (`assets/fonts/`, with its licence beside it). plotters' bitmap backend
//! draws text with a registered font and finds no system fonts by itself
//! (the `ab_glyph` feature), and a user's machine may have none; the SVG
//! backend uses the same font to lay out its labels.

use plotters::style::FontStyle;
use std::sync::OnceLock;

/// The family name every plot asks for.
pub const FAMILY: &str = "sans-serif";

static DEJAVU_SANS: &[u8] = include_bytes!("../../../assets/fonts/DejaVuSans.ttf");

/// Registers the embedded font under [`FAMILY`], once per process; later
/// calls return the first call's result.
pub fn register() -> Result<(), String> {
    static REGISTERED: OnceLock<Result<(), String>> = OnceLock::new();
    REGISTERED
        .get_or_init(|| {
            plotters::style::register_font(FAMILY, FontStyle::Normal, DEJAVU_SANS)
                .map_err(|_| "plot: the embedded font DejaVu Sans could not be read".to_string())
        })
        .clone()
}

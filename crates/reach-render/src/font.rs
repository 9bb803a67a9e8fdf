//! The bundled font: DejaVu Sans (Bitstream Vera licence), registered once as plotters'
//! "sans-serif" so no frame ever depends on the fonts of the machine. It lives in the crate
//! (`fonts/`), so that a source package of the crate, or of the Python module that builds
//! it, carries it.

use crate::RenderError;
use std::sync::OnceLock;

/// DejaVu Sans 2.37 from Debian's `fonts-dejavu-core`.
static DEJAVU_SANS: &[u8] = include_bytes!("../fonts/DejaVuSans.ttf");

/// The family name every text style of the renderer uses.
pub const FAMILY: &str = "sans-serif";

/// Font units per em and the ascent-minus-descent height of DejaVu Sans, in font units:
/// ab_glyph scales a font by that height, matplotlib by the em.
const UNITS_PER_EM: f64 = 2048.0;
const HEIGHT_UNITS: f64 = 1901.0 + 483.0;

/// Registers the bundled font (idempotent, thread-safe).
pub fn register() -> Result<(), RenderError> {
    static DONE: OnceLock<bool> = OnceLock::new();
    let ok = *DONE.get_or_init(|| {
        plotters::style::register_font(FAMILY, plotters::style::FontStyle::Normal, DEJAVU_SANS)
            .is_ok()
    });
    if ok {
        Ok(())
    } else {
        Err(RenderError::Font)
    }
}

/// The plotters font size that draws text with an em of `em_px` pixels.
pub fn size_for_em(em_px: f64) -> f64 {
    em_px * HEIGHT_UNITS / UNITS_PER_EM
}

/// The em, in pixels, of text drawn at plotters size `size`.
pub fn em_of_size(size: f64) -> f64 {
    size * UNITS_PER_EM / HEIGHT_UNITS
}

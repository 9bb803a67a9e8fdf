//! The overview figure as SVG (plotters' SVG backend), for papers.

use crate::{draw, font, RenderError, Scene};
use plotters::prelude::*;

/// The scene's overview figure (world, body path, subgoals, start and goal) as SVG text.
pub fn overview_svg(scene: &Scene) -> Result<String, RenderError> {
    font::register()?;
    let mut out = String::new();
    {
        let size = (scene.settings.width, scene.settings.height);
        crate::Frame::blank(size.0, size.1)?; // the same size checks as bitmaps
        let root = SVGBackend::with_string(&mut out, size).into_drawing_area();
        draw::draw_overview(&root, scene)?;
        root.present().map_err(RenderError::draw)?;
    }
    Ok(out)
}

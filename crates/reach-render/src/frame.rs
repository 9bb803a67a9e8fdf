//! Frames as in-memory RGB pixels, drawn with plotters' bitmap backend (no window, no
//! display, no files).

use crate::{draw, RenderError, Scene};
use plotters::prelude::*;

/// Largest frame side the renderer accepts.
pub const MAX_SIDE: u32 = reach_core::MAX_IMAGE_SIDE;

/// An RGB image, 3 bytes a pixel, rows top to bottom.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Frame {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// `width * height * 3` bytes.
    pub rgb: Vec<u8>,
}

impl Frame {
    /// A white frame.
    pub fn blank(width: u32, height: u32) -> Result<Self, RenderError> {
        if width == 0 || height == 0 || width > MAX_SIDE || height > MAX_SIDE {
            return Err(RenderError::FrameSize {
                width,
                height,
                max: MAX_SIDE,
            });
        }
        Ok(Self {
            width,
            height,
            rgb: vec![255; width as usize * height as usize * 3],
        })
    }

    /// The pixel at `(x, y)`.
    pub fn pixel(&self, x: u32, y: u32) -> [u8; 3] {
        let i = (y as usize * self.width as usize + x as usize) * 3;
        [self.rgb[i], self.rgb[i + 1], self.rgb[i + 2]]
    }
}

/// Draws frame `index` of the scene at the scene's frame size.
pub fn render_frame(scene: &Scene, index: usize) -> Result<Frame, RenderError> {
    let mut frame = Frame::blank(scene.settings.width, scene.settings.height)?;
    render_frame_into(scene, index, &mut frame)?;
    Ok(frame)
}

/// Draws frame `index` of the scene into `frame` (whose size it keeps).
pub fn render_frame_into(
    scene: &Scene,
    index: usize,
    frame: &mut Frame,
) -> Result<(), RenderError> {
    let (w, h) = (frame.width, frame.height);
    {
        let root = BitMapBackend::with_buffer(&mut frame.rgb, (w, h)).into_drawing_area();
        draw::draw_frame(&root, scene, index)?;
        root.present().map_err(RenderError::draw)?;
    }
    Ok(())
}

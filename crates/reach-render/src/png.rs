//! PNG encoding and decoding of frames (the `image` crate, PNG only).

use crate::{Frame, RenderError};
use image::codecs::png::{CompressionType, FilterType, PngEncoder};
use image::{ExtendedColorType, ImageEncoder};
use std::path::Path;

/// Encodes a frame as an 8-bit RGB PNG. Fixed encoder settings make the bytes a function
/// of the pixels (for a given version of the encoder in `Cargo.lock`).
pub fn encode(frame: &Frame) -> Result<Vec<u8>, RenderError> {
    let mut out = Vec::with_capacity(frame.rgb.len() / 16);
    PngEncoder::new_with_quality(&mut out, CompressionType::Fast, FilterType::Adaptive)
        .write_image(
            &frame.rgb,
            frame.width,
            frame.height,
            ExtendedColorType::Rgb8,
        )
        .map_err(|e| RenderError::Png {
            path: "<memory>".into(),
            message: e.to_string(),
        })?;
    Ok(out)
}

/// Reads a PNG file into an RGB frame (any PNG colour type is converted).
pub fn read(path: &Path) -> Result<Frame, RenderError> {
    let png_err = |message: String| RenderError::Png {
        path: path.display().to_string(),
        message,
    };
    let bytes = std::fs::read(path).map_err(|e| RenderError::io(path, e))?;
    let img = image::load_from_memory_with_format(&bytes, image::ImageFormat::Png)
        .map_err(|e| png_err(e.to_string()))?
        .into_rgb8();
    Ok(Frame {
        width: img.width(),
        height: img.height(),
        rgb: img.into_raw(),
    })
}

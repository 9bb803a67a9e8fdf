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

/// Largest PNG file read, in bytes.
pub const MAX_PNG_BYTES: u64 = 64 << 20;

/// Reads a PNG file into an RGB frame (any PNG colour type is converted). Files over
/// [`MAX_PNG_BYTES`] and images over [`crate::frame::MAX_SIDE`] pixels a side are refused
/// before decoding, so a file that claims a huge image cannot exhaust memory.
pub fn read(path: &Path) -> Result<Frame, RenderError> {
    let bytes =
        reach_core::read_capped(path, MAX_PNG_BYTES).map_err(|e| RenderError::io(path, e))?;
    decode(&bytes, &path.display().to_string())
}

/// Decodes PNG bytes into an RGB frame, within the same limits as [`read`]; `origin` names
/// the bytes in errors.
pub fn decode(bytes: &[u8], origin: &str) -> Result<Frame, RenderError> {
    let png_err = |message: String| RenderError::Png {
        path: origin.to_string(),
        message,
    };
    let mut reader =
        image::ImageReader::with_format(std::io::Cursor::new(bytes), image::ImageFormat::Png);
    let mut limits = image::Limits::default();
    limits.max_image_width = Some(crate::frame::MAX_SIDE);
    limits.max_image_height = Some(crate::frame::MAX_SIDE);
    limits.max_alloc = Some(1 << 30);
    reader.limits(limits);
    let img = reader
        .decode()
        .map_err(|e| png_err(e.to_string()))?
        .into_rgb8();
    Ok(Frame {
        width: img.width(),
        height: img.height(),
        rgb: img.into_raw(),
    })
}

//! The one error type of the renderer.

use std::path::PathBuf;
use thiserror::Error;

/// Why a frame, a GIF, an SVG or a diff could not be made or written.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum RenderError {
    /// The bundled font could not be parsed (a broken build, never bad input).
    #[error("the bundled font could not be loaded")]
    Font,
    /// The frame size is zero or larger than the renderer allows.
    #[error("frame size {width}x{height} is out of range (1..={max} pixels a side)")]
    FrameSize {
        /// Width asked for.
        width: u32,
        /// Height asked for.
        height: u32,
        /// Largest side allowed.
        max: u32,
    },
    /// A frame index past the plan's last configuration.
    #[error("frame {index} does not exist (the plan has {count} frames)")]
    NoSuchFrame {
        /// Index asked for.
        index: usize,
        /// Number of frames.
        count: usize,
    },
    /// The drawing backend failed.
    #[error("drawing failed: {0}")]
    Draw(String),
    /// A PNG could not be encoded or decoded.
    #[error("{path}: PNG: {message}")]
    Png {
        /// The file (or `<memory>`).
        path: String,
        /// The codec's message.
        message: String,
    },
    /// The GIF encoder failed.
    #[error("GIF: {0}")]
    Gif(#[from] gif::EncodingError),
    /// A file or folder could not be written or read.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
}

impl RenderError {
    /// An I/O error on `path`.
    pub(crate) fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Self::Io {
            path: path.into(),
            source,
        }
    }

    /// A drawing error of any backend.
    pub(crate) fn draw<E: std::error::Error + Send + Sync>(
        e: plotters::drawing::DrawingAreaErrorKind<E>,
    ) -> Self {
        Self::Draw(e.to_string())
    }
}

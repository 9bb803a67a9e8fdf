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
    /// The plan has more frames than one animation may have.
    #[error("the plan has {count} frames; at most {max} are drawn in one animation")]
    TooManyFrames {
        /// Frames the plan would give.
        count: usize,
        /// The cap.
        max: usize,
    },
    /// A smooth-animation option is out of range.
    #[error("smooth animation: {option} {value}: {rule}")]
    SmoothOption {
        /// The option (`fps` or `speed`).
        option: &'static str,
        /// Its value, as given.
        value: String,
        /// What it must be.
        rule: &'static str,
    },
    /// The smooth animation would have more frames than one animation may have.
    #[error(
        "the smooth animation would have {frames} frames ({total_s:.1} s of motion at {speed} s \
         per second of animation, {fps} fps); at most {max} are drawn in one animation: \
         play it at speed {min_speed} or more"
    )]
    SmoothTooLong {
        /// Frames it would have.
        frames: u64,
        /// The cap.
        max: usize,
        /// The plan's execution time (s).
        total_s: f64,
        /// The speed asked for.
        speed: f64,
        /// The frame rate asked for.
        fps: u32,
        /// The least speed (0.1 steps) that keeps it within the cap.
        min_speed: f64,
    },
    /// A trajectory that is not the plan's (another start, or another step).
    #[error(
        "the trajectory does not belong to the plan: {}",
        if *step == 0 { "another start or number of steps".to_string() } else { format!("step {step} ends elsewhere") }
    )]
    TrajectoryMismatch {
        /// The first step that differs (0: the start or the number of steps).
        step: usize,
    },
    /// The plan has no trajectory (a step moves no part, or its robot's model is invalid).
    #[error("the plan has no trajectory: {0}")]
    Timing(#[from] reach_core::PlanTimingError),
    /// The trajectory could not be sampled (too many samples for a trajectory file).
    #[error("the trajectory cannot be sampled: {0}")]
    Sampling(#[from] reach_core::TrajectoryFileError),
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
    #[error("{}: {cause}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The cause (part of the message, not a chained source, so it prints once).
        cause: std::io::Error,
    },
}

impl RenderError {
    /// An I/O error on `path`.
    pub(crate) fn io(path: impl Into<PathBuf>, cause: std::io::Error) -> Self {
        Self::Io {
            path: path.into(),
            cause,
        }
    }

    /// A drawing error of any backend.
    pub(crate) fn draw<E: std::error::Error + Send + Sync>(
        e: plotters::drawing::DrawingAreaErrorKind<E>,
    ) -> Self {
        Self::Draw(e.to_string())
    }
}

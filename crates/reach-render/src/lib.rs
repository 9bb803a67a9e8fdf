//! `reach-render`: draws `reach` plans off-screen, as PNG frames, an animated GIF and an
//! SVG overview figure, in the style of the paper's matplotlib animations.
//!
//! The drawing ([`draw`]) is generic over plotters' `DrawingBackend` and works in world
//! coordinates through a [`Viewport`]; frames are drawn into in-memory RGB buffers
//! ([`frame`]), encoded as PNG ([`png`]) and as a GIF with a fixed palette ([`gif_anim`]),
//! and written atomically ([`output`]). [`diff`] compares folders of frames pixel by
//! pixel; [`bars`] draws a bar chart of plain numbers (the benchmark suite's figure) and
//! [`lines`] line series against one axis (its design study's figure).
//! [`smooth`] samples a plan's timed trajectory into the smooth animation, and
//! [`timeline`] plots its boom lengths and tensions over time; [`view`] writes the whole
//! plan as one self-contained HTML page to scrub through in a browser. Everything is
//! deterministic: the same plan gives the same bytes. The only font
//! is the bundled DejaVu Sans ([`font`]). See `docs/rendering.md`.
#![deny(missing_docs)]

pub mod bars;
pub mod diff;
pub mod draw;
mod error;
pub mod font;
pub mod frame;
pub mod gif_anim;
pub mod lines;
pub mod output;
pub mod palette;
pub mod png;
pub mod pose;
mod scene;
pub mod smooth;
pub mod style;
pub mod svg;
pub mod timeline;
pub mod view;
mod viewport;

pub use error::RenderError;
pub use frame::Frame;
pub use scene::{Scene, DEFAULT_TITLE};
pub use viewport::Viewport;

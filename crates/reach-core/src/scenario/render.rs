//! Render options carried by a scenario (plain data; the drawing lives in `reach-render`).

use serde::{Deserialize, Serialize};

/// How a scenario's plan is drawn. Every field has a default, so `render: ()` is valid.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RenderSettings {
    /// Figure title; `None` gives "ReachBot Task Planning Solution".
    pub title: Option<String>,
    /// Frame width in pixels.
    pub width: u32,
    /// Frame height in pixels.
    pub height: u32,
    /// Draw the y axis running downwards (as the paper's 10x10 figure does).
    pub y_down: bool,
    /// Cells between tick labels; 0 picks one from the grid size.
    pub tick_step: u32,
    /// Delay of each GIF frame, in milliseconds.
    pub frame_ms: u32,
    /// How long the last GIF frame is held, in milliseconds.
    pub hold_last_ms: u32,
    /// Draw swivel dots at both ends of each leg; `None` draws them on small grids only.
    pub swivels: Option<bool>,
    /// Draw the body path with its start and goal labels (the paper's 10x10 figure has none).
    pub show_body_path: bool,
}

impl Default for RenderSettings {
    fn default() -> Self {
        Self {
            title: None,
            width: 600,
            height: 600,
            y_down: false,
            tick_step: 0,
            frame_ms: 100,
            hold_last_ms: 1500,
            swivels: None,
            show_body_path: true,
        }
    }
}

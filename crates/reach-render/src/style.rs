//! Colours and sizes of a frame, taken from the paper's matplotlib figures (colours sampled
//! from its frames; sizes are matplotlib's defaults at 100 dpi).

use plotters::style::RGBColor;

/// Obstacles: matplotlib's `tab:blue`.
pub const OBSTACLE: RGBColor = RGBColor(31, 119, 180);
/// Grid lines: matplotlib's default grid grey.
pub const GRID: RGBColor = RGBColor(176, 176, 176);
/// The body path and its start and goal dots.
pub const PATH: RGBColor = RGBColor(0, 128, 0);
/// The robot's body.
pub const BODY: RGBColor = RGBColor(127, 127, 127);
/// Cells of the ghost (remaining subgoal) configurations.
pub const GHOST: RGBColor = RGBColor(235, 235, 235);
/// Legs and swivel dots of ghosts.
pub const GHOST_LEG: RGBColor = RGBColor(188, 188, 188);
/// Anchor (graspable) cells of a sparse world, drawn as dots.
pub const ANCHOR: RGBColor = RGBColor(90, 90, 90);
/// Legs, swivels, axes and text.
pub const INK: RGBColor = RGBColor(0, 0, 0);
/// The page.
pub const PAPER: RGBColor = RGBColor(255, 255, 255);
/// Feet 1 to 4: blue, red, green, yellow.
pub const FEET: [RGBColor; 4] = [
    RGBColor(0, 0, 255),
    RGBColor(255, 0, 0),
    RGBColor(0, 128, 0),
    RGBColor(235, 235, 0),
];

/// Every colour a frame is drawn with (anti-aliasing blends them with [`PAPER`] and with
/// each other); the GIF palette is built from these.
pub const SCENE_COLOURS: [RGBColor; 12] = [
    OBSTACLE, GRID, PATH, BODY, GHOST, GHOST_LEG, INK, FEET[0], FEET[1], FEET[2], FEET[3], ANCHOR,
];

/// Pixels per point at matplotlib's 100 dpi.
const PX_PER_PT: f64 = 100.0 / 72.0;

/// Title em (12 pt).
pub const TITLE_EM: f64 = 12.0 * PX_PER_PT;
/// Tick label em (10 pt).
pub const TICK_EM: f64 = 10.0 * PX_PER_PT;
/// The `x` of the start and goal labels (matplotlib mathtext at 16 pt).
pub const LABEL_EM: f64 = 16.0 * PX_PER_PT;
/// Tick length (3.5 pt).
pub const TICK_LEN: f64 = 3.5 * PX_PER_PT;
/// Gap between a tick and its label (3.5 pt).
pub const TICK_PAD: f64 = 3.5 * PX_PER_PT;
/// Gap between the axes and the title (6 pt).
pub const TITLE_PAD: f64 = 6.0 * PX_PER_PT;
/// Width of the body path (1.5 pt, matplotlib's default line width).
pub const PATH_WIDTH: u32 = 2;
/// Radius of the start and goal dots.
pub const DOT_RADIUS: u32 = 4;

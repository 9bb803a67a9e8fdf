//! Hard caps on inputs, checked before any work starts.

/// Largest grid width or height accepted.
pub const MAX_GRID_SIDE: i32 = 1024;
/// Most obstacles in a world.
pub const MAX_OBSTACLES: usize = 10_000;
/// Most anchor cells listed in a world.
pub const MAX_ANCHORS: usize = 1 << 20;
/// Largest `max_reach` accepted, in cells.
pub const MAX_REACH: f64 = 64.0;
/// Most steps in a plan file.
pub const MAX_PLAN_STEPS: usize = 100_000;
/// Largest scenario or plan file read, in bytes.
pub const MAX_FILE_BYTES: u64 = 64 << 20;
/// Most points in a scenario's `planner.body_path`, and most `planner.subgoals`.
pub const MAX_GUIDE_POINTS: usize = 100_000;
/// Most cells a given body path (or the polyline through given subgoals) may run through.
pub const MAX_GUIDE_CELLS: u64 = 1 << 22;
/// Largest `inflate` accepted.
pub const MAX_INFLATE: u32 = 64;
/// Largest frame width or height drawn, in pixels (an RGB frame of this size is 48 MiB).
pub const MAX_IMAGE_SIDE: u32 = 4096;
/// Smallest frame width or height drawn, in pixels.
pub const MIN_IMAGE_SIDE: u32 = 16;
/// Most frames one animation may have (the start and one per step).
pub const MAX_FRAMES: usize = 20_000;

/// Most named stations in a world (a library stores a plan per ordered pair).
pub const MAX_STATIONS: usize = 64;

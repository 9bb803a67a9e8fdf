//! The grid world as files write it: its size, rectangular obstacles and (optionally) sparse
//! anchor cells; the robot's parameters.

use super::geometry::{centre, P2};
use super::Cell;
use serde::{Deserialize, Serialize};

/// An axis-aligned obstacle rectangle with integer corners in continuous coordinates.
///
/// A cell is blocked by it when the cell's centre lies in the closed rectangle
/// `[min.x, max.x] x [min.y, max.y]`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Rect {
    /// Lower-left corner.
    pub min: Cell,
    /// Upper-right corner.
    pub max: Cell,
}

impl Rect {
    /// The rectangle between two corners.
    pub const fn new(min: Cell, max: Cell) -> Self {
        Self { min, max }
    }

    /// Doubled lower-left corner.
    pub fn lo2(&self) -> P2 {
        P2::new(2 * i64::from(self.min.x), 2 * i64::from(self.min.y))
    }

    /// Doubled upper-right corner.
    pub fn hi2(&self) -> P2 {
        P2::new(2 * i64::from(self.max.x), 2 * i64::from(self.max.y))
    }

    /// Whether the cell's centre lies in the closed rectangle.
    pub fn blocks(&self, c: Cell) -> bool {
        let p = centre(c);
        let (lo, hi) = (self.lo2(), self.hi2());
        p.x >= lo.x && p.x <= hi.x && p.y >= lo.y && p.y <= hi.y
    }
}

/// The world as written in scenario and plan files.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct World {
    /// Number of columns.
    pub width: i32,
    /// Number of rows.
    pub height: i32,
    /// Obstacle rectangles.
    #[serde(default)]
    pub obstacles: Vec<Rect>,
    /// Graspable cells; `None` means every free cell is graspable (the paper's assumption).
    #[serde(default)]
    pub anchors: Option<Vec<Cell>>,
}

impl World {
    /// An empty `width x height` world.
    pub fn empty(width: i32, height: i32) -> Self {
        Self {
            width,
            height,
            obstacles: Vec::new(),
            anchors: None,
        }
    }

    /// Whether the cell lies inside the grid.
    pub fn contains(&self, c: Cell) -> bool {
        c.x >= 0 && c.y >= 0 && c.x < self.width && c.y < self.height
    }
}

/// The robot's parameters.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Robot {
    /// Maximum boom length, in cells: a foot cell may be at Euclidean distance at most this
    /// from the body cell.
    pub max_reach: f64,
}

impl Robot {
    /// The largest integer squared distance within reach: `dx^2 + dy^2 <= max_reach^2` holds
    /// for integers exactly when `dx^2 + dy^2 <= floor(max_reach^2)`.
    pub fn reach_sq(&self) -> i64 {
        // Saturating float-to-int cast; max_reach is validated to be small and positive.
        (self.max_reach * self.max_reach).floor() as i64
    }

    /// The largest whole number of cells a foot can be from the body along one axis.
    pub fn reach_cells(&self) -> i32 {
        self.max_reach.floor() as i32
    }
}

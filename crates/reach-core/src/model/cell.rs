//! Grid cells.

use serde::{Deserialize, Serialize};
use std::fmt;

/// A grid cell `(x, y)`: it spans `[x, x+1] x [y, y+1]` and its centre is `(x+1/2, y+1/2)`.
///
/// Written as a two-element tuple in files: `(4, 4)` in RON, `[4, 4]` in JSON.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(from = "(i32, i32)", into = "(i32, i32)")]
pub struct Cell {
    /// Column, counted from the left edge of the grid.
    pub x: i32,
    /// Row, counted from the bottom edge of the grid.
    pub y: i32,
}

impl Cell {
    /// The cell `(x, y)`.
    pub const fn new(x: i32, y: i32) -> Self {
        Self { x, y }
    }

    /// This cell moved by `(dx, dy)`.
    pub const fn offset(self, dx: i32, dy: i32) -> Self {
        Self::new(self.x + dx, self.y + dy)
    }

    /// Squared Euclidean distance between the two cells (exact, in cell units).
    pub fn dist_sq(self, other: Cell) -> i64 {
        let dx = i64::from(self.x) - i64::from(other.x);
        let dy = i64::from(self.y) - i64::from(other.y);
        dx * dx + dy * dy
    }

    /// Manhattan (L1) distance between the two cells.
    pub fn l1(self, other: Cell) -> i64 {
        (i64::from(self.x) - i64::from(other.x)).abs()
            + (i64::from(self.y) - i64::from(other.y)).abs()
    }

    /// Chebyshev (L-infinity) distance between the two cells.
    pub fn linf(self, other: Cell) -> i64 {
        (i64::from(self.x) - i64::from(other.x))
            .abs()
            .max((i64::from(self.y) - i64::from(other.y)).abs())
    }
}

impl From<(i32, i32)> for Cell {
    fn from((x, y): (i32, i32)) -> Self {
        Self::new(x, y)
    }
}

impl From<Cell> for (i32, i32) {
    fn from(c: Cell) -> Self {
        (c.x, c.y)
    }
}

impl fmt::Display for Cell {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "({}, {})", self.x, self.y)
    }
}

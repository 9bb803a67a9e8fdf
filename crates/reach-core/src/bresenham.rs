//! Bresenham lines between cells, as the `bresenham` Python package draws them (the paper's
//! reference uses it for line of sight, so the same cells are tested).

use crate::Cell;

/// The cells of the Bresenham line from `a` to `b`, both ends included, starting at `a`.
///
/// ```
/// use reach_core::{bresenham, Cell};
/// let cells: Vec<Cell> = bresenham::line(Cell::new(0, 0), Cell::new(4, 2)).collect();
/// assert_eq!(cells, [(0, 0), (1, 1), (2, 1), (3, 2), (4, 2)].map(Cell::from));
/// ```
pub fn line(a: Cell, b: Cell) -> impl Iterator<Item = Cell> {
    let (dx, dy) = (
        i64::from(b.x) - i64::from(a.x),
        i64::from(b.y) - i64::from(a.y),
    );
    let xsign = if dx > 0 { 1 } else { -1 };
    let ysign = if dy > 0 { 1 } else { -1 };
    let (mut dx, mut dy) = (dx.abs(), dy.abs());
    let (xx, xy, yx, yy) = if dx > dy {
        (xsign, 0, 0, ysign)
    } else {
        std::mem::swap(&mut dx, &mut dy);
        (0, ysign, xsign, 0)
    };
    let mut d = 2 * dy - dx;
    let mut y = 0i64;
    (0..=dx).map(move |x| {
        let cell = Cell::new(
            (i64::from(a.x) + x * xx + y * yx) as i32,
            (i64::from(a.y) + x * xy + y * yy) as i32,
        );
        if d >= 0 {
            y += 1;
            d -= 2 * dx;
        }
        d += 2 * dy;
        cell
    })
}

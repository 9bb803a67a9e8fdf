//! Line of sight between body cells: Bresenham lines, as the `bresenham` Python package
//! draws them (the paper's reference uses it for line of sight, so the same cells are
//! tested), and the visibility test that goes with each level of the body path.

use super::body_path::{BodyMoves, BodyRoute, Inflated};
use crate::{Cell, Env};

/// The cells of the Bresenham line from `a` to `b`, both ends included, starting at `a`.
///
/// ```
/// use reach_core::guide::bresenham;
/// use reach_core::Cell;
/// let cells: Vec<Cell> = bresenham(Cell::new(0, 0), Cell::new(4, 2)).collect();
/// assert_eq!(cells, [(0, 0), (1, 1), (2, 1), (3, 2), (4, 2)].map(Cell::from));
/// ```
pub fn bresenham(a: Cell, b: Cell) -> impl Iterator<Item = Cell> {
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

/// The line-of-sight test that goes with a body path found at `route`: the reference's
/// Bresenham line clear of obstacles grown by the path's inflation (for a given path, the
/// planner's `inflate`), or, for the uninflated levels, a Bresenham line of cells the body
/// may stand on.
pub(crate) fn visibility<'a>(
    env: &'a Env,
    moves: BodyMoves,
    route: BodyRoute,
    inflate: u32,
) -> impl Fn(Cell, Cell) -> bool + 'a {
    let grown = match route {
        BodyRoute::Inflated(k) => Some(k),
        BodyRoute::Given => Some(inflate),
        BodyRoute::Cells | BodyRoute::Hops => None,
    };
    move |a, b| match grown {
        Some(k) => Inflated::new(env, k).line_of_sight(a, b),
        None => bresenham(a, b).all(|c| moves.can_stand(env, c)),
    }
}

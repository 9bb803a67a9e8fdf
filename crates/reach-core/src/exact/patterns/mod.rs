//! The strong admissible heuristic: exact distances in projections onto (body, foot i,
//! foot j), combined over the three pairings of the four feet.
//!
//! A projected state `(b, fi, fj)` is valid when some placement of the other two feet
//! completes it to a legal configuration. Projected moves: foot i (or j) to any cell that
//! keeps the state valid, cost 2; the body to `b'` when one completion is legal at both `b`
//! and `b'` (the feet stay put), cost 1. `D_ij` is the exact distance to the goal's
//! projection. Every real action costs exactly 2 across the two patterns of a pairing
//! `{ij, kl}` (a foot move 2 in its own pattern and 0 in the other, a body move 1 in each),
//! and every real path maps to a path in each projection, so `D_ij + D_kl <= 2 * h*` and
//! `ceil((D_ij + D_kl) / 2)` is admissible; so is the max over the three pairings. Each term
//! changes by at most 2 along a real action, so the bound is also consistent. The proof is
//! written out in `docs/search.md`.
//!
//! The projection uses the paper profile's translation invariance: completions are
//! enumerated once over offsets from the body (bit masks over the `(2R+1)^2` offsets, so
//! `R <= 5`), and a world enters only through which cells are free. The tables are built
//! for a world window (the whole grid for `astar`, a box around a segment for `hybrid`) and
//! a goal: a full configuration, or every valid state whose body is on a cell.
//!
//! `shapes.rs` holds what depends only on the reach ([`PatternShapes`], built once and shared
//! through a [`TableCache`](super::TableCache)); `tables.rs` the distances for one goal and
//! window ([`Patterns`]), each table filled by the bucketed Dijkstra of `dijkstra.rs`.

mod dijkstra;
mod shapes;
mod tables;

pub use shapes::PatternShapes;
pub use tables::Patterns;

use crate::{Cell, Config};

/// The goal the distances are measured to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PatternGoal {
    /// The projections of this configuration.
    Config(Config),
    /// Every valid projected state with the body on this cell.
    Body(Cell),
}

pub(super) const NONE: u32 = u32::MAX;
pub(super) const FAR: u16 = u16::MAX;

/// The three ways to split four feet into two pairs, as indices into `PAIRS`: top and
/// bottom feet, left and right feet, the diagonals.
pub const PAIRINGS: [(usize, usize); 3] = [(0, 5), (1, 4), (2, 3)];

/// Every pairing, the strongest bound.
pub const ALL_PAIRINGS: &[usize] = &[0, 1, 2];

/// The pairings `astar` uses: top/bottom and left/right pairs. The diagonal pairing (the
/// largest table) adds almost nothing to the other two: A* expansions within 1% on the
/// measured maps (cluttered 698,282 against 698,221 with all three) for 60% of the table
/// work.
pub const ASTAR_PAIRINGS: &[usize] = &[0, 1];

/// The set bits of a mask, lowest first.
pub(super) fn bits(mut m: u128) -> impl Iterator<Item = u32> {
    std::iter::from_fn(move || {
        (m != 0).then(|| {
            let b = m.trailing_zeros();
            m &= m - 1;
            b
        })
    })
}

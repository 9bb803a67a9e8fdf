//! The paper profile's rules as tables over foot offsets from the body: every paper rule
//! except "inside the grid" and "not blocked" is invariant under translation, so whether a
//! foot at an offset is in reach and clear of the body, and whether two legs cross, is
//! computed once per reach and looked up by the fast successor generator
//! ([`MoveGen`](super::moves::MoveGen)) and the pattern tables.

use super::packing::Packing;
use crate::model::geometry::{body_plus, segments_intersect, Segment, P2};
use crate::model::CORNER_OFFSETS;
use crate::search::{Budget, Limit, Termination};
use crate::Cell;

/// The six unordered pairs of feet, in table order.
pub const PAIRS: [(usize, usize); 6] = [(0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3)];

/// Index of the pair `{i, j}` in [`PAIRS`].
pub fn pair_index(i: usize, j: usize) -> usize {
    let (a, b) = if i < j { (i, j) } else { (j, i) };
    PAIRS.iter().position(|&p| p == (a, b)).expect("i != j")
}

/// Translation-invariant tables of the paper profile over foot offsets from the body.
#[derive(Clone, Debug)]
pub struct ShapeTables {
    pub(super) n: usize,
    pub(super) reach: Vec<bool>,
    pub(super) plus_ok: [Vec<bool>; 4],
    pub(super) cross: Vec<Vec<u64>>,
    /// `(dx, dy)` of each offset index.
    pub(super) dxy: Vec<(i32, i32)>,
    /// Sides of the body each offset lies on: bit 0 left, 1 right, 2 below, 3 above.
    pub(super) dirs: Vec<u8>,
    /// Per foot, the offsets within reach whose leg clears the body.
    pub(super) foot_cands: [Vec<u32>; 4],
    /// Offsets within reach (not the body's own cell), in index order.
    pub disc: Vec<u32>,
}

/// Most offsets the cross tables are built for (`(2R+1)^2`, reach up to 31 cells).
pub(crate) const MAX_OFFSETS: usize = 4096;

impl ShapeTables {
    /// The tables, or `None` when the reach is too long for them.
    pub fn new(pk: Packing, reach_sq: i64) -> Option<Self> {
        Self::budgeted(pk, reach_sq, &Termination::start(Budget::default())).unwrap_or(None)
    }

    /// Bytes the tables for `n` offsets hold (the cross tables dominate: `6 n^2 / 8`).
    pub fn bytes_for(n: usize) -> u64 {
        (PAIRS.len() * (n * n).div_ceil(64) * 8 + n * 64) as u64
    }

    /// [`new`](Self::new), checking `term` while the cross tables are built (a second at
    /// reach 25, growing as the fourth power of the reach).
    pub fn budgeted(pk: Packing, reach_sq: i64, term: &Termination) -> Result<Option<Self>, Limit> {
        let n = pk.offsets();
        if n > MAX_OFFSETS {
            return Ok(None);
        }
        let off = |i: u32| pk.offset(i);
        let reach: Vec<bool> = (0..n as u32)
            .map(|i| {
                let (dx, dy) = off(i);
                (dx, dy) != (0, 0) && i64::from(dx * dx + dy * dy) <= reach_sq
            })
            .collect();
        let disc: Vec<u32> = (0..n as u32).filter(|&i| reach[i as usize]).collect();
        // Legs relative to a body at the origin, in doubled coordinates.
        let leg = |foot: usize, i: u32| {
            let (cx, cy) = CORNER_OFFSETS[foot];
            let (dx, dy) = off(i);
            Segment::new(
                P2::new(2 * i64::from(cx), 2 * i64::from(cy)),
                P2::new(2 * i64::from(dx) + 1, 2 * i64::from(dy) + 1),
            )
        };
        let plus = body_plus(Cell::new(0, 0));
        let plus_ok: [Vec<bool>; 4] = std::array::from_fn(|foot| {
            (0..n as u32)
                .map(|i| !plus.iter().any(|&p| segments_intersect(leg(foot, i), p)))
                .collect()
        });
        let words = (n * n).div_ceil(64);
        let mut cross = Vec::with_capacity(PAIRS.len());
        for &(a, b) in &PAIRS {
            let mut bits = vec![0u64; words];
            for &i in &disc {
                if let Some(limit) = term.exceeded(0, 0) {
                    return Err(limit);
                }
                for &j in &disc {
                    if segments_intersect(leg(a, i), leg(b, j)) {
                        let k = i as usize * n + j as usize;
                        bits[k / 64] |= 1 << (k % 64);
                    }
                }
            }
            cross.push(bits);
        }
        let dxy: Vec<(i32, i32)> = (0..n as u32).map(off).collect();
        let dirs = dxy
            .iter()
            .map(|&(dx, dy)| {
                u8::from(dx < 0)
                    | u8::from(dx > 0) << 1
                    | u8::from(dy < 0) << 2
                    | u8::from(dy > 0) << 3
            })
            .collect();
        let foot_cands = std::array::from_fn(|i| {
            disc.iter()
                .copied()
                .filter(|&o| plus_ok[i][o as usize])
                .collect()
        });
        Ok(Some(Self {
            n,
            reach,
            plus_ok,
            cross,
            dxy,
            dirs,
            foot_cands,
            disc,
        }))
    }

    /// Whether offset `o` is within reach of the body (and not the body's cell).
    #[inline]
    pub fn in_reach(&self, o: u32) -> bool {
        self.reach[o as usize]
    }

    /// Whether the leg of foot `i` at offset `o` stays clear of the body's centre lines.
    #[inline]
    pub fn plus_ok(&self, i: usize, o: u32) -> bool {
        self.plus_ok[i][o as usize]
    }

    /// Whether the legs of feet `i < j` at offsets `oi`, `oj` intersect.
    #[inline]
    pub fn crosses(&self, i: usize, oi: u32, j: usize, oj: u32) -> bool {
        let (p, a, b) = if i < j {
            (pair_index(i, j), oi, oj)
        } else {
            (pair_index(j, i), oj, oi)
        };
        let k = a as usize * self.n + b as usize;
        self.cross[p][k / 64] >> (k % 64) & 1 == 1
    }

    /// Whether two feet at these offsets are compatible: both within reach, different
    /// cells, legs clear of the body and of each other.
    #[inline]
    pub fn pair_ok(&self, i: usize, oi: u32, j: usize, oj: u32) -> bool {
        oi != oj
            && self.in_reach(oi)
            && self.in_reach(oj)
            && self.plus_ok(i, oi)
            && self.plus_ok(j, oj)
            && !self.crosses(i, oi, j, oj)
    }

    /// The bounding-box tension rule on offsets: some foot left of, right of, below and
    /// above the body.
    pub fn tension_ok(&self, offs: &[u32; 4]) -> bool {
        offs.iter().fold(0u8, |m, &o| m | self.dirs[o as usize]) == 0b1111
    }

    /// `(dx, dy)` of an offset index.
    pub fn dxy(&self, o: u32) -> (i32, i32) {
        self.dxy[o as usize]
    }

    /// Every translation-invariant paper rule on four offsets.
    pub fn shape_ok(&self, offs: &[u32; 4]) -> bool {
        PAIRS
            .iter()
            .all(|&(i, j)| self.pair_ok(i, offs[i], j, offs[j]))
            && self.tension_ok(offs)
    }
}

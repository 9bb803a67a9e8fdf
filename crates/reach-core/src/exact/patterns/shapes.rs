//! The world-independent part of the projections: which offset pairs of two feet some
//! placement of the other two completes to a legal shape, those completions as bit masks,
//! and the body moves some completion allows at both ends. Depends only on the reach.

use super::{bits, NONE};
use crate::exact::moves::MoveGen;
use crate::exact::offset_tables::PAIRS;
use crate::exact::packing::Packing;
use crate::search::{Budget, Limit, Reservation, Termination};
use crate::Cell;

#[derive(Clone, Copy, Debug)]
pub(super) struct BodyMove {
    pub(super) dx: i8,
    pub(super) dy: i8,
    pub(super) pid2: u32,
}

/// The world-independent part of one projection (body, foot i, foot j): the pairs of
/// offsets `(oi, oj)` that some `(ok, ol)` completes to a legal shape, those completions as
/// bit masks, and the body moves some completion allows at both ends.
#[derive(Debug)]
pub(super) struct ShapePattern {
    pub(super) i: usize,
    pub(super) j: usize,
    /// Pair id of `(oi, oj)` (index `oi * n + oj`), or `NONE`.
    pub(super) pid: Vec<u32>,
    pub(super) pairs: Vec<(u32, u32)>,
    /// `comp[pid * n + ok]`: the `ol` completing `(oi, oj, ok)`.
    pub(super) comp: Vec<u128>,
    /// Per pair, the `ok` with some completion.
    pub(super) nonempty: Vec<u128>,
    pub(super) moves_start: Vec<usize>,
    pub(super) moves: Vec<BodyMove>,
}

/// Everything about the projections that depends only on the reach: built once per reach
/// in a process (the exact planners cache it) and shared by every table built from it (the
/// `hybrid` planner builds one set of tables per segment).
#[derive(Debug)]
pub struct PatternShapes {
    pub(super) n: usize,
    pub(super) r: i32,
    pub(super) side: i32,
    /// `cm[(a * n + oa) * 4 + b]`: offsets of foot b compatible with foot a at `oa`.
    pub(super) cm: Vec<u128>,
    pub(super) colmask: Vec<u128>,
    pub(super) disc: Vec<u32>,
    pub(super) pats: Vec<ShapePattern>,
}

impl PatternShapes {
    /// The shapes for a problem's fast move tables, or `None` when the fast path is not in
    /// use (a profile other than `paper`) or the reach is longer than 5 cells.
    pub fn new(moves: &MoveGen<'_>) -> Option<Self> {
        let unlimited = Termination::start(Budget::default());
        Self::budgeted(moves, &unlimited)
            .ok()
            .flatten()
            .map(|(s, _)| s)
    }

    /// [`new`](Self::new) within a solve's budget: each projection's bytes are reserved
    /// in the memory ledger as soon as it is built (so the ledger runs at most one
    /// projection, about 5 MB at reach 5, behind), and the clock is checked between
    /// projections. The reservation is returned with the shapes.
    pub fn budgeted(
        moves: &MoveGen<'_>,
        term: &Termination,
    ) -> Result<Option<(Self, Reservation)>, Limit> {
        let Some(t) = moves.shapes() else {
            return Ok(None);
        };
        let pk = moves.packing();
        let n = pk.offsets();
        if n > 128 {
            return Ok(None);
        }
        let (r, side) = (pk.reach_cells(), pk.side());
        let mut cm = vec![0u128; 4 * n * 4];
        for a in 0..4 {
            for &oa in &t.disc {
                for b in (0..4).filter(|&b| b != a) {
                    cm[(a * n + oa as usize) * 4 + b] = t
                        .disc
                        .iter()
                        .filter(|&&ob| t.pair_ok(a, oa, b, ob))
                        .fold(0u128, |m, &ob| m | 1 << ob);
                }
            }
        }
        let mut dir = [0u128; 4];
        for &o in &t.disc {
            let (dx, dy) = pk.offset(o);
            for (k, cond) in [dx < 0, dx > 0, dy < 0, dy > 0].into_iter().enumerate() {
                if cond {
                    dir[k] |= 1 << o;
                }
            }
        }
        let all = if n == 128 {
            u128::MAX
        } else {
            (1u128 << n) - 1
        };
        let colmask = (-2 * r..=2 * r)
            .map(|ddx| {
                (0..n as u32)
                    .filter(|&o| (pk.offset(o).0 - ddx).abs() <= r)
                    .fold(0u128, |m, o| m | 1 << o)
                    & all
            })
            .collect();
        let mut shapes = Self {
            n,
            r,
            side,
            cm,
            colmask,
            disc: t.disc.clone(),
            pats: Vec::with_capacity(6),
        };
        let mut held = term.reserve(shapes.bytes())?;
        for &(i, j) in &PAIRS {
            if let Some(limit) = term.exceeded(0, 0) {
                return Err(limit);
            }
            let p = shapes.shape_pattern(&pk, &dir, i, j);
            held.grow(ShapePattern::bytes(&p))?;
            shapes.pats.push(p);
        }
        Ok(Some((shapes, held)))
    }

    pub(super) fn cm(&self, a: usize, oa: u32, b: usize) -> u128 {
        self.cm[(a * self.n + oa as usize) * 4 + b]
    }

    /// `x` over offsets from `b + d` as a mask over offsets from `b`.
    pub(super) fn shift(&self, x: u128, dx: i32, dy: i32) -> u128 {
        let k = dy * self.side + dx;
        let y = if k >= 0 { x << k } else { x >> -k };
        y & self.colmask[(dx + 2 * self.r) as usize]
    }

    /// Whether some completion `(ok, ol)` with cells free (`mb`, offsets from `b`) is legal
    /// with pair `p1` at `b` and with pair `p2` at `b + d`.
    pub(super) fn edge(
        &self,
        sp: &ShapePattern,
        p1: usize,
        p2: usize,
        dx: i32,
        dy: i32,
        mb: u128,
    ) -> bool {
        let n = self.n;
        let ks = sp.nonempty[p1] & mb & self.shift(sp.nonempty[p2], dx, dy);
        let didx = dy * self.side + dx;
        bits(ks).any(|ok| {
            let other = sp.comp[p2 * n + (ok as i32 - didx) as usize];
            sp.comp[p1 * n + ok as usize] & mb & self.shift(other, dx, dy) != 0
        })
    }

    fn shape_pattern(&self, pk: &Packing, dir: &[u128; 4], i: usize, j: usize) -> ShapePattern {
        let n = self.n;
        let mut rest = (0..4).filter(|&f| f != i && f != j);
        let (k, l) = (
            rest.next().expect("two left"),
            rest.next().expect("two left"),
        );
        let mut sp = ShapePattern {
            i,
            j,
            pid: vec![NONE; n * n],
            pairs: Vec::new(),
            comp: Vec::new(),
            nonempty: Vec::new(),
            moves_start: Vec::new(),
            moves: Vec::new(),
        };
        let mut row = vec![0u128; n];
        for &oi in &self.disc {
            for oj in bits(self.cm(i, oi, j)) {
                let mut ne = 0u128;
                row.fill(0);
                for ok in bits(self.cm(i, oi, k) & self.cm(j, oj, k)) {
                    let mut ml = self.cm(i, oi, l) & self.cm(j, oj, l) & self.cm(k, ok, l);
                    // The tension box: whatever side the three feet leave empty, foot l fills.
                    let mut have = [false; 4];
                    for o in [oi, oj, ok] {
                        let (dx, dy) = pk.offset(o);
                        have[0] |= dx < 0;
                        have[1] |= dx > 0;
                        have[2] |= dy < 0;
                        have[3] |= dy > 0;
                    }
                    for (side, &h) in have.iter().enumerate() {
                        if !h {
                            ml &= dir[side];
                        }
                    }
                    if ml != 0 {
                        row[ok as usize] = ml;
                        ne |= 1 << ok;
                    }
                }
                if ne != 0 {
                    sp.pid[oi as usize * n + oj as usize] = sp.pairs.len() as u32;
                    sp.pairs.push((oi, oj));
                    sp.comp.extend_from_slice(&row);
                    sp.nonempty.push(ne);
                }
            }
        }
        for p1 in 0..sp.pairs.len() {
            sp.moves_start.push(sp.moves.len());
            let (oi, oj) = sp.pairs[p1];
            let ((ix, iy), (jx, jy)) = (pk.offset(oi), pk.offset(oj));
            for dy in -2 * self.r..=2 * self.r {
                for dx in -2 * self.r..=2 * self.r {
                    if (dx, dy) == (0, 0)
                        || !pk.in_square(ix - dx, iy - dy)
                        || !pk.in_square(jx - dx, jy - dy)
                    {
                        continue;
                    }
                    let q = pk.offset_index(ix - dx, iy - dy) as usize * n
                        + pk.offset_index(jx - dx, jy - dy) as usize;
                    let p2 = sp.pid[q];
                    if p2 != NONE && self.edge(&sp, p1, p2 as usize, dx, dy, u128::MAX) {
                        sp.moves.push(BodyMove {
                            dx: dx as i8,
                            dy: dy as i8,
                            pid2: p2,
                        });
                    }
                }
            }
        }
        sp.moves_start.push(sp.moves.len());
        sp
    }

    /// The number of legal configurations of the world, from the completion masks of the
    /// first projection (body, foot1, foot2): per free body cell, per pair of free offsets,
    /// per free `o3`, the free `o4` completing them. A third way to count them (the tests
    /// also count with the constraint checks and with the move tables).
    pub fn count_legal(&self, moves: &MoveGen<'_>) -> u64 {
        let pk = moves.packing();
        let (w, h) = moves.world_size();
        let sp = &self.pats[0];
        let inside = |c: Cell| c.x >= 0 && c.y >= 0 && c.x < w && c.y < h;
        let mut total = 0u64;
        for bi in 0..pk.cells() as u32 {
            let b = pk.cell(bi);
            if !moves.free_index(bi) {
                continue;
            }
            let mb = self
                .disc
                .iter()
                .filter(|&&o| {
                    let (dx, dy) = pk.offset(o);
                    let c = b.offset(dx, dy);
                    inside(c) && moves.foot_free_index(pk.cell_index(c))
                })
                .fold(0u128, |m, &o| m | 1 << o);
            for (p, &(oi, oj)) in sp.pairs.iter().enumerate() {
                if mb >> oi & 1 == 0 || mb >> oj & 1 == 0 {
                    continue;
                }
                for ok in bits(sp.nonempty[p] & mb) {
                    total += u64::from((sp.comp[p * self.n + ok as usize] & mb).count_ones());
                }
            }
        }
        total
    }

    /// Bytes held.
    pub fn bytes(&self) -> u64 {
        let own = (self.cm.len() + self.colmask.len()) * 16 + self.disc.len() * 4;
        own as u64 + self.pats.iter().map(ShapePattern::bytes).sum::<u64>()
    }
}

impl ShapePattern {
    pub(super) fn bytes(&self) -> u64 {
        (self.pid.len() * 4
            + self.pairs.len() * 8
            + (self.comp.len() + self.nonempty.len()) * 16
            + self.moves_start.len() * 8
            + self.moves.len() * std::mem::size_of::<BodyMove>()) as u64
    }
}

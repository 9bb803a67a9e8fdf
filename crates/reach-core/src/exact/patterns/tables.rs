//! The pattern tables for one goal and one window of the world: the exact distance of
//! every projected state to the goal's projection, and the bound they give a configuration.

use super::dijkstra::build_pattern;
use super::shapes::PatternShapes;
use super::{PatternGoal, FAR, NONE, PAIRINGS};
use crate::exact::moves::MoveGen;
use crate::exact::packing::Packing;
use crate::search::{Limit, Reservation, Termination};
use crate::Cell;
use std::sync::atomic::AtomicU8;

/// One projection's distances.
#[derive(Debug)]
pub(super) struct Pattern {
    pub(super) i: usize,
    pub(super) j: usize,
    pub(super) pid: Vec<u32>,
    pub(super) npairs: usize,
    /// Distance (doubled units) per window cell and pair id; 0 for invalid states (never
    /// asked for: legal configurations project to valid states).
    pub(super) dist: Vec<u16>,
}

/// The pattern tables for one goal and window.
#[derive(Debug)]
pub struct Patterns {
    n: usize,
    lo: Cell,
    ww: i32,
    wh: i32,
    whole: bool,
    pats: Vec<Pattern>,
    /// Pairs of positions in `pats` that make a pairing.
    pairings: Vec<(usize, usize)>,
    bytes: u64,
    /// Projected states settled while building (all patterns).
    pub settled: u64,
    /// The tables' bytes in the memory ledger of the solve that built them.
    _held: Reservation,
}

/// The world, window and goal of one build.
pub(super) struct Frame<'a> {
    pub(super) shapes: &'a PatternShapes,
    pub(super) pk: Packing,
    /// Free, in-reach offsets per window cell (0 when the cell itself is not free).
    pub(super) free: Vec<u128>,
    pub(super) lo: Cell,
    pub(super) ww: i32,
    pub(super) wh: i32,
    pub(super) goal: PatternGoal,
    /// The limit that stopped the first build to fail (0: none yet), so the others stop
    /// too and report the same limit.
    pub(super) failed: AtomicU8,
}

impl Frame<'_> {
    pub(super) fn local(&self, c: Cell) -> Option<usize> {
        let (x, y) = (c.x - self.lo.x, c.y - self.lo.y);
        (x >= 0 && y >= 0 && x < self.ww && y < self.wh).then(|| (y * self.ww + x) as usize)
    }

    pub(super) fn cell(&self, l: usize) -> Cell {
        Cell::new(
            self.lo.x + l as i32 % self.ww,
            self.lo.y + l as i32 / self.ww,
        )
    }
}

impl Patterns {
    /// Builds the tables of the given pairings (indices into [`PAIRINGS`]; two tables
    /// each) toward `goal` for bodies inside `window`; `Err` when the budget ran out. They
    /// are built on up to two threads (the result does not depend on it).
    ///
    /// Memory: the kept tables (a `u16` per window cell and projected pair, so about
    /// 4 kB per cell and table at reach 5) and the per-cell free masks are reserved in
    /// `term`'s ledger before anything is allocated, and each build's scratch space (clique
    /// flags, the Dijkstra's bucket queues) as it grows; the clock is checked every window
    /// cell while states are classified and every 1024 states settled.
    pub fn build(
        moves: &MoveGen<'_>,
        shapes: &PatternShapes,
        goal: PatternGoal,
        window: (Cell, Cell),
        pairings: &[usize],
        term: &Termination,
    ) -> Result<Self, Limit> {
        let which: Vec<usize> = pairings
            .iter()
            .filter_map(|&p| PAIRINGS.get(p))
            .flat_map(|&(a, b)| [a, b])
            .collect();
        let pk = moves.packing();
        let (lo, hi) = window;
        let (ww, wh) = ((hi.x - lo.x + 1).max(1), (hi.y - lo.y + 1).max(1));
        let (w, h) = moves.world_size();
        let cells = (ww * wh) as u64;
        let kept: u64 = which
            .iter()
            .map(|&p| {
                cells * shapes.pats[p].pairs.len() as u64 * 2 + shapes.pats[p].pid.len() as u64 * 4
            })
            .sum();
        let held = term.reserve(kept + cells * 16)?;
        let inside = |c: Cell| c.x >= 0 && c.y >= 0 && c.x < w && c.y < h;
        let body_ok = |c: Cell| inside(c) && moves.free_index(pk.cell_index(c));
        let foot_ok = |c: Cell| inside(c) && moves.foot_free_index(pk.cell_index(c));
        let free = (0..(ww * wh) as usize)
            .map(|l| {
                let b = Cell::new(lo.x + l as i32 % ww, lo.y + l as i32 / ww);
                if !body_ok(b) {
                    return 0;
                }
                shapes
                    .disc
                    .iter()
                    .filter(|&&o| {
                        let (dx, dy) = pk.offset(o);
                        foot_ok(b.offset(dx, dy))
                    })
                    .fold(0u128, |m, &o| m | 1 << o)
            })
            .collect();
        let frame = Frame {
            shapes,
            pk,
            free,
            lo,
            ww,
            wh,
            goal,
            failed: AtomicU8::new(0),
        };
        let threads = std::thread::available_parallelism().map_or(1, |n| n.get().min(2));
        let results: Vec<Result<(Pattern, u64), Limit>> = if threads > 1 {
            let mut slots: Vec<Option<Result<(Pattern, u64), Limit>>> =
                which.iter().map(|_| None).collect();
            std::thread::scope(|scope| {
                let (frame, which) = (&frame, &which);
                let handles: Vec<_> = (0..threads)
                    .map(|t| {
                        scope.spawn(move || {
                            (t..which.len())
                                .step_by(threads)
                                .map(|k| (k, build_pattern(frame, which[k], term)))
                                .collect::<Vec<_>>()
                        })
                    })
                    .collect();
                for h in handles {
                    for (p, r) in h.join().unwrap_or_default() {
                        slots[p] = Some(r);
                    }
                }
            });
            slots
                .into_iter()
                .map(|r| r.unwrap_or(Err(Limit::Memory)))
                .collect()
        } else {
            which
                .iter()
                .map(|&p| build_pattern(&frame, p, term))
                .collect()
        };
        let mut out = Self {
            n: shapes.n,
            lo,
            ww,
            wh,
            whole: lo == Cell::new(0, 0) && (ww, wh) == (w, h),
            pats: Vec::with_capacity(which.len()),
            pairings: (0..which.len() / 2).map(|k| (2 * k, 2 * k + 1)).collect(),
            bytes: held.bytes(),
            settled: 0,
            _held: held,
        };
        for r in results {
            let (p, settled) = r?;
            out.settled += settled;
            out.pats.push(p);
        }
        Ok(out)
    }

    /// Bytes the tables hold (the shared shapes not included).
    pub fn bytes(&self) -> u64 {
        self.bytes
    }

    /// The bound for a packed configuration (0 for a body outside the window), or `None`
    /// when some projection cannot reach the goal (no plan from there).
    pub fn h(&self, pk: &Packing, key: u64) -> Option<u32> {
        let (body, offs) = pk.unpack(key);
        let l = if self.whole {
            body as usize
        } else {
            let b = pk.cell(body);
            let (x, y) = (b.x - self.lo.x, b.y - self.lo.y);
            if x < 0 || y < 0 || x >= self.ww || y >= self.wh {
                return Some(0);
            }
            (y * self.ww + x) as usize
        };
        let mut d = [0u32; 6];
        for (k, p) in self.pats.iter().enumerate() {
            let pid = p.pid[offs[p.i] as usize * self.n + offs[p.j] as usize];
            if pid == NONE {
                return None;
            }
            let v = p.dist[l * p.npairs + pid as usize];
            if v == FAR {
                return None;
            }
            d[k] = u32::from(v);
        }
        Some(
            self.pairings
                .iter()
                .map(|&(a, b)| (d[a] + d[b]).div_ceil(2))
                .max()
                .unwrap_or(0),
        )
    }
}

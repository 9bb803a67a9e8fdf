//! The pattern tables for one goal and one window of the world: the exact distance of
//! every projected state to the goal's projection, and the bound they give a configuration.

use super::dijkstra::{build_table, ActionCosts, Level, TimeCosts};
use super::mask::Mask;
use super::shapes::{AnyShapes, PatternShapes, Shapes};
use super::weights::TableCost;
use super::{PatternGoal, NONE, PAIRINGS};
use crate::exact::moves::MoveGen;
use crate::exact::packing::Packing;
use crate::model::geometry::{centre, segment_enters_open_rect, shoulder, Segment, P2};
use crate::search::{Limit, Reservation, Termination};
use crate::Cell;

/// Which cells a body and a foot may occupy: the world's free cells, feet only on anchors
/// where the profile holds them there, or every cell of the grid (`ignore_obstacles`, the
/// world-independent relaxation: obstacles only remove configurations and moves). Where
/// the profile keeps legs out of obstacles (`strict`), also which feet's legs clear them.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct CellMask {
    width: i32,
    height: i32,
    body: Vec<bool>,
    foot: Vec<bool>,
    /// Doubled corners `[x0, y0, x1, y1]` of the obstacles no leg may pass through (the
    /// profile's `legs_clear_of_obstacles`); empty when the profile lets legs cross them.
    legs: Vec<[i64; 4]>,
}

impl CellMask {
    /// The cells a problem's moves allow (its world, and its profile's anchor rule).
    pub fn new(moves: &MoveGen<'_>) -> Self {
        let (w, h) = moves.world_size();
        let n = (w * h) as u32;
        let problem = moves.problem();
        let legs = if problem.profile.keeps_legs_clear_of_obstacles() {
            let world = problem.env.world();
            world
                .obstacles
                .iter()
                .map(|o| {
                    let (lo, hi) = (o.lo2(), o.hi2());
                    [lo.x, lo.y, hi.x, hi.y]
                })
                .collect()
        } else {
            Vec::new()
        };
        Self {
            width: w,
            height: h,
            body: (0..n).map(|i| moves.free_index(i)).collect(),
            foot: (0..n).map(|i| moves.foot_free_index(i)).collect(),
            legs,
        }
    }

    /// Every cell of a `width` x `height` grid (the world without its obstacles).
    pub fn open(width: i32, height: i32) -> Self {
        let n = (width.max(0) * height.max(0)) as usize;
        Self {
            width,
            height,
            body: vec![true; n],
            foot: vec![true; n],
            legs: Vec::new(),
        }
    }

    fn inside(&self, c: Cell) -> bool {
        c.x >= 0 && c.y >= 0 && c.x < self.width && c.y < self.height
    }

    fn body_ok(&self, c: Cell) -> bool {
        self.inside(c) && self.body[(c.y * self.width + c.x) as usize]
    }

    fn foot_ok(&self, c: Cell) -> bool {
        self.inside(c) && self.foot[(c.y * self.width + c.x) as usize]
    }

    /// The in-reach offsets around body cell `b` a foot may stand on (0 when the body may
    /// not stand on `b`).
    pub(super) fn offsets_free<M: Mask>(&self, shapes: &Shapes<M>, pk: &Packing, b: Cell) -> M {
        if !self.body_ok(b) {
            return M::ZERO;
        }
        shapes
            .disc
            .iter()
            .filter(|&&o| {
                let (dx, dy) = pk.offset(o);
                self.foot_ok(b.offset(dx, dy))
            })
            .fold(M::ZERO, |m, &o| m | M::bit(o))
    }

    /// Per foot, the in-reach offsets around body cell `b` it may stand on with its leg
    /// clear of every obstacle (each [`Self::offsets_free`] where legs may cross them).
    /// Every legal configuration has each foot in its set, so the sets keep the tables
    /// admissible.
    pub(super) fn feet_free<M: Mask>(&self, shapes: &Shapes<M>, pk: &Packing, b: Cell) -> [M; 4] {
        let m = self.offsets_free(shapes, pk, b);
        // Only obstacles a leg from `b` can reach (doubled: reach and a half cell).
        let r2 = 2 * i64::from(shapes.r) + 2;
        let (bx, by) = (2 * i64::from(b.x) + 1, 2 * i64::from(b.y) + 1);
        let near: Vec<(P2, P2)> = self
            .legs
            .iter()
            .filter(|&&[x0, y0, x1, y1]| {
                x0 < bx + r2 && x1 > bx - r2 && y0 < by + r2 && y1 > by - r2
            })
            .map(|&[x0, y0, x1, y1]| (P2::new(x0, y0), P2::new(x1, y1)))
            .collect();
        if m.is_zero() || near.is_empty() {
            return [m; 4];
        }
        std::array::from_fn(|f| {
            m.bits()
                .filter(|&o| {
                    let (dx, dy) = pk.offset(o);
                    let seg = Segment::new(shoulder(b, f), centre(b.offset(dx, dy)));
                    !near
                        .iter()
                        .any(|&(lo, hi)| segment_enters_open_rect(seg, lo, hi))
                })
                .fold(M::ZERO, |acc, o| acc | M::bit(o))
        })
    }

    /// Width and height of the grid.
    pub fn size(&self) -> (i32, i32) {
        (self.width, self.height)
    }
}

/// What one set of tables is built for (with the shapes' reach and tension rule and the
/// cells, everything the distances depend on).
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct TableSpec {
    /// The goal the distances are measured to.
    pub goal: PatternGoal,
    /// The body cells the tables cover (closed rectangle).
    pub window: (Cell, Cell),
    /// Indices into [`PAIRINGS`].
    pub pairings: Vec<usize>,
    /// Stop the Dijkstra after this distance level (doubled units); `None`: the whole
    /// projection.
    pub cap: Option<u8>,
    /// What a projected move costs.
    pub cost: TableCost,
}

impl TableSpec {
    /// The whole projection toward `goal` for bodies in `window`.
    pub fn new(goal: PatternGoal, window: (Cell, Cell), pairings: &[usize]) -> Self {
        Self {
            goal,
            window,
            pairings: pairings.to_vec(),
            cap: None,
            cost: TableCost::Actions,
        }
    }

    /// The six projections' indices the spec's pairings use, two per pairing.
    pub(crate) fn projections(&self) -> Vec<usize> {
        self.pairings
            .iter()
            .filter_map(|&p| PAIRINGS.get(p))
            .flat_map(|&(a, b)| [a, b])
            .collect()
    }

    fn dims(&self) -> (i32, i32) {
        let (lo, hi) = self.window;
        ((hi.x - lo.x + 1).max(1), (hi.y - lo.y + 1).max(1))
    }

    /// Bytes the tables of this spec keep (the distances, one byte per window cell and
    /// projected pair under action levels, two under time, and the pair ids), known before
    /// anything is built.
    pub fn bytes(&self, shapes: &PatternShapes) -> u64 {
        let (ww, wh) = self.dims();
        let per = match self.cost {
            TableCost::Actions => 1,
            TableCost::Time(_) => 2,
        };
        let cells = (ww * wh) as u64 * per;
        let (pairs, n) = (shapes.pair_counts(), shapes.n() as u64);
        self.projections()
            .iter()
            .map(|&p| cells * pairs[p] as u64 + n * n * 4)
            .sum()
    }
}

/// Counters of one build (for measurements).
#[derive(Clone, Copy, Debug, Default)]
pub struct BuildCounts {
    /// States settled, over all tables.
    pub settled: u64,
    /// Body-move edges tested with the world mask (not the full-mask fast path).
    pub edge_tests: u64,
    /// Settled states on cells with every offset free.
    pub full_settled: u64,
}

#[derive(Debug)]
pub(super) struct Table {
    pub(super) i: usize,
    pub(super) j: usize,
    /// `1 << i | 1 << j`: the feet whose offsets the table reads.
    pub(super) feet: u8,
    pub(super) pid: Vec<u32>,
    pub(super) npairs: usize,
    /// Distance per window cell and pair id; 0 for invalid states (never asked for: legal
    /// configurations project to valid states).
    pub(super) dist: Dist,
}

/// A table's distances.
#[derive(Debug)]
pub(super) enum Dist {
    /// Action levels (doubled units).
    Levels(Vec<u8>),
    /// Time units.
    Time(Vec<u16>),
}

impl Dist {
    /// The distance at `k`, `None` where the goal cannot be reached.
    fn get(&self, k: usize) -> Option<u32> {
        fn of<D: Level>(v: D) -> Option<u32> {
            (v != D::FAR).then(|| v.into())
        }
        match self {
            Dist::Levels(d) => of(d[k]),
            Dist::Time(d) => of(d[k]),
        }
    }
}

/// The tables of some pairings toward one goal, for bodies in a window.
#[derive(Debug)]
pub struct Patterns {
    n: usize,
    lo: Cell,
    ww: i32,
    wh: i32,
    /// Whether the window is the whole grid (astar's, wastar's), so that a body's window
    /// cell is its cell index (no division to find its row).
    whole: bool,
    tables: Vec<Table>,
    /// Pairs of positions in `tables` that make a pairing.
    pairings: Vec<(usize, usize)>,
    /// Counters of the build.
    pub counts: BuildCounts,
    bytes: u64,
    /// Microseconds per distance unit of a time table (`None`: action levels).
    unit_us: Option<u64>,
}

/// The world, window and goal of one build.
pub(super) struct Frame<'a, M> {
    pub(super) shapes: &'a Shapes<M>,
    pub(super) pk: Packing,
    /// Free, in-reach offsets per window cell (0 when the cell itself is not free): the
    /// union of `feet`, which the foot and body moves read (a relaxation: a state's
    /// validity holds the feet to their own sets).
    pub(super) free: Vec<M>,
    /// Per window cell, per foot, its free offsets ([`CellMask::feet_free`]).
    pub(super) feet: Vec<[M; 4]>,
    /// Whether every in-reach offset of the cell is free for every foot.
    pub(super) full: Vec<bool>,
    pub(super) lo: Cell,
    pub(super) ww: i32,
    pub(super) wh: i32,
    pub(super) goal: PatternGoal,
    pub(super) cap: Option<u8>,
}

impl<M> Frame<'_, M> {
    pub(super) fn local(&self, c: Cell) -> Option<usize> {
        let (x, y) = (c.x - self.lo.x, c.y - self.lo.y);
        (x >= 0 && y >= 0 && x < self.ww && y < self.wh).then(|| (y * self.ww + x) as usize)
    }
}

impl Patterns {
    /// The whole tables of `pairings` toward `goal` for bodies in `window`, over the cells
    /// of a problem's moves, on up to two threads (the result does not depend on it), for
    /// tests and tools: the planners take theirs from a [`TableCache`](crate::exact::TableCache),
    /// which keeps their bytes in the solve's ledger while they are used.
    pub fn build(
        moves: &MoveGen<'_>,
        shapes: &PatternShapes,
        goal: PatternGoal,
        window: (Cell, Cell),
        pairings: &[usize],
        term: &Termination,
    ) -> Result<Self, Limit> {
        let threads = std::thread::available_parallelism().map_or(1, |n| n.get().min(2));
        let spec = TableSpec::new(goal, window, pairings);
        let cells = CellMask::new(moves);
        Self::build_spec(&moves.packing(), shapes, &cells, &spec, threads, term).map(|(t, _)| t)
    }

    /// Builds the tables of `spec` over `cells` on up to `threads` threads; `Err` when the
    /// budget ran out.
    ///
    /// Memory: the kept tables ([`TableSpec::bytes`], a byte per window cell and projected
    /// pair) and the per-cell masks are reserved in `term`'s ledger before anything is
    /// allocated and returned with the tables; each build's scratch space (clique flags,
    /// the bucket queues) as it grows. The clock is checked every window cell while states
    /// are classified and every 1024 states settled.
    pub fn build_spec(
        pk: &Packing,
        shapes: &PatternShapes,
        cells: &CellMask,
        spec: &TableSpec,
        threads: usize,
        term: &Termination,
    ) -> Result<(Self, Reservation), Limit> {
        let kept = spec.bytes(shapes);
        match &shapes.of {
            AnyShapes::Narrow(s) => Self::build_masks(pk, s, cells, spec, threads, term, kept),
            AnyShapes::Wide(s) => Self::build_masks(pk, s, cells, spec, threads, term, kept),
        }
    }

    /// [`build_spec`](Self::build_spec) over masks `M`; `kept`: the spec's bytes.
    #[allow(clippy::too_many_arguments)]
    fn build_masks<M: Mask>(
        pk: &Packing,
        shapes: &Shapes<M>,
        cells: &CellMask,
        spec: &TableSpec,
        threads: usize,
        term: &Termination,
        kept: u64,
    ) -> Result<(Self, Reservation), Limit> {
        let which = spec.projections();
        // A no-op where the caller ensured them (a `TableCache` does, and keeps their
        // bytes in its solve's ledger); otherwise held for this build only.
        let _shapes = shapes.ensure(&which, threads, term)?;
        let (lo, _) = spec.window;
        let (ww, wh) = spec.dims();
        let held = term.reserve(kept + (ww * wh) as u64 * (5 * M::bytes() as u64 + 1))?;
        let mut free = Vec::with_capacity((ww * wh) as usize);
        let mut feet = Vec::with_capacity((ww * wh) as usize);
        let mut full = Vec::with_capacity((ww * wh) as usize);
        for l in 0..(ww * wh) {
            let fm = cells.feet_free(shapes, pk, Cell::new(lo.x + l % ww, lo.y + l / ww));
            full.push(fm.iter().all(|&m| m == shapes.disc_mask));
            free.push(fm[0] | fm[1] | fm[2] | fm[3]);
            feet.push(fm);
        }
        let frame = Frame {
            shapes,
            pk: *pk,
            free,
            feet,
            full,
            lo,
            ww,
            wh,
            goal: spec.goal,
            cap: spec.cap,
        };
        let threads = threads.clamp(1, which.len().max(1));
        let mut results: Vec<Option<Result<(Table, BuildCounts), Limit>>> =
            which.iter().map(|_| None).collect();
        if threads > 1 {
            std::thread::scope(|scope| {
                let (frame, which) = (&frame, &which);
                let handles: Vec<_> = (0..threads)
                    .map(|t| {
                        scope.spawn(move || {
                            // The first to fail stops this thread; the others stop at
                            // their next check of the same limit.
                            let mut out = Vec::new();
                            for k in (t..which.len()).step_by(threads) {
                                let r = table(frame, which[k], &spec.cost, term);
                                let failed = r.is_err();
                                out.push((k, r));
                                if failed {
                                    break;
                                }
                            }
                            out
                        })
                    })
                    .collect();
                for h in handles {
                    for (p, r) in h.join().unwrap_or_default() {
                        results[p] = Some(r);
                    }
                }
            });
        } else {
            for (k, &p) in which.iter().enumerate() {
                let r = table(&frame, p, &spec.cost, term);
                let failed = r.is_err();
                results[k] = Some(r);
                if failed {
                    break;
                }
            }
        }
        let mut out = Self {
            n: shapes.n,
            lo,
            ww,
            wh,
            whole: lo == Cell::new(0, 0)
                && pk.cell_index(Cell::new(0, 1)) == ww as u32
                && (ww * wh) as usize == pk.cells(),
            tables: Vec::with_capacity(which.len()),
            pairings: (0..which.len() / 2).map(|k| (2 * k, 2 * k + 1)).collect(),
            counts: BuildCounts::default(),
            bytes: held.bytes(),
            unit_us: match &spec.cost {
                TableCost::Actions => None,
                TableCost::Time(w) => Some(w.unit_us),
            },
        };
        for r in results {
            let (t, c) = r.unwrap_or(Err(Limit::Memory))?;
            out.counts.settled += c.settled;
            out.counts.edge_tests += c.edge_tests;
            out.counts.full_settled += c.full_settled;
            out.tables.push(t);
        }
        Ok((out, held))
    }

    /// Every table's distances, state by state (for the tests).
    #[cfg(test)]
    pub(crate) fn all_distances(&self) -> Vec<Vec<Option<u32>>> {
        self.tables
            .iter()
            .map(|t| {
                let len = match &t.dist {
                    Dist::Levels(d) => d.len(),
                    Dist::Time(d) => d.len(),
                };
                (0..len).map(|k| t.dist.get(k)).collect()
            })
            .collect()
    }

    /// Bytes the tables hold (the shared shapes not included).
    pub fn bytes(&self) -> u64 {
        self.bytes
    }

    /// The bound for a packed configuration (0 for a body outside the window), or `None`
    /// when some projection cannot reach the goal (no plan from there): in actions for
    /// action-level tables, in whole microseconds of execution time for time tables.
    pub fn h(&self, pk: &Packing, key: u64) -> Option<u32> {
        self.h_recalled(pk, key, &mut Recall::default())
    }

    /// [`Self::h`], reading only the tables whose feet (or body) differ from the
    /// configuration `recall` holds (the last one asked about: a search asks about the
    /// fresh successors of one node in a row, most of them one foot's moves, and a foot
    /// move leaves the tables without that foot as they were); `recall` then holds `key`.
    pub(crate) fn h_recalled(&self, pk: &Packing, key: u64, recall: &mut Recall) -> Option<u32> {
        let d = self.distances(pk, key, recall)?;
        let mut best = 0;
        for &(a, b) in &self.pairings {
            best = best.max(d[a] + d[b]);
        }
        // Halving (rounded up) is monotone, so it may follow the max.
        Some(match self.unit_us {
            None => best.div_ceil(2),
            Some(_) => best,
        })
    }

    /// The execution-time bound of a time table in microseconds (see [`Self::h`]); `Some(0)`
    /// for action-level tables.
    pub fn time_us(&self, pk: &Packing, key: u64) -> Option<u64> {
        self.time_us_recalled(pk, key, &mut Recall::default())
    }

    /// [`Self::time_us`] with a [`Recall`] (see [`Self::h_recalled`]).
    pub(crate) fn time_us_recalled(&self, pk: &Packing, key: u64, recall: &mut Recall) -> Option<u64> {
        let units = self.h_recalled(pk, key, recall)?;
        Some(self.unit_us.map_or(0, |u| u64::from(units) * u))
    }

    /// Each table's distance for a packed configuration (zeros for a body outside the
    /// window); `None` when one is unreachable. Tables `recall` knows are not read again.
    fn distances(&self, pk: &Packing, key: u64, recall: &mut Recall) -> Option<[u32; 6]> {
        let (body, offs) = pk.unpack(key);
        let l = if self.whole {
            body as usize
        } else {
            let b = pk.cell(body);
            let (x, y) = (b.x - self.lo.x, b.y - self.lo.y);
            if x < 0 || y < 0 || x >= self.ww || y >= self.wh {
                return Some([0; 6]);
            }
            (y * self.ww + x) as usize
        };
        // The feet whose offsets differ from the recalled configuration's (all of them
        // when there is none or its body differs).
        let moved = if recall.valid && recall.body == body {
            (0..4).fold(0u8, |m, k| m | u8::from(offs[k] != recall.offs[k]) << k)
        } else {
            0b1111
        };
        let mut d = recall.d;
        recall.valid = false;
        for (k, t) in self.tables.iter().enumerate() {
            if t.feet & moved == 0 {
                continue;
            }
            let pid = t.pid[offs[t.i] as usize * self.n + offs[t.j] as usize];
            if pid == NONE {
                return None;
            }
            d[k] = t.dist.get(l * t.npairs + pid as usize)?;
        }
        *recall = Recall {
            body,
            offs,
            d,
            valid: true,
        };
        Some(d)
    }
}

/// The last configuration a set of tables was asked about (its body and foot offsets) and
/// its distances, table by table (see [`Patterns::h_recalled`]).
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Recall {
    body: u32,
    offs: [u32; 4],
    d: [u32; 6],
    valid: bool,
}

/// One projection's table under `cost`.
fn table<M: Mask>(
    f: &Frame<'_, M>,
    which: usize,
    cost: &TableCost,
    term: &Termination,
) -> Result<(Table, BuildCounts), Limit> {
    let sp = f.shapes.pat(which);
    let dist = match cost {
        TableCost::Actions => {
            build_table(f, which, &ActionCosts, term).map(|(d, c)| (Dist::Levels(d), c))?
        }
        TableCost::Time(w) => {
            let costs = TimeCosts::new(f, which, w);
            build_table(f, which, &costs, term).map(|(d, c)| (Dist::Time(d), c))?
        }
    };
    Ok((
        Table {
            i: sp.i,
            j: sp.j,
            feet: 1 << sp.i | 1 << sp.j,
            pid: sp.pid.clone(),
            npairs: sp.pairs.len(),
            dist: dist.0,
        },
        dist.1,
    ))
}

//! The (body, foot i, foot j) pattern tables of `patterns`, built
//! faster, with a choice of tension rule, and optionally bounded.
//!
//! Same abstraction and the same distances as [`super::patterns`] when `tension` is
//! [`Tension::Box`] and the build is not bounded (tested: every projected state of several
//! worlds). What differs:
//!
//! - **Tension rule** of the completions: the paper's bounding box ([`Tension::Box`]), the
//!   strict profile's positive spanning ([`Tension::Spanning`]) or none ([`Tension::Free`]).
//!   A pattern table is admissible for a profile when every configuration legal under the
//!   profile obeys the rules the completions use, and every legal move of the profile is a
//!   projected move (see `docs/search.md`, `auto`): `Box` for `paper`, `Spanning` for
//!   `strict`, `Free` for both.
//! - **Speed**: a body cell whose every in-reach offset is a free foot cell (most cells of a
//!   40x40 map) needs no per-state validity or body-move test: the world-independent shape
//!   answers already hold there. Distances are `u8` (saturating, which keeps them lower
//!   bounds), half the memory of `u16`.
//! - **Bounded builds**: the Dijkstra may stop after distance level `cap`; every state not
//!   settled by then gets `cap + 1`, a lower bound on its distance. Dead ends are then only
//!   detected below the cap.
//!
//! The world enters only through which cells a body and a foot may occupy, so the same code
//! builds tables for a world without its obstacles (the world-independent bound).

use super::offset_tables::{ShapeTables, PAIRS};
use super::packing::Packing;
use crate::model::CORNER_OFFSETS;
use crate::search::{Limit, Termination};
use crate::{Cell, Config, Env};

/// A doubled leg direction (exact).
type Dir = [i128; 2];

/// The cross product of two directions.
fn dir_cross(a: Dir, b: Dir) -> i128 {
    a[0] * b[1] - a[1] * b[0]
}

/// The four-foot rule the completions obey.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Tension {
    /// The paper's bounding box: some foot strictly left, right, below and above the body.
    Box,
    /// The strict profile's equilibrium: the four leg directions positively span the plane.
    Spanning,
    /// No tension rule (a relaxation of both).
    #[cfg_attr(not(test), allow(dead_code))]
    Free,
}

/// The goal the distances are measured to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Goal {
    /// The projections of this configuration.
    Config(Config),
    /// Every valid projected state with the body on this cell.
    #[allow(dead_code)]
    Body(Cell),
}

/// The three pairings of the feet, as indices into `PAIRS`.
pub const PAIRINGS: [(usize, usize); 3] = [(0, 5), (1, 4), (2, 3)];

const NONE: u32 = u32::MAX;
/// Not (yet) reached.
const FAR: u8 = u8::MAX;
/// Largest stored distance; larger ones saturate here (a lower bound).
const TOP: u8 = FAR - 1;

#[derive(Clone, Copy, Debug)]
struct BodyMove {
    dx: i8,
    dy: i8,
    pid2: u32,
}

#[derive(Debug)]
struct ShapePattern {
    i: usize,
    j: usize,
    pid: Vec<u32>,
    pairs: Vec<(u32, u32)>,
    comp: Vec<u128>,
    nonempty: Vec<u128>,
    moves_start: Vec<u32>,
    moves: Vec<BodyMove>,
}

/// Precomputed masks for the tension rules.
struct TensionAux {
    /// Sides (bit 0 left, 1 right, 2 below, 3 above) of each offset.
    sides: Vec<u8>,
    /// Offsets on each side.
    side: [u128; 4],
    /// `pos[(f * n + o) * 4 + l]`: offsets `ol` of foot `l` with `cross(u_f(o), u_l(ol)) > 0`.
    pos: Vec<u128>,
    neg: Vec<u128>,
    /// Doubled leg directions per foot and offset.
    dirs: Vec<Dir>,
}

impl TensionAux {
    fn new(pk: &Packing, disc: &[u32]) -> Self {
        let n = pk.offsets();
        let sides: Vec<u8> = (0..n as u32)
            .map(|o| {
                let (dx, dy) = pk.offset(o);
                u8::from(dx < 0)
                    | u8::from(dx > 0) << 1
                    | u8::from(dy < 0) << 2
                    | u8::from(dy > 0) << 3
            })
            .collect();
        let mut side = [0u128; 4];
        for &o in disc {
            for (s, m) in side.iter_mut().enumerate() {
                if sides[o as usize] >> s & 1 == 1 {
                    *m |= 1 << o;
                }
            }
        }
        let dirs: Vec<Dir> = (0..4)
            .flat_map(|f| (0..n as u32).map(move |o| (f, o)))
            .map(|(f, o)| leg_dir(f, pk.offset(o)))
            .collect();
        let mut pos = vec![0u128; 4 * n * 4];
        let mut neg = vec![0u128; 4 * n * 4];
        for f in 0..4 {
            for &o in disc {
                let a = dirs[f * n + o as usize];
                for l in 0..4 {
                    for &ol in disc {
                        let b = dirs[l * n + ol as usize];
                        let c = dir_cross(a, b);
                        if c > 0 {
                            pos[(f * n + o as usize) * 4 + l] |= 1 << ol;
                        } else if c < 0 {
                            neg[(f * n + o as usize) * 4 + l] |= 1 << ol;
                        }
                    }
                }
            }
        }
        Self {
            sides,
            side,
            pos,
            neg,
            dirs,
        }
    }

    fn cross(&self, fa: usize, oa: u32, fb: usize, ob: u32, n: usize) -> i128 {
        dir_cross(
            self.dirs[fa * n + oa as usize],
            self.dirs[fb * n + ob as usize],
        )
    }
}

/// The world-independent part of the six projections for one reach and tension rule.
#[derive(Debug)]
pub struct Shapes {
    pk_r: i32,
    n: usize,
    r: i32,
    side: i32,
    cm: Vec<u128>,
    colmask: Vec<u128>,
    disc: Vec<u32>,
    disc_mask: u128,
    pats: Vec<ShapePattern>,
    tension: Tension,
}

fn bits(mut m: u128) -> impl Iterator<Item = u32> {
    std::iter::from_fn(move || {
        (m != 0).then(|| {
            let b = m.trailing_zeros();
            m &= m - 1;
            b
        })
    })
}

/// Doubled direction of foot `f`'s leg at offset `(dx, dy)` from the body.
fn leg_dir(f: usize, (dx, dy): (i32, i32)) -> Dir {
    let (cx, cy) = CORNER_OFFSETS[f];
    [
        i128::from(2 * dx + 1 - 2 * cx),
        i128::from(2 * dy + 1 - 2 * cy),
    ]
}

impl Shapes {
    /// The shapes for a packing's reach, or `None` when the reach is above 5 cells (the
    /// masks are `u128` over the `(2R+1)^2` offsets).
    pub fn new(pk: &Packing, reach_sq: i64, tension: Tension) -> Option<Self> {
        let t = ShapeTables::new(*pk, reach_sq)?;
        let n = pk.offsets();
        if n > 128 {
            return None;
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
        let disc_mask = t.disc.iter().fold(0u128, |m, &o| m | 1 << o);
        let mut s = Self {
            pk_r: r,
            n,
            r,
            side,
            cm,
            colmask,
            disc: t.disc.clone(),
            disc_mask,
            pats: Vec::with_capacity(6),
            tension,
        };
        let aux = TensionAux::new(pk, &s.disc);
        for &(i, j) in &PAIRS {
            let p = s.shape_pattern(pk, &aux, i, j);
            s.pats.push(p);
        }
        Some(s)
    }

    fn cm(&self, a: usize, oa: u32, b: usize) -> u128 {
        self.cm[(a * self.n + oa as usize) * 4 + b]
    }

    fn shift(&self, x: u128, dx: i32, dy: i32) -> u128 {
        let k = dy * self.side + dx;
        let y = if k >= 0 { x << k } else { x >> -k };
        y & self.colmask[(dx + 2 * self.r) as usize]
    }

    fn edge(&self, sp: &ShapePattern, p1: usize, p2: usize, dx: i32, dy: i32, mb: u128) -> bool {
        let n = self.n;
        let ks = sp.nonempty[p1] & mb & self.shift(sp.nonempty[p2], dx, dy);
        let didx = dy * self.side + dx;
        bits(ks).any(|ok| {
            let other = sp.comp[p2 * n + (ok as i32 - didx) as usize];
            sp.comp[p1 * n + ok as usize] & mb & self.shift(other, dx, dy) != 0
        })
    }

    /// The `ol` completing `(oi, oj, ok)` (feet `i, j, k`; `l` the fourth) under the
    /// tension rule, given the pairwise-compatible candidates `ml`. Mask operations only:
    /// `side[s]` holds the offsets on side `s` of the body (box rule); `pos`/`neg` the
    /// offsets of foot `l` whose leg turns left/right of a given leg (spanning rule).
    #[allow(clippy::too_many_arguments)]
    fn tension_filter(
        &self,
        aux: &TensionAux,
        (i, oi): (usize, u32),
        (j, oj): (usize, u32),
        (k, ok): (usize, u32),
        l: usize,
        mut ml: u128,
    ) -> u128 {
        match self.tension {
            Tension::Free => ml,
            Tension::Box => {
                let have = aux.sides[oi as usize] | aux.sides[oj as usize] | aux.sides[ok as usize];
                for s in 0..4 {
                    if have >> s & 1 == 0 {
                        ml &= aux.side[s];
                    }
                }
                ml
            }
            Tension::Spanning => {
                let v = [(i, oi), (j, oj), (k, ok)];
                let n = self.n;
                let pos = |f: usize, o: u32| aux.pos[(f * n + o as usize) * 4 + l];
                let neg = |f: usize, o: u32| aux.neg[(f * n + o as usize) * 4 + l];
                let (mut any_pos, mut any_neg) = (0u128, 0u128);
                for (a, &(fa, oa)) in v.iter().enumerate() {
                    // Vector a needs a vector on each side; the other two may provide them.
                    let (mut left, mut right) = (false, false);
                    for (b, &(fb, ob)) in v.iter().enumerate() {
                        if a != b {
                            let c = aux.cross(fa, oa, fb, ob, n);
                            left |= c > 0;
                            right |= c < 0;
                        }
                    }
                    if !left {
                        ml &= pos(fa, oa);
                    }
                    if !right {
                        ml &= neg(fa, oa);
                    }
                    any_pos |= pos(fa, oa);
                    any_neg |= neg(fa, oa);
                }
                // The fourth vector needs one of the three on each side of it too.
                ml & any_pos & any_neg
            }
        }
    }

    fn shape_pattern(&self, pk: &Packing, aux: &TensionAux, i: usize, j: usize) -> ShapePattern {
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
                    let ml = self.cm(i, oi, l) & self.cm(j, oj, l) & self.cm(k, ok, l);
                    let ml = self.tension_filter(aux, (i, oi), (j, oj), (k, ok), l, ml);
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
            sp.moves_start.push(sp.moves.len() as u32);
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
        sp.moves_start.push(sp.moves.len() as u32);
        sp
    }

    /// Valid `(oi, oj)` pairs of each of the six projections (the size of a table is this
    /// times the window's cells).
    pub fn pair_counts(&self) -> [usize; 6] {
        std::array::from_fn(|k| self.pats[k].pairs.len())
    }
}

/// Which cells a body and a foot may occupy: the world's free cells (feet also on anchors
/// when the world lists them), or every cell of the grid (`ignore_obstacles`, the
/// world-independent relaxation: obstacles only remove configurations and moves).
#[derive(Clone, Debug)]
pub struct CellMask {
    width: i32,
    height: i32,
    body: Vec<bool>,
    foot: Vec<bool>,
}

impl CellMask {
    /// From an environment.
    pub fn new(env: &Env, ignore_obstacles: bool) -> Self {
        let (w, h) = (env.world().width, env.world().height);
        let mut body = Vec::with_capacity((w * h) as usize);
        let mut foot = Vec::with_capacity((w * h) as usize);
        for y in 0..h {
            for x in 0..w {
                let c = Cell::new(x, y);
                let b = ignore_obstacles || !env.blocked(c);
                body.push(b);
                foot.push(b && (ignore_obstacles || env.graspable(c)));
            }
        }
        Self {
            width: w,
            height: h,
            body,
            foot,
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
struct Table {
    i: usize,
    j: usize,
    npairs: usize,
    dist: Vec<u8>,
}

/// The tables of some pairings toward one goal, for bodies in a window.
#[derive(Debug)]
pub struct FastPatterns<'s> {
    shapes: &'s Shapes,
    n: usize,
    lo: Cell,
    ww: i32,
    wh: i32,
    tables: Vec<Table>,
    which: Vec<usize>,
    pairings: Vec<(usize, usize)>,
    /// Counters of the build.
    pub counts: BuildCounts,
    bytes: u64,
}

struct Frame<'a> {
    shapes: &'a Shapes,
    pk: Packing,
    free: Vec<u128>,
    full: Vec<bool>,
    lo: Cell,
    ww: i32,
    wh: i32,
    goal: Goal,
    cap: Option<u8>,
}

impl Frame<'_> {
    fn local(&self, c: Cell) -> Option<usize> {
        let (x, y) = (c.x - self.lo.x, c.y - self.lo.y);
        (x >= 0 && y >= 0 && x < self.ww && y < self.wh).then(|| (y * self.ww + x) as usize)
    }
}

impl<'s> FastPatterns<'s> {
    /// Builds the tables of `pairings` (indices into [`PAIRINGS`]) toward `goal` for bodies
    /// in `window`, on up to `threads` threads; `cap`: stop the Dijkstra after that distance
    /// level (doubled units). `Err` when the budget ran out.
    #[allow(clippy::too_many_arguments)]
    pub fn build(
        pk: &Packing,
        shapes: &'s Shapes,
        cells: &CellMask,
        goal: Goal,
        window: (Cell, Cell),
        pairings: &[usize],
        cap: Option<u8>,
        threads: usize,
        term: &Termination,
    ) -> Result<Self, Limit> {
        let which: Vec<usize> = pairings
            .iter()
            .filter_map(|&p| PAIRINGS.get(p))
            .flat_map(|&(a, b)| [a, b])
            .collect();
        let (lo, hi) = window;
        let (ww, wh) = ((hi.x - lo.x + 1).max(1), (hi.y - lo.y + 1).max(1));
        let mut free = Vec::with_capacity((ww * wh) as usize);
        let mut full = Vec::with_capacity((ww * wh) as usize);
        for l in 0..(ww * wh) {
            let b = Cell::new(lo.x + l % ww, lo.y + l / ww);
            let m = if cells.body_ok(b) {
                shapes
                    .disc
                    .iter()
                    .filter(|&&o| {
                        let (dx, dy) = pk.offset(o);
                        cells.foot_ok(b.offset(dx, dy))
                    })
                    .fold(0u128, |m, &o| m | 1 << o)
            } else {
                0
            };
            full.push(m == shapes.disc_mask);
            free.push(m);
        }
        let frame = Frame {
            shapes,
            pk: *pk,
            free,
            full,
            lo,
            ww,
            wh,
            goal,
            cap,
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
                            (t..which.len())
                                .step_by(threads)
                                .map(|k| (k, build_table(frame, which[k], term)))
                                .collect::<Vec<_>>()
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
                results[k] = Some(build_table(&frame, p, term));
            }
        }
        let mut out = Self {
            shapes,
            n: shapes.n,
            lo,
            ww,
            wh,
            tables: Vec::with_capacity(which.len()),
            which: which.clone(),
            pairings: (0..which.len() / 2).map(|k| (2 * k, 2 * k + 1)).collect(),
            counts: BuildCounts::default(),
            bytes: 0,
        };
        for r in results {
            let (t, c) = r.unwrap_or(Err(Limit::Memory))?;
            out.bytes += t.dist.len() as u64;
            out.counts.settled += c.settled;
            out.counts.edge_tests += c.edge_tests;
            out.counts.full_settled += c.full_settled;
            out.tables.push(t);
        }
        Ok(out)
    }

    /// Bytes of the distance tables.
    pub fn bytes(&self) -> u64 {
        self.bytes
    }

    /// Adds the tables of another build over the same shapes, window and goal (so a
    /// search can start on one pairing while the others are built); the bound becomes the
    /// max over all pairings.
    pub fn merge(&mut self, other: FastPatterns<'s>) {
        assert!(self.lo == other.lo && self.ww == other.ww && self.wh == other.wh);
        let base = self.tables.len();
        self.pairings
            .extend(other.pairings.iter().map(|&(a, b)| (a + base, b + base)));
        self.tables.extend(other.tables);
        self.which.extend(other.which);
        self.bytes += other.bytes;
        self.counts.settled += other.counts.settled;
        self.counts.edge_tests += other.counts.edge_tests;
        self.counts.full_settled += other.counts.full_settled;
    }

    /// The bound for a packed configuration (0 for a body outside the window), or `None`
    /// when some projection cannot reach the goal.
    pub fn h(&self, pk: &Packing, key: u64) -> Option<u32> {
        let (body, offs) = pk.unpack(key);
        let b = pk.cell(body);
        let (x, y) = (b.x - self.lo.x, b.y - self.lo.y);
        if x < 0 || y < 0 || x >= self.ww || y >= self.wh {
            return Some(0);
        }
        let l = (y * self.ww + x) as usize;
        let mut d = [0u32; 6];
        for (k, t) in self.tables.iter().enumerate() {
            let pid = self.shapes.pats[self.which[k]].pid
                [offs[t.i] as usize * self.n + offs[t.j] as usize];
            if pid == NONE {
                return None;
            }
            let v = t.dist[l * t.npairs + pid as usize];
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

fn build_table(
    f: &Frame<'_>,
    which: usize,
    term: &Termination,
) -> Result<(Table, BuildCounts), Limit> {
    let sh = f.shapes;
    let sp = &sh.pats[which];
    let (i, j, n) = (sp.i, sp.j, sh.n);
    let np = sp.pairs.len();
    let cells = (f.ww * f.wh) as usize;
    let bytes = (cells * np + 2 * cells * n / 8) as u64;
    if let Some(limit) = term.exceeded(0, bytes) {
        return Err(limit);
    }
    let mut counts = BuildCounts::default();
    // Valid states start FAR, invalid ones 0 (nothing relaxes them).
    let mut dist = vec![0u8; cells * np];
    for (cell, &mb) in f.free.iter().enumerate() {
        if mb == 0 {
            continue;
        }
        let row = &mut dist[cell * np..(cell + 1) * np];
        if f.full[cell] {
            row.fill(FAR);
            continue;
        }
        for (p, &(oi, oj)) in sp.pairs.iter().enumerate() {
            if mb >> oi & 1 == 0 || mb >> oj & 1 == 0 {
                continue;
            }
            if bits(sp.nonempty[p] & mb).any(|ok| sp.comp[p * n + ok as usize] & mb != 0) {
                row[p] = FAR;
            }
        }
    }
    let mut buckets: Vec<Vec<u32>> = vec![Vec::new(); 3];
    let mut seed = |cell: usize, p: usize, dist: &mut Vec<u8>| {
        let s = cell * np + p;
        if dist[s] == FAR {
            dist[s] = 0;
            buckets[0].push(s as u32);
        }
    };
    match f.goal {
        Goal::Config(g) => {
            let (dxi, dyi) = (g.feet[i].x - g.body.x, g.feet[i].y - g.body.y);
            let (dxj, dyj) = (g.feet[j].x - g.body.x, g.feet[j].y - g.body.y);
            if let Some(cell) = f.local(g.body) {
                if f.pk.in_square(dxi, dyi) && f.pk.in_square(dxj, dyj) {
                    let q = f.pk.offset_index(dxi, dyi) as usize * n
                        + f.pk.offset_index(dxj, dyj) as usize;
                    if sp.pid[q] != NONE {
                        seed(cell, sp.pid[q] as usize, &mut dist);
                    }
                }
            }
        }
        Goal::Body(b) => {
            if let Some(cell) = f.local(b) {
                for p in 0..np {
                    seed(cell, p, &mut dist);
                }
            }
        }
    }
    // Per listed move, the step in `dist` from its source state to its target (for cells
    // far enough from the window's edge that no move leaves it).
    let mut deltas = vec![0isize; sp.moves.len()];
    for p in 0..np {
        let range = sp.moves_start[p] as usize..sp.moves_start[p + 1] as usize;
        for (m, d) in sp.moves[range.clone()].iter().zip(&mut deltas[range]) {
            let step = i64::from(m.dy) * i64::from(f.ww) + i64::from(m.dx);
            *d = (step * np as i64 + i64::from(m.pid2) - p as i64) as isize;
        }
    }
    let reach2 = 2 * sh.r;
    let interior: Vec<bool> = (0..cells)
        .map(|l| {
            let (x, y) = (l as i32 % f.ww, l as i32 / f.ww);
            x >= reach2 && y >= reach2 && x < f.ww - reach2 && y < f.wh - reach2
        })
        .collect();
    let mut clique_i = vec![false; cells * n];
    let mut clique_j = vec![false; cells * n];
    let mut g = 0usize;
    let cap = usize::from(f.cap.unwrap_or(TOP).min(TOP - 1));
    let mut stopped_at = None;
    while g < buckets.len() {
        if g > cap {
            stopped_at = Some(g);
            break;
        }
        let Some(s) = buckets[g].pop() else {
            g += 1;
            continue;
        };
        let s = s as usize;
        if usize::from(dist[s]) != g {
            continue;
        }
        counts.settled += 1;
        if counts.settled % 65_536 == 0 {
            if let Some(limit) = term.exceeded(0, bytes) {
                return Err(limit);
            }
        }
        if buckets.len() < g + 3 {
            buckets.resize_with(g + 3, Vec::new);
        }
        let (cell, p) = (s / np, s % np);
        let (oi, oj) = sp.pairs[p];
        let mb = f.free[cell];
        let full = f.full[cell];
        counts.full_settled += u64::from(full);
        let g1 = (g + 1) as u8;
        let g2 = (g + 2) as u8;
        if !clique_i[cell * n + oj as usize] {
            clique_i[cell * n + oj as usize] = true;
            for oi2 in bits(sh.cm(j, oj, i) & mb) {
                let p2 = sp.pid[oi2 as usize * n + oj as usize];
                if p2 == NONE {
                    continue;
                }
                let s2 = cell * np + p2 as usize;
                if dist[s2] > g2 {
                    dist[s2] = g2;
                    buckets[g + 2].push(s2 as u32);
                }
            }
        }
        if !clique_j[cell * n + oi as usize] {
            clique_j[cell * n + oi as usize] = true;
            for oj2 in bits(sh.cm(i, oi, j) & mb) {
                let p2 = sp.pid[oi as usize * n + oj2 as usize];
                if p2 == NONE {
                    continue;
                }
                let s2 = cell * np + p2 as usize;
                if dist[s2] > g2 {
                    dist[s2] = g2;
                    buckets[g + 2].push(s2 as u32);
                }
            }
        }
        let (m0, m1) = (sp.moves_start[p] as usize, sp.moves_start[p + 1] as usize);
        if interior[cell] {
            // No move leaves the window: the target state is `s + delta`.
            for (m, &delta) in sp.moves[m0..m1].iter().zip(&deltas[m0..m1]) {
                let s2 = (s as isize + delta) as usize;
                if dist[s2] <= g1 {
                    continue;
                }
                if !full {
                    counts.edge_tests += 1;
                    if !sh.edge(sp, p, m.pid2 as usize, i32::from(m.dx), i32::from(m.dy), mb) {
                        continue;
                    }
                }
                dist[s2] = g1;
                buckets[g + 1].push(s2 as u32);
            }
            continue;
        }
        // Near the window's edge: the same step, once the target cell is inside.
        let (x, y) = ((cell % f.ww as usize) as i32, (cell / f.ww as usize) as i32);
        for (m, &delta) in sp.moves[m0..m1].iter().zip(&deltas[m0..m1]) {
            let (dx, dy) = (i32::from(m.dx), i32::from(m.dy));
            if ((x + dx) as u32) >= f.ww as u32 || ((y + dy) as u32) >= f.wh as u32 {
                continue;
            }
            let s2 = (s as isize + delta) as usize;
            if dist[s2] <= g1 {
                continue;
            }
            // With every offset free the world-independent edge holds as listed.
            if !full {
                counts.edge_tests += 1;
                if !sh.edge(sp, p, m.pid2 as usize, dx, dy, mb) {
                    continue;
                }
            }
            dist[s2] = g1;
            buckets[g + 1].push(s2 as u32);
        }
    }
    if let Some(level) = stopped_at {
        // Every state not settled has a distance above the last level settled.
        let floor = (level.min(usize::from(TOP))) as u8;
        for v in dist.iter_mut() {
            if *v > floor {
                *v = floor;
            }
        }
        // States settled keep their exact values (all <= cap < floor).
    }
    let _ = sh.pk_r;
    Ok((
        Table {
            i,
            j,
            npairs: np,
            dist,
        },
        counts,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::exact::moves::MoveGen;
    use crate::exact::patterns::{PatternGoal, PatternShapes, Patterns};
    use crate::planner::{Budget, Problem};
    use crate::{Profile, Rect, Robot, World};
    use std::collections::{HashSet, VecDeque};

    /// The box-rule tables give today's bound on every configuration a breadth-first
    /// search reaches (up to a cap), with and without a window.
    #[test]
    fn box_tables_equal_todays_pattern_tables() {
        let mut w = World::empty(14, 12);
        w.obstacles
            .push(Rect::new(Cell::new(6, 3), Cell::new(8, 7)));
        let env = Env::new(w, Robot::new(3.0));
        let start = Config::default_stance(Cell::new(2, 2));
        let goal = Config::default_stance(Cell::new(11, 9));
        let problem = Problem::new(env, Profile::paper(), start, goal);
        let pk = Packing::new(&problem.env).expect("packs");
        let moves = MoveGen::new(&problem, pk);
        let term = Termination::start(Budget::default());
        let old_shapes = PatternShapes::new(&moves).expect("fast path");
        let shapes = Shapes::new(&pk, problem.env.reach_sq(), Tension::Box).expect("shapes");
        let cells = CellMask::new(&problem.env, false);
        for window in [
            (Cell::new(0, 0), Cell::new(13, 11)),
            (Cell::new(1, 1), Cell::new(12, 10)),
        ] {
            let old = Patterns::build(
                &moves,
                &old_shapes,
                PatternGoal::Config(goal),
                window,
                &[0, 1, 2],
                &term,
            )
            .expect("old");
            let new = FastPatterns::build(
                &pk,
                &shapes,
                &cells,
                Goal::Config(goal),
                window,
                &[0, 1, 2],
                None,
                2,
                &term,
            )
            .expect("new");
            let s = pk.encode(&start).expect("start");
            let (mut seen, mut q) = (HashSet::from([s]), VecDeque::from([s]));
            let mut out = Vec::new();
            while let Some(k) = q.pop_front() {
                assert_eq!(old.h(&pk, k), new.h(&pk, k), "{}", pk.decode(k));
                out.clear();
                moves.successors(k, None, &mut out);
                for n in &out {
                    if seen.len() < 20_000 && seen.insert(n.key()) {
                        q.push_back(n.key());
                    }
                }
            }
            assert!(seen.len() >= 20_000);
        }
    }

    /// Exact `strict` distances to the goal (breadth-first from the goal over
    /// `Profile::check_move`; strict moves are reversible) on every configuration that
    /// reaches it, against the tables of each tension rule: the spanning and free tables
    /// never exceed them and claim no dead end; the box (paper) tables call some
    /// strict-legal configuration a dead end, which is why `strict` must not use them.
    #[test]
    fn spanning_and_free_tables_are_admissible_under_strict_and_box_tables_are_not() {
        let env = Env::new(World::empty(7, 7), Robot::new(2.5));
        let goal = Config::default_stance(Cell::new(3, 3));
        let strict = Profile::strict();
        assert!(strict.is_legal(&env, &goal));
        let pk = Packing::new(&env).expect("packs");
        let term = Termination::start(Budget::default());
        let cells = CellMask::new(&env, false);
        let window = (Cell::new(0, 0), Cell::new(6, 6));
        let mut dist = std::collections::HashMap::from([(goal, 0u32)]);
        let mut q = VecDeque::from([goal]);
        while let Some(c) = q.pop_front() {
            let d = dist[&c];
            for limb in crate::Limb::ALL {
                let around = if limb == crate::Limb::Body {
                    c.feet[0]
                } else {
                    c.body
                };
                for to in env.cells_within_reach(around) {
                    if to != c.get(limb) && strict.check_move(&env, &c, limb, to).is_ok() {
                        let n = c.with(limb, to);
                        dist.entry(n).or_insert_with(|| {
                            q.push_back(n);
                            d + 1
                        });
                    }
                }
            }
        }
        assert!(dist.len() > 10_000, "{} states", dist.len());
        let mut box_dead = 0;
        for (t, expect_admissible) in [
            (Tension::Spanning, true),
            (Tension::Free, true),
            (Tension::Box, false),
        ] {
            let shapes = Shapes::new(&pk, env.reach_sq(), t).expect("shapes");
            let tab = FastPatterns::build(
                &pk,
                &shapes,
                &cells,
                Goal::Config(goal),
                window,
                &[0, 1],
                None,
                1,
                &term,
            )
            .expect("tables");
            for (c, &d) in &dist {
                let k = pk.encode(c).expect("packs");
                match tab.h(&pk, k) {
                    Some(h) => assert!(h <= d, "{t:?}: h {h} > {d} at {c}"),
                    None if expect_admissible => panic!("{t:?}: false dead end at {c}"),
                    None => box_dead += 1,
                }
            }
        }
        assert!(
            box_dead > 0,
            "the box tables claim no dead end under strict"
        );
    }
}

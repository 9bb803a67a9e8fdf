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

use super::moves::{MoveGen, ShapeTables};
use super::packing::Packing;
use crate::planner::{Limit, Termination};
use crate::{Cell, Config};

/// The goal the distances are measured to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PatternGoal {
    /// The projections of this configuration.
    Config(Config),
    /// Every valid projected state with the body on this cell.
    Body(Cell),
}

const NONE: u32 = u32::MAX;
const FAR: u16 = u16::MAX;

#[derive(Clone, Copy, Debug)]
struct BodyMove {
    dx: i8,
    dy: i8,
    pid2: u32,
}

/// One projection (body, foot i, foot j).
#[derive(Debug)]
struct Pattern {
    i: usize,
    j: usize,
    /// Pair id of `(oi, oj)` (index `oi * n + oj`), or `NONE`.
    pid: Vec<u32>,
    npairs: usize,
    /// Distance (doubled units) per window cell and pair id.
    dist: Vec<u16>,
}

/// The pattern tables for one goal and window.
#[derive(Debug)]
pub struct Patterns {
    n: usize,
    lo: Cell,
    ww: i32,
    wh: i32,
    pats: Vec<Pattern>,
    bytes: u64,
    /// Whether the window is the whole grid (window index = cell index).
    whole: bool,
    /// Projected states settled while building (all six patterns).
    pub settled: u64,
}

/// The three ways to split four feet into two pairs, as pattern indices (see `PAIRS`).
const PAIRINGS: [(usize, usize); 3] = [(0, 5), (1, 4), (2, 3)];

/// Shared inputs of the six builds.
struct Ctx<'a> {
    t: &'a ShapeTables,
    pk: Packing,
    n: usize,
    r: i32,
    side: i32,
    /// `cm[a][oa][b]`: offsets of foot b compatible with foot a at `oa`.
    cm: Vec<u128>,
    /// Offsets left of, right of, below, above the body.
    dir: [u128; 4],
    colmask: Vec<u128>,
    /// Free, in-reach offsets per window cell (0 when the cell itself is not free).
    free: Vec<u128>,
    lo: Cell,
    ww: i32,
    wh: i32,
}

impl Ctx<'_> {
    fn cm(&self, a: usize, oa: u32, b: usize) -> u128 {
        self.cm[(a * self.n + oa as usize) * 4 + b]
    }

    fn shift(&self, x: u128, dx: i32, dy: i32) -> u128 {
        let k = dy * self.side + dx;
        let y = if k >= 0 { x << k } else { x >> -k };
        y & self.colmask[(dx + 2 * self.r) as usize]
    }

    fn local(&self, c: Cell) -> Option<usize> {
        let (x, y) = (c.x - self.lo.x, c.y - self.lo.y);
        (x >= 0 && y >= 0 && x < self.ww && y < self.wh).then(|| (y * self.ww + x) as usize)
    }

    fn cell(&self, l: usize) -> Cell {
        Cell::new(
            self.lo.x + l as i32 % self.ww,
            self.lo.y + l as i32 / self.ww,
        )
    }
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

impl Patterns {
    /// Builds the six tables, or `None` when the fast move tables are not in use (another
    /// profile, anchors) or the reach is longer than 5 cells. `Err` when the budget ran out.
    pub fn build(
        moves: &MoveGen<'_>,
        goal: PatternGoal,
        window: (Cell, Cell),
        term: &Termination,
    ) -> Option<Result<Self, Limit>> {
        let t = moves.shapes()?;
        let pk = moves.packing();
        let n = pk.offsets();
        if n > 128 {
            return None;
        }
        let (r, side) = (pk.reach_cells(), pk.side());
        let mut cm = vec![0u128; 4 * n * 4];
        for a in 0..4 {
            for &oa in &t.disc {
                for b in 0..4 {
                    if a == b {
                        continue;
                    }
                    let mut m = 0u128;
                    for &ob in &t.disc {
                        if t.pair_ok(a, oa, b, ob) {
                            m |= 1 << ob;
                        }
                    }
                    cm[(a * n + oa as usize) * 4 + b] = m;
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
        let (lo, hi) = window;
        let (ww, wh) = (hi.x - lo.x + 1, hi.y - lo.y + 1);
        if ww <= 0 || wh <= 0 {
            return None;
        }
        let (w, h) = moves.world_size();
        let free_cell = |c: Cell| {
            c.x >= 0 && c.y >= 0 && c.x < w && c.y < h && moves.free_index(pk.cell_index(c))
        };
        let free = (0..(ww * wh) as usize)
            .map(|l| {
                let b = Cell::new(lo.x + l as i32 % ww, lo.y + l as i32 / ww);
                if !free_cell(b) {
                    return 0;
                }
                t.disc
                    .iter()
                    .filter(|&&o| {
                        let (dx, dy) = pk.offset(o);
                        free_cell(b.offset(dx, dy))
                    })
                    .fold(0u128, |m, &o| m | 1 << o)
            })
            .collect();
        let ctx = Ctx {
            t,
            pk,
            n,
            r,
            side,
            cm,
            dir,
            colmask,
            free,
            lo,
            ww,
            wh,
        };
        let mut out = Self {
            n,
            lo,
            ww,
            wh,
            pats: Vec::with_capacity(6),
            bytes: 0,
            whole: lo == Cell::new(0, 0) && (ww, wh) == moves.world_size(),
            settled: 0,
        };
        for &(i, j) in &super::moves::PAIRS {
            match build_pattern(&ctx, i, j, goal, term, out.bytes) {
                Ok((p, settled, bytes)) => {
                    out.bytes += (p.dist.len() * 2 + p.pid.len() * 4) as u64;
                    let _ = bytes;
                    out.settled += settled;
                    out.pats.push(p);
                }
                Err(limit) => return Some(Err(limit)),
            }
        }
        Some(Ok(out))
    }

    /// Bytes the tables hold.
    pub fn bytes(&self) -> u64 {
        self.bytes
    }

    /// The bound for a packed configuration (body inside the window), or `None` when some
    /// projection cannot reach the goal (no plan from there).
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
            PAIRINGS
                .iter()
                .map(|&(a, b)| (d[a] + d[b]).div_ceil(2))
                .max()
                .unwrap_or(0),
        )
    }
}

/// Builds one pattern: pairs and their completions, body moves, validity, then a
/// Dijkstra (bucketed, costs 1 and 2) from the goal states.
fn build_pattern(
    c: &Ctx<'_>,
    i: usize,
    j: usize,
    goal: PatternGoal,
    term: &Termination,
    held: u64,
) -> Result<(Pattern, u64, u64), Limit> {
    let n = c.n;
    let (k, l) = {
        let mut rest = (0..4).filter(|&f| f != i && f != j);
        (
            rest.next().expect("two left"),
            rest.next().expect("two left"),
        )
    };
    // 1. Pairs (oi, oj) with at least one completion (ok, ol), and those completions.
    let mut pid = vec![NONE; n * n];
    let mut pairs: Vec<(u32, u32)> = Vec::new();
    let mut comp: Vec<u128> = Vec::new();
    let mut nonempty: Vec<u128> = Vec::new();
    let mut row = vec![0u128; n];
    for &oi in &c.t.disc {
        for oj in bits(c.cm(i, oi, j)) {
            let mut ne = 0u128;
            row.fill(0);
            for ok in bits(c.cm(i, oi, k) & c.cm(j, oj, k)) {
                let mut ml = c.cm(i, oi, l) & c.cm(j, oj, l) & c.cm(k, ok, l);
                // The tension box: whatever side the three feet leave empty, foot l fills.
                let mut have = [false; 4];
                for o in [oi, oj, ok] {
                    let (dx, dy) = c.pk.offset(o);
                    have[0] |= dx < 0;
                    have[1] |= dx > 0;
                    have[2] |= dy < 0;
                    have[3] |= dy > 0;
                }
                for (s, &h) in have.iter().enumerate() {
                    if !h {
                        ml &= c.dir[s];
                    }
                }
                if ml != 0 {
                    row[ok as usize] = ml;
                    ne |= 1 << ok;
                }
            }
            if ne != 0 {
                pid[oi as usize * n + oj as usize] = pairs.len() as u32;
                pairs.push((oi, oj));
                comp.extend_from_slice(&row);
                nonempty.push(ne);
            }
        }
    }
    let np = pairs.len();
    let t1 = term.elapsed();
    // 2. Body moves possible at the shape level (every cell free).
    let edge = |p1: usize, p2: usize, dx: i32, dy: i32, mb: u128| -> bool {
        let ks = nonempty[p1] & mb & c.shift(nonempty[p2], dx, dy);
        let didx = dy * c.side + dx;
        bits(ks).any(|ok| {
            let other = comp[p2 * n + (ok as i32 - didx) as usize];
            comp[p1 * n + ok as usize] & mb & c.shift(other, dx, dy) != 0
        })
    };
    let mut moves_start = Vec::with_capacity(np + 1);
    let mut moves: Vec<BodyMove> = Vec::new();
    let all = u128::MAX;
    for (p1, &(oi, oj)) in pairs.iter().enumerate() {
        moves_start.push(moves.len());
        let (ix, iy) = c.pk.offset(oi);
        let (jx, jy) = c.pk.offset(oj);
        for dy in -2 * c.r..=2 * c.r {
            for dx in -2 * c.r..=2 * c.r {
                if (dx, dy) == (0, 0)
                    || !c.pk.in_square(ix - dx, iy - dy)
                    || !c.pk.in_square(jx - dx, jy - dy)
                {
                    continue;
                }
                let q = c.pk.offset_index(ix - dx, iy - dy) as usize * n
                    + c.pk.offset_index(jx - dx, jy - dy) as usize;
                let p2 = pid[q];
                if p2 != NONE && edge(p1, p2 as usize, dx, dy, all) {
                    moves.push(BodyMove {
                        dx: dx as i8,
                        dy: dy as i8,
                        pid2: p2,
                    });
                }
            }
        }
    }
    moves_start.push(moves.len());
    let t2 = term.elapsed();
    // 3. Valid projected states per window cell.
    let cells = (c.ww * c.wh) as usize;
    let words = (cells * np).div_ceil(64);
    let mut valid = vec![0u64; words];
    for (cell, &mb) in c.free.iter().enumerate() {
        if mb == 0 {
            continue;
        }
        for (p, &(oi, oj)) in pairs.iter().enumerate() {
            if mb >> oi & 1 == 0 || mb >> oj & 1 == 0 {
                continue;
            }
            let ok = bits(nonempty[p] & mb).any(|ok| comp[p * n + ok as usize] & mb != 0);
            if ok {
                let s = cell * np + p;
                valid[s / 64] |= 1 << (s % 64);
            }
        }
    }
    let is_valid = |s: usize| valid[s / 64] >> (s % 64) & 1 == 1;
    let bytes =
        held + (cells * np * 2 + n * n * 4 + comp.len() * 16 + moves.len() * 8 + words * 8) as u64;
    if let Some(limit) = term.exceeded(0, bytes) {
        return Err(limit);
    }
    let t3 = term.elapsed();
    // 4. Dijkstra from the goal states.
    let mut dist = vec![FAR; cells * np];
    let mut buckets: Vec<Vec<u32>> = vec![Vec::new(); 3];
    match goal {
        PatternGoal::Config(g) => {
            let (dxi, dyi) = (g.feet[i].x - g.body.x, g.feet[i].y - g.body.y);
            let (dxj, dyj) = (g.feet[j].x - g.body.x, g.feet[j].y - g.body.y);
            if let Some(cell) = c.local(g.body) {
                if c.pk.in_square(dxi, dyi) && c.pk.in_square(dxj, dyj) {
                    let q = c.pk.offset_index(dxi, dyi) as usize * n
                        + c.pk.offset_index(dxj, dyj) as usize;
                    if pid[q] != NONE && is_valid(cell * np + pid[q] as usize) {
                        let s = cell * np + pid[q] as usize;
                        dist[s] = 0;
                        buckets[0].push(s as u32);
                    }
                }
            }
        }
        PatternGoal::Body(b) => {
            if let Some(cell) = c.local(b) {
                for p in 0..np {
                    let s = cell * np + p;
                    if is_valid(s) {
                        dist[s] = 0;
                        buckets[0].push(s as u32);
                    }
                }
            }
        }
    }
    let mut clique_i = vec![false; cells * n];
    let mut clique_j = vec![false; cells * n];
    let mut settled = 0u64;
    let mut g = 0usize;
    loop {
        if g >= buckets.len() {
            break;
        }
        let Some(s) = buckets[g].pop() else {
            if buckets[g..].iter().all(|b| b.is_empty()) {
                break;
            }
            g += 1;
            continue;
        };
        let s = s as usize;
        if usize::from(dist[s]) != g {
            continue;
        }
        settled += 1;
        if settled % 65_536 == 0 {
            if let Some(limit) = term.exceeded(0, bytes) {
                return Err(limit);
            }
        }
        if buckets.len() < g + 3 {
            buckets.resize_with(g + 3, Vec::new);
        }
        let (cell, p) = (s / np, s % np);
        let (oi, oj) = pairs[p];
        let mb = c.free[cell];
        let g1 = (g + 1).min(usize::from(FAR - 1)) as u16;
        let g2 = (g + 2).min(usize::from(FAR - 1)) as u16;
        // Foot i anywhere that keeps the state valid (foot j fixed): one clique per (b, oj).
        if !clique_i[cell * n + oj as usize] {
            clique_i[cell * n + oj as usize] = true;
            for oi2 in bits(c.cm(j, oj, i) & mb) {
                let p2 = pid[oi2 as usize * n + oj as usize];
                if p2 == NONE {
                    continue;
                }
                let s2 = cell * np + p2 as usize;
                if is_valid(s2) && dist[s2] > g2 {
                    dist[s2] = g2;
                    buckets[g + 2].push(s2 as u32);
                }
            }
        }
        if !clique_j[cell * n + oi as usize] {
            clique_j[cell * n + oi as usize] = true;
            for oj2 in bits(c.cm(i, oi, j) & mb) {
                let p2 = pid[oi as usize * n + oj2 as usize];
                if p2 == NONE {
                    continue;
                }
                let s2 = cell * np + p2 as usize;
                if is_valid(s2) && dist[s2] > g2 {
                    dist[s2] = g2;
                    buckets[g + 2].push(s2 as u32);
                }
            }
        }
        // The body, feet fixed, when one completion is legal at both ends.
        let b = c.cell(cell);
        for m in &moves[moves_start[p]..moves_start[p + 1]] {
            let Some(cell2) = c.local(b.offset(i32::from(m.dx), i32::from(m.dy))) else {
                continue;
            };
            let s2 = cell2 * np + m.pid2 as usize;
            if dist[s2] <= g1 || !is_valid(s2) {
                continue;
            }
            if edge(p, m.pid2 as usize, i32::from(m.dx), i32::from(m.dy), mb) {
                dist[s2] = g1;
                buckets[g + 1].push(s2 as u32);
            }
        }
    }
    if std::env::var_os("REACH_DEBUG").is_some() {
        eprintln!("pattern {i}{j}: pairs {np} moves {} (avg {:.1}) cells {cells} settled {settled} t {t1:.3} {t2:.3} {t3:.3} {:.3}", moves.len(), moves.len() as f64 / np as f64, term.elapsed());
    }
    Ok((
        Pattern {
            i,
            j,
            pid,
            npairs: np,
            dist,
        },
        settled,
        bytes,
    ))
}

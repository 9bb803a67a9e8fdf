//! One projection's distances: a bucketed Dijkstra (Dial's) from the goal's projection over
//! the projected moves, with the costs of [`TableCost`](super::TableCost): action levels
//! (foot moves 2, body moves 1, in doubled units) or execution time (the weights of
//! `weights.rs`), one loop per kind through [`Costs`].

use super::mask::Mask;
use super::shapes::ShapePattern;
use super::tables::{BuildCounts, Frame};
use super::weights::TimeWeights;
use super::{PatternGoal, NONE};
use crate::search::{Limit, Termination};

/// A stored distance: `u8` action levels or `u16` time units. `FAR` is not (yet) reached;
/// distances above `TOP` saturate there (a lower bound).
pub(super) trait Level: Copy + Ord + Into<u32> + Send {
    const FAR: Self;
    const TOP: Self;
    /// `v`, saturated at `TOP`.
    fn at(v: usize) -> Self;
}

impl Level for u8 {
    const FAR: u8 = u8::MAX;
    const TOP: u8 = u8::MAX - 1;
    #[inline(always)]
    fn at(v: usize) -> u8 {
        v.min(usize::from(Self::TOP)) as u8
    }
}

impl Level for u16 {
    const FAR: u16 = u16::MAX;
    const TOP: u16 = u16::MAX - 1;
    #[inline(always)]
    fn at(v: usize) -> u16 {
        v.min(usize::from(Self::TOP)) as u16
    }
}

/// What one build's projected moves cost, one implementation per
/// [`TableCost`](super::TableCost) so that each kind compiles to its own loop: under action
/// levels every foot move costs 2 and every body move 1, constants the compiler folds into
/// the loop (each clique relaxed once, no push beyond level `g + 2`); under time each move
/// has its own weight.
pub(super) trait Costs {
    /// The stored distance.
    type D: Level;
    /// Whether every foot move costs the same and no move more than 2: then the first
    /// member of a clique settled is its nearest (each clique is relaxed once) and the
    /// queue only ever needs levels `g + 1` and `g + 2`.
    const UNIFORM: bool;
    /// Foot `moved` from offset `a` to `b` (`n` offsets).
    fn foot(&self, n: usize, moved: usize, a: u32, b: u32) -> usize;
    /// Listed move `k` of the projection (an index into its `moves`).
    fn body(&self, k: usize) -> usize;
}

/// Action levels: foot moves 2, body moves 1.
pub(super) struct ActionCosts;

impl Costs for ActionCosts {
    type D = u8;
    const UNIFORM: bool = true;
    #[inline(always)]
    fn foot(&self, _: usize, _: usize, _: u32, _: u32) -> usize {
        2
    }
    #[inline(always)]
    fn body(&self, _: usize) -> usize {
        1
    }
}

/// Execution time: the weights of `weights.rs`, the body moves' computed once per build.
pub(super) struct TimeCosts<'w> {
    w: &'w TimeWeights,
    /// Per listed move of the projection, its cost.
    body: Vec<u16>,
}

impl<'w> TimeCosts<'w> {
    /// The costs of projection `which` of `f` under `w`.
    pub(super) fn new<M>(f: &Frame<'_, M>, which: usize, w: &'w TimeWeights) -> Self {
        let sp = f.shapes.pat(which);
        let mut body = vec![0u16; sp.moves.len()];
        for p in 0..sp.pairs.len() {
            let range = sp.moves_start[p] as usize..sp.moves_start[p + 1] as usize;
            for (k, m) in sp.moves[range.clone()].iter().enumerate() {
                let d = (i32::from(m.dx), i32::from(m.dy));
                body[range.start + k] = w.body(&f.pk, (sp.i, sp.j), sp.pairs[p], d);
            }
        }
        Self { w, body }
    }
}

impl Costs for TimeCosts<'_> {
    type D = u16;
    const UNIFORM: bool = false;
    #[inline]
    fn foot(&self, n: usize, moved: usize, a: u32, b: u32) -> usize {
        usize::from(self.w.foot(n, moved, a, b))
    }
    #[inline]
    fn body(&self, k: usize) -> usize {
        usize::from(self.body[k])
    }
}

#[cfg(test)]
thread_local! {
    /// Tests only: action-level builds on this thread walk the listed body moves, as
    /// before the class sets, to compare the two.
    pub(super) static LISTED_ONLY: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

/// Whether this build walks the listed body moves under action levels too (tests only).
fn listed_only() -> bool {
    #[cfg(test)]
    return LISTED_ONLY.with(std::cell::Cell::get);
    #[cfg(not(test))]
    false
}

/// Sets `dist[s2]` to level `nd` and queues it when that is shorter. Under uniform costs
/// the caller has made the queue long enough.
#[inline(always)]
fn relax<C: Costs>(dist: &mut [C::D], buckets: &mut Vec<Vec<u32>>, s2: usize, nd: usize) {
    let v = C::D::at(nd);
    if dist[s2] > v {
        dist[s2] = v;
        let b: u32 = v.into();
        let b = b as usize;
        if !C::UNIFORM && buckets.len() <= b {
            buckets.resize_with(b + 1, Vec::new);
        }
        buckets[b].push(s2 as u32);
    }
}

/// Fills one projection's distances (`which`: index into the shapes' six projections) under
/// `costs`. The kept distances were reserved by the caller; the scratch space is reserved
/// here.
pub(super) fn build_table<C: Costs, M: Mask>(
    f: &Frame<'_, M>,
    which: usize,
    costs: &C,
    term: &Termination,
) -> Result<(Vec<C::D>, BuildCounts), Limit> {
    let sh = f.shapes;
    let sp = sh.pat(which);
    let (i, j, n) = (sp.i, sp.j, sh.n);
    let np = sp.pairs.len();
    let cells = (f.ww * f.wh) as usize;
    // Scratch: the clique flags, the move boxes and the move steps and weights now;
    // the bucket queues as they grow.
    let mut held = term.reserve((2 * cells * n + cells + sp.moves.len() * 10) as u64)?;
    let mut queued = 0usize;
    let mut counts = BuildCounts::default();
    // Valid states start FAR, invalid ones 0 (nothing relaxes them).
    let mut dist = vec![C::D::at(0); cells * np];
    // Under uniform costs the body moves run on per-class sets ([`Classes`]); under time
    // on the listed moves.
    let mut classes = if C::UNIFORM && !listed_only() {
        let c = Classes::new(f, sp);
        held.grow(c.bytes())?;
        Some(c)
    } else {
        None
    };
    let (k, l) = {
        let mut rest = (0..4).filter(|&f| f != i && f != j);
        (rest.next().unwrap_or(0), rest.next().unwrap_or(0))
    };
    for (cell, &mb) in f.free.iter().enumerate() {
        if let Some(limit) = term.exceeded(0, 0) {
            return Err(limit);
        }
        if mb.is_zero() {
            continue;
        }
        let row = &mut dist[cell * np..(cell + 1) * np];
        if f.full[cell] {
            row.fill(C::D::FAR);
            if let Some(c) = &mut classes {
                (0..np).for_each(|p| c.unreach(cell, p));
            }
            continue;
        }
        // Each foot on its own free offsets (its leg clear of obstacles under `strict`).
        let fm = &f.feet[cell];
        for (p, &(oi, oj)) in sp.pairs.iter().enumerate() {
            if !fm[i].has(oi) || !fm[j].has(oj) {
                continue;
            }
            if (sp.nonempty[p] & fm[k])
                .bits()
                .any(|ok| !(sp.comp[p * n + ok as usize] & fm[l]).is_zero())
            {
                row[p] = C::D::FAR;
                if let Some(c) = &mut classes {
                    c.unreach(cell, p);
                }
            }
        }
    }
    let mut buckets: Vec<Vec<u32>> = vec![Vec::new(); 3];
    let mut seed = |cell: usize, p: usize, dist: &mut Vec<C::D>| {
        let s = cell * np + p;
        if dist[s] == C::D::FAR {
            dist[s] = C::D::at(0);
            buckets[0].push(s as u32);
        }
    };
    match f.goal {
        PatternGoal::Config(g) => {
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
        PatternGoal::Body(b) => {
            if let Some(cell) = f.local(b) {
                for p in 0..np {
                    seed(cell, p, &mut dist);
                }
            }
        }
    }
    if let Some(c) = &mut classes {
        for &s in &buckets[0] {
            c.mark(s as usize);
        }
    }
    // Per listed move, the step in `dist` from its source state to its target (for cells
    // far enough from the window's edge that no move leaves it).
    let listed = classes.is_none();
    let mut deltas = vec![0isize; if listed { sp.moves.len() } else { 0 }];
    for p in 0..if listed { np } else { 0 } {
        let range = sp.moves_start[p] as usize..sp.moves_start[p + 1] as usize;
        for (m, d) in sp.moves[range.clone()].iter().zip(&mut deltas[range]) {
            let step = i64::from(m.dy) * i64::from(f.ww) + i64::from(m.dx);
            *d = (step * np as i64 + i64::from(m.pid2) - p as i64) as isize;
        }
    }
    let walk = Walk {
        f,
        sp,
        costs,
        deltas: &deltas,
    };
    // Per pair, the bounding box of its body steps: a cell whose box stays in the window
    // walks its moves without testing each target's place.
    let reach2 = 2 * sh.r;
    let bbox: Vec<[i32; 4]> = (0..if listed { np } else { 0 })
        .map(|p| {
            let range = sp.moves_start[p] as usize..sp.moves_start[p + 1] as usize;
            sp.moves[range].iter().fold(
                [reach2, -reach2, reach2, -reach2],
                |[x0, x1, y0, y1], m| {
                    let (dx, dy) = (i32::from(m.dx), i32::from(m.dy));
                    [x0.min(dx), x1.max(dx), y0.min(dy), y1.max(dy)]
                },
            )
        })
        .collect();
    let mut clique_i = vec![false; cells * n];
    let mut clique_j = vec![false; cells * n];
    let mut g = 0usize;
    let top: u32 = C::D::TOP.into();
    let top = top as usize;
    let cap = f.cap.map_or(top, usize::from).min(top - 1);
    let mut stopped_at = None;
    while g < buckets.len() {
        if g > cap {
            stopped_at = Some(g);
            break;
        }
        let Some(s) = buckets[g].pop() else {
            // A settled level is never pushed to again: free its queue (the levels' queues
            // together hold every push of the build, several times the kept table).
            buckets[g] = Vec::new();
            g += 1;
            if let (Some(c), Some(next)) = (&mut classes, buckets.get(g + 1)) {
                // The foot moves' targets at the new level's `g + 1`.
                for &s2 in next {
                    let s2 = s2 as usize;
                    let at: u32 = dist[s2].into();
                    if at as usize == g + 1 {
                        c.mark(s2);
                    }
                }
            }
            continue;
        };
        let s = s as usize;
        let at: u32 = dist[s].into();
        if at as usize != g {
            continue;
        }
        counts.settled += 1;
        if counts.settled.is_multiple_of(1024) {
            if let Some(limit) = term.exceeded(0, 0) {
                return Err(limit);
            }
            // Levels below `g` are freed.
            let now: usize = buckets[g..].iter().map(Vec::capacity).sum();
            if now > queued {
                held.grow(((now - queued) * 4) as u64)?;
                queued = now;
            }
        }
        let (cell, p) = (s / np, s % np);
        let (oi, oj) = sp.pairs[p];
        let mb = f.free[cell];
        let full = f.full[cell];
        counts.full_settled += u64::from(full);
        if C::UNIFORM && buckets.len() < g + 3 {
            buckets.resize_with(g + 3, Vec::new);
        }
        // Foot i (then j) anywhere that keeps the state valid, the other foot fixed: one
        // clique per (cell, other offset). Under action levels every member costs 2, so
        // the first member settled is the nearest and each clique is relaxed once; under
        // time each move has its own cost.
        for (flags, moved, om, of) in [(&mut clique_i, i, oi, oj), (&mut clique_j, j, oj, oi)]
        {
            if C::UNIFORM {
                if flags[cell * n + of as usize] {
                    continue;
                }
                flags[cell * n + of as usize] = true;
            }
            let set = sp.foot_sets[usize::from(moved != i) * n + of as usize];
            for o2 in (set & mb).bits() {
                let q = if moved == i {
                    o2 as usize * n + of as usize
                } else {
                    of as usize * n + o2 as usize
                };
                let p2 = sp.pid[q];
                let w = costs.foot(n, moved, o2, om);
                relax::<C>(&mut dist, &mut buckets, cell * np + p2 as usize, g + w);
            }
        }
        if let Some(c) = &mut classes {
            class_moves::<C, M>(f, sp, c, &mut dist, &mut buckets, &mut counts, (cell, p), g);
            continue;
        }
        let at = Settled { s, p, g, mb, full };
        // Each case its own loop (no per-move test of the cell's place).
        let [x0, x1, y0, y1] = bbox[p];
        let (x, y) = ((cell % f.ww as usize) as i32, (cell / f.ww as usize) as i32);
        if x + x0 >= 0 && y + y0 >= 0 && x + x1 < f.ww && y + y1 < f.wh {
            body_moves::<C, M, false>(&walk, &mut dist, &mut buckets, &mut counts, &at);
        } else {
            body_moves::<C, M, true>(&walk, &mut dist, &mut buckets, &mut counts, &at);
        }
    }
    if let Some(level) = stopped_at {
        // Every state not settled has a distance above the last level settled.
        let floor = C::D::at(level);
        for v in dist.iter_mut() {
            if *v > floor {
                *v = floor;
            }
        }
        // States settled keep their exact values (all <= cap < floor).
    }
    Ok((dist, counts))
}

/// What the body moves of every settled state read.
struct Walk<'a, C, M> {
    f: &'a Frame<'a, M>,
    sp: &'a ShapePattern<M>,
    costs: &'a C,
    /// Per listed move, the step in `dist` from its source state to its target.
    deltas: &'a [isize],
}

/// A settled state: its index, pair, level and its cell's free offsets.
struct Settled<M> {
    s: usize,
    p: usize,
    g: usize,
    mb: M,
    full: bool,
}

/// The body moves of `at`, feet fixed, when one completion is legal at both ends. `EDGE`:
/// near the window's edge, where a move counts once its target cell is inside.
#[inline(always)]
fn body_moves<C: Costs, M: Mask, const EDGE: bool>(
    w: &Walk<'_, C, M>,
    dist: &mut [C::D],
    buckets: &mut Vec<Vec<u32>>,
    counts: &mut BuildCounts,
    at: &Settled<M>,
) {
    let (f, sp) = (w.f, w.sp);
    let Settled { s, p, g, mb, full } = *at;
    let (m0, m1) = (sp.moves_start[p] as usize, sp.moves_start[p + 1] as usize);
    let cell = s / sp.pairs.len();
    let (x, y) = ((cell % f.ww as usize) as i32, (cell / f.ww as usize) as i32);
    for (k, (m, &delta)) in sp.moves[m0..m1].iter().zip(&w.deltas[m0..m1]).enumerate() {
        let (dx, dy) = (i32::from(m.dx), i32::from(m.dy));
        if EDGE && (((x + dx) as u32) >= f.ww as u32 || ((y + dy) as u32) >= f.wh as u32) {
            continue;
        }
        let s2 = (s as isize + delta) as usize;
        let nd = g + w.costs.body(m0 + k);
        if dist[s2] <= C::D::at(nd) {
            continue;
        }
        // With every offset free the world-independent edge holds as listed.
        if !full {
            counts.edge_tests += 1;
            let oi2 = sp.pairs[m.pid2 as usize].0;
            if !f.shapes.edge_to(sp, p, m.pid2 as usize, oi2, dx, dy, mb) {
                continue;
            }
        }
        relax::<C>(dist, buckets, s2, nd);
    }
}

/// The body moves under uniform costs, as sets. A body move keeps both feet's cells, so
/// the states of one class (foot `i`'s cell, the vector from foot `i` to foot `j`) are
/// those the body moves of each other may reach, each named by its offset of foot `i`.
/// Each class keeps one set: the offsets where it has no state still above the next level
/// (a state reached at most one level above the one settling, or no state at all: out of
/// the window, not valid). A settled state's moves are its pair's listed targets
/// (`move_mask`) outside that set, so a target reached before costs nothing, where the
/// list tested each.
pub(super) struct Classes<M> {
    /// Per class, the offsets of foot `i` it has no unreached state at.
    reached: Vec<M>,
    /// Per window cell, its class base (`(y * cw + x) * nr`, `cw` the window's width
    /// and twice the reach, `nr` the number of vectors).
    base: Vec<u32>,
    /// Per pair, its offset of foot `i` and its class's offset from its body cell's base.
    of_pair: Vec<(u32, u32)>,
    /// Per offset, its step in window cells (`dy * ww + dx`).
    step: Vec<isize>,
    np: usize,
}

impl<M: Mask> Classes<M> {
    /// Every class reached; the classification makes each valid state unreached.
    fn new(f: &Frame<'_, M>, sp: &ShapePattern<M>) -> Self {
        let (r, np) = (f.shapes.r, sp.pairs.len());
        let (cw, ch) = (f.ww + 2 * r, f.wh + 2 * r);
        // The vectors from foot i to foot j, numbered densely.
        let span = 4 * r + 1;
        let vec_of = |(oi, oj): (u32, u32)| {
            let ((ix, iy), (jx, jy)) = (f.pk.offset(oi), f.pk.offset(oj));
            ((jy - iy + 2 * r) * span + jx - ix + 2 * r) as usize
        };
        let mut vec_id = vec![NONE; (span * span) as usize];
        let mut nr = 0u32;
        for &q in &sp.pairs {
            let v = vec_of(q);
            if vec_id[v] == NONE {
                vec_id[v] = nr;
                nr += 1;
            }
        }
        let of_pair = sp
            .pairs
            .iter()
            .map(|&(oi, oj)| {
                let (ix, iy) = f.pk.offset(oi);
                let foot = ((iy + r) * cw + ix + r) as u32;
                (oi, foot * nr + vec_id[vec_of((oi, oj))])
            })
            .collect();
        let base = (0..f.wh)
            .flat_map(|y| (0..f.ww).map(move |x| (y * cw + x) as u32 * nr))
            .collect();
        let step = (0..f.shapes.n as u32)
            .map(|o| {
                let (dx, dy) = f.pk.offset(o);
                (dy * f.ww + dx) as isize
            })
            .collect();
        Self {
            reached: vec![M::ALL; (cw * ch) as usize * nr as usize],
            base,
            of_pair,
            step,
            np,
        }
    }

    /// State `(cell, p)` is valid and not reached yet.
    #[inline(always)]
    fn unreach(&mut self, cell: usize, p: usize) {
        let (oi, k) = self.of_pair[p];
        let k = (self.base[cell] + k) as usize;
        self.reached[k] = self.reached[k].and_not(M::bit(oi));
    }

    /// Bytes held.
    fn bytes(&self) -> u64 {
        (self.reached.len() * M::bytes()
            + self.base.len() * 4
            + self.of_pair.len() * 8
            + self.step.len() * 8) as u64
    }

    /// The class of state `s` and its offset of foot `i`.
    #[inline(always)]
    fn class(&self, s: usize) -> (usize, u32) {
        let (oi, k) = self.of_pair[s % self.np];
        ((self.base[s / self.np] + k) as usize, oi)
    }

    /// State `s` is reached.
    #[inline(always)]
    fn mark(&mut self, s: usize) {
        let (k, oi) = self.class(s);
        self.reached[k] |= M::bit(oi);
    }
}

/// The body moves of settled state `(cell, p)` (level `g`) under uniform costs: every target of
/// its pair not reached yet whose edge holds goes to level `g + 1`.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn class_moves<C: Costs, M: Mask>(
    f: &Frame<'_, M>,
    sp: &ShapePattern<M>,
    c: &mut Classes<M>,
    dist: &mut [C::D],
    buckets: &mut Vec<Vec<u32>>,
    counts: &mut BuildCounts,
    (cell, p): (usize, usize),
    g: usize,
) {
    let n = f.shapes.n;
    let (oi, k) = c.of_pair[p];
    let k = (c.base[cell] + k) as usize;
    let targets = sp.move_mask[p].and_not(c.reached[k]);
    if targets.is_zero() {
        return;
    }
    let (mb, full) = (f.free[cell], f.full[cell]);
    let oj = sp.pairs[p].1;
    for oi2 in targets.bits() {
        // The body moves by `d = offset(oi) - offset(oi2)`: both offsets shift by its
        // index step, the cell by its window step.
        let oj2 = oj + oi2 - oi;
        let p2 = sp.pid[oi2 as usize * n + oj2 as usize] as usize;
        if !full {
            counts.edge_tests += 1;
            let ((x1, y1), (x2, y2)) = (f.pk.offset(oi), f.pk.offset(oi2));
            if !f.shapes.edge_to(sp, p, p2, oi2, x1 - x2, y1 - y2, mb) {
                continue;
            }
        }
        let cell2 = (cell as isize + c.step[oi as usize] - c.step[oi2 as usize]) as usize;
        let s2 = cell2 * c.np + p2;
        c.reached[k] |= M::bit(oi2);
        relax::<C>(dist, buckets, s2, g + 1);
    }
}

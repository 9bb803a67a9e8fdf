//! One projection's distances: a bucketed Dijkstra (Dial's) from the goal's projection over
//! the projected moves, with the costs of [`TableCost`]: action levels (foot moves 2, body
//! moves 1, in doubled units) or execution time (the weights of `weights.rs`).

use super::tables::{BuildCounts, Frame};
use super::weights::TableCost;
use super::{bits, PatternGoal, NONE};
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
    fn at(v: usize) -> u8 {
        v.min(usize::from(Self::TOP)) as u8
    }
}

impl Level for u16 {
    const FAR: u16 = u16::MAX;
    const TOP: u16 = u16::MAX - 1;
    fn at(v: usize) -> u16 {
        v.min(usize::from(Self::TOP)) as u16
    }
}

/// Sets `dist[s2]` to level `nd` and queues it when that is shorter.
fn relax<D: Level>(dist: &mut [D], buckets: &mut Vec<Vec<u32>>, s2: usize, nd: usize) {
    let v = D::at(nd);
    if dist[s2] > v {
        dist[s2] = v;
        let b: u32 = v.into();
        let b = b as usize;
        if buckets.len() <= b {
            buckets.resize_with(b + 1, Vec::new);
        }
        buckets[b].push(s2 as u32);
    }
}

/// Fills one projection's distances (`which`: index into the shapes' six projections) under
/// `cost`. The kept distances were reserved by the caller; the scratch space is reserved
/// here.
pub(super) fn build_table<D: Level>(
    f: &Frame<'_>,
    which: usize,
    cost: &TableCost,
    term: &Termination,
) -> Result<(Vec<D>, BuildCounts), Limit> {
    let sh = f.shapes;
    let sp = &sh.pats[which];
    let (i, j, n) = (sp.i, sp.j, sh.n);
    let np = sp.pairs.len();
    let cells = (f.ww * f.wh) as usize;
    let time = match cost {
        TableCost::Actions => None,
        TableCost::Time(w) => Some(w),
    };
    // Scratch: the clique flags, the interior flags and the move steps and weights now;
    // the bucket queues as they grow.
    let mut held = term.reserve((2 * cells * n + cells + sp.moves.len() * 10) as u64)?;
    let mut queued = 0usize;
    let mut counts = BuildCounts::default();
    // Valid states start FAR, invalid ones 0 (nothing relaxes them).
    let mut dist = vec![D::at(0); cells * np];
    for (cell, &mb) in f.free.iter().enumerate() {
        if let Some(limit) = term.exceeded(0, 0) {
            return Err(limit);
        }
        if mb == 0 {
            continue;
        }
        let row = &mut dist[cell * np..(cell + 1) * np];
        if f.full[cell] {
            row.fill(D::FAR);
            continue;
        }
        for (p, &(oi, oj)) in sp.pairs.iter().enumerate() {
            if mb >> oi & 1 == 0 || mb >> oj & 1 == 0 {
                continue;
            }
            if bits(sp.nonempty[p] & mb).any(|ok| sp.comp[p * n + ok as usize] & mb != 0) {
                row[p] = D::FAR;
            }
        }
    }
    let mut buckets: Vec<Vec<u32>> = vec![Vec::new(); 3];
    let mut seed = |cell: usize, p: usize, dist: &mut Vec<D>| {
        let s = cell * np + p;
        if dist[s] == D::FAR {
            dist[s] = D::at(0);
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
    // Per listed move, the step in `dist` from its source state to its target (for cells
    // far enough from the window's edge that no move leaves it), and its cost.
    let mut deltas = vec![0isize; sp.moves.len()];
    let mut weights = vec![1u16; sp.moves.len()];
    for p in 0..np {
        let range = sp.moves_start[p] as usize..sp.moves_start[p + 1] as usize;
        for (k, m) in sp.moves[range.clone()].iter().enumerate() {
            let step = i64::from(m.dy) * i64::from(f.ww) + i64::from(m.dx);
            deltas[range.start + k] = (step * np as i64 + i64::from(m.pid2) - p as i64) as isize;
            if let Some(w) = time {
                let d = (i32::from(m.dx), i32::from(m.dy));
                weights[range.start + k] = w.body(&f.pk, (i, j), sp.pairs[p], d);
            }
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
    let top: u32 = D::TOP.into();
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
        // Foot i (then j) anywhere that keeps the state valid, the other foot fixed: one
        // clique per (cell, other offset). Under action levels every member costs 2, so
        // the first member settled is the nearest and each clique is relaxed once; under
        // time each move has its own cost.
        for (flags, moved, fixed, om, of) in
            [(&mut clique_i, i, j, oi, oj), (&mut clique_j, j, i, oj, oi)]
        {
            if time.is_none() {
                if flags[cell * n + of as usize] {
                    continue;
                }
                flags[cell * n + of as usize] = true;
            }
            for o2 in bits(sh.cm(fixed, of, moved) & mb) {
                let q = if moved == i {
                    o2 as usize * n + of as usize
                } else {
                    of as usize * n + o2 as usize
                };
                let p2 = sp.pid[q];
                if p2 == NONE {
                    continue;
                }
                let w = time.map_or(2, |w| usize::from(w.foot(n, moved, o2, om)));
                relax(&mut dist, &mut buckets, cell * np + p2 as usize, g + w);
            }
        }
        let (m0, m1) = (sp.moves_start[p] as usize, sp.moves_start[p + 1] as usize);
        let (x, y) = ((cell % f.ww as usize) as i32, (cell / f.ww as usize) as i32);
        let inner = interior[cell];
        for ((m, &delta), &w) in sp.moves[m0..m1]
            .iter()
            .zip(&deltas[m0..m1])
            .zip(&weights[m0..m1])
        {
            let (dx, dy) = (i32::from(m.dx), i32::from(m.dy));
            // Near the window's edge: the same step, once the target cell is inside.
            if !inner && (((x + dx) as u32) >= f.ww as u32 || ((y + dy) as u32) >= f.wh as u32) {
                continue;
            }
            let s2 = (s as isize + delta) as usize;
            let nd = g + usize::from(w);
            if dist[s2] <= D::at(nd) {
                continue;
            }
            // With every offset free the world-independent edge holds as listed.
            if !full {
                counts.edge_tests += 1;
                if !sh.edge(sp, p, m.pid2 as usize, dx, dy, mb) {
                    continue;
                }
            }
            relax(&mut dist, &mut buckets, s2, nd);
        }
    }
    if let Some(level) = stopped_at {
        // Every state not settled has a distance above the last level settled.
        let floor = D::at(level);
        for v in dist.iter_mut() {
            if *v > floor {
                *v = floor;
            }
        }
        // States settled keep their exact values (all <= cap < floor).
    }
    Ok((dist, counts))
}

//! One projection's distances: a bucketed Dijkstra from the goal's projection over the
//! projected moves (foot moves cost 2, body moves 1, in doubled units).

use super::tables::{BuildCounts, Frame, Table};
use super::{bits, PatternGoal, FAR, NONE, TOP};
use crate::search::{Limit, Termination};

/// Fills one projection's table (`which`: index into the shapes' six projections). The
/// kept distances were reserved by the caller; the scratch space is reserved here.
pub(super) fn build_table(
    f: &Frame<'_>,
    which: usize,
    term: &Termination,
) -> Result<(Table, BuildCounts), Limit> {
    let sh = f.shapes;
    let sp = &sh.pats[which];
    let (i, j, n) = (sp.i, sp.j, sh.n);
    let np = sp.pairs.len();
    let cells = (f.ww * f.wh) as usize;
    // Scratch: the clique flags, the interior flags and the move steps now; the bucket
    // queues as they grow.
    let mut held = term.reserve((2 * cells * n + cells + sp.moves.len() * 8) as u64)?;
    let mut queued = 0usize;
    let mut counts = BuildCounts::default();
    // Valid states start FAR, invalid ones 0 (nothing relaxes them).
    let mut dist = vec![0u8; cells * np];
    for (cell, &mb) in f.free.iter().enumerate() {
        if let Some(limit) = term.exceeded(0, 0) {
            return Err(limit);
        }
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
            // A settled level is never pushed to again: free its queue (the levels' queues
            // together hold every push of the build, several times the kept table).
            buckets[g] = Vec::new();
            g += 1;
            continue;
        };
        let s = s as usize;
        if usize::from(dist[s]) != g {
            continue;
        }
        counts.settled += 1;
        if counts.settled.is_multiple_of(1024) {
            if let Some(limit) = term.exceeded(0, 0) {
                return Err(limit);
            }
            let now: usize = buckets.iter().map(Vec::capacity).sum();
            if now > queued {
                held.grow(((now - queued) * 4) as u64)?;
                queued = now;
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
        // Foot i (then j) anywhere that keeps the state valid, the other foot fixed: one
        // clique per (cell, other offset); the first member settled is the nearest, so each
        // clique is relaxed once.
        for (flags, moved, fixed, of) in [(&mut clique_i, i, j, oj), (&mut clique_j, j, i, oi)] {
            if flags[cell * n + of as usize] {
                continue;
            }
            flags[cell * n + of as usize] = true;
            for o2 in bits(sh.cm(fixed, of, moved) & mb) {
                let q = if moved == i {
                    o2 as usize * n + of as usize
                } else {
                    of as usize * n + o2 as usize
                };
                let p2 = sp.pid[q];
                let s2 = cell * np + p2 as usize;
                if p2 != NONE && dist[s2] > g2 {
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
    Ok((
        Table {
            i,
            j,
            pid: sp.pid.clone(),
            npairs: np,
            dist,
        },
        counts,
    ))
}

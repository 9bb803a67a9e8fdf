//! Filling one pattern table: the validity of every projected state of the window, then a
//! Dijkstra with bucketed costs 1 and 2 from the goal states, within the solve's budget.

use super::tables::{Frame, Pattern};
use super::{bits, PatternGoal, FAR, NONE};
use crate::search::{Limit, Reservation, Termination};
use std::sync::atomic::Ordering;

const LIMITS: [Limit; 4] = [
    Limit::Expansions,
    Limit::Seconds,
    Limit::Memory,
    Limit::Cancelled,
];

/// Fails the whole build (and tells the other builds) with `limit`.
fn fail<T>(f: &Frame<'_>, limit: Limit) -> Result<T, Limit> {
    let code = LIMITS
        .iter()
        .position(|&l| l == limit)
        .map_or(0, |i| i as u8 + 1);
    let _ = f
        .failed
        .compare_exchange(0, code, Ordering::Relaxed, Ordering::Relaxed);
    Err(limit)
}

/// `term`'s verdict, or the limit that stopped another build of the same call.
fn stopped(f: &Frame<'_>, term: &Termination) -> Option<Limit> {
    match f.failed.load(Ordering::Relaxed) {
        0 => term.exceeded(0, 0),
        code => LIMITS.get(usize::from(code) - 1).copied(),
    }
}

/// One bit per (window cell, offset): whether that foot-move clique was relaxed.
struct Flags(Vec<u64>);

impl Flags {
    fn new(len: usize) -> Self {
        Self(vec![0; len.div_ceil(64)])
    }
    /// Sets bit `k`; whether it was clear.
    fn set(&mut self, k: usize) -> bool {
        let (w, b) = (k / 64, 1u64 << (k % 64));
        let clear = self.0[w] & b == 0;
        self.0[w] |= b;
        clear
    }
}

/// The Dijkstra's queue for costs 1 and 2: buckets `g`, `g + 1`, `g + 2` in a ring, their
/// growth reserved in the memory ledger before it happens.
struct Ring {
    buckets: [Vec<u32>; 3],
    held: Reservation,
}

impl Ring {
    fn push(&mut self, g: usize, s: usize) -> Result<(), Limit> {
        let b = &mut self.buckets[g % 3];
        if b.len() == b.capacity() {
            let more = b.capacity().max(1024);
            self.held.grow(more as u64 * 4)?;
            b.reserve_exact(more);
        }
        b.push(s as u32);
        Ok(())
    }
}

/// Distances of pattern `which`: validity of every projected state of the window, then a
/// Dijkstra (bucketed, costs 1 and 2) from the goal states. The distances themselves were
/// reserved by the caller; the clique flags and the queue are reserved here.
pub(super) fn build_pattern(
    f: &Frame<'_>,
    which: usize,
    term: &Termination,
) -> Result<(Pattern, u64), Limit> {
    let sh = f.shapes;
    let sp = &sh.pats[which];
    let (i, j, n) = (sp.i, sp.j, sh.n);
    let np = sp.pairs.len();
    let cells = (f.ww * f.wh) as usize;
    let flag_bytes = 2 * (cells * n).div_ceil(64) as u64 * 8;
    let mut ring = match term.reserve(flag_bytes) {
        Ok(held) => Ring {
            buckets: Default::default(),
            held,
        },
        Err(limit) => return fail(f, limit),
    };
    // Valid states start FAR (unreached), invalid ones 0 (so nothing relaxes them).
    let mut dist = vec![0u16; cells * np];
    for (cell, &mb) in f.free.iter().enumerate() {
        if let Some(limit) = stopped(f, term) {
            return fail(f, limit);
        }
        if mb == 0 {
            continue;
        }
        for (p, &(oi, oj)) in sp.pairs.iter().enumerate() {
            if mb >> oi & 1 == 0 || mb >> oj & 1 == 0 {
                continue;
            }
            if bits(sp.nonempty[p] & mb).any(|ok| sp.comp[p * n + ok as usize] & mb != 0) {
                dist[cell * np + p] = FAR;
            }
        }
    }
    let mut goals = Vec::new();
    match f.goal {
        PatternGoal::Config(g) => {
            let (dxi, dyi) = (g.feet[i].x - g.body.x, g.feet[i].y - g.body.y);
            let (dxj, dyj) = (g.feet[j].x - g.body.x, g.feet[j].y - g.body.y);
            if let Some(cell) = f.local(g.body) {
                if f.pk.in_square(dxi, dyi) && f.pk.in_square(dxj, dyj) {
                    let q = f.pk.offset_index(dxi, dyi) as usize * n
                        + f.pk.offset_index(dxj, dyj) as usize;
                    if sp.pid[q] != NONE {
                        goals.push(cell * np + sp.pid[q] as usize);
                    }
                }
            }
        }
        PatternGoal::Body(b) => {
            if let Some(cell) = f.local(b) {
                goals.extend((0..np).map(|p| cell * np + p));
            }
        }
    }
    for s in goals {
        if dist[s] == FAR {
            dist[s] = 0;
            if let Err(limit) = ring.push(0, s) {
                return fail(f, limit);
            }
        }
    }
    let mut clique_i = Flags::new(cells * n);
    let mut clique_j = Flags::new(cells * n);
    let mut settled = 0u64;
    let mut g = 0usize;
    loop {
        let Some(s) = ring.buckets[g % 3].pop() else {
            if ring.buckets.iter().all(Vec::is_empty) {
                break;
            }
            g += 1;
            continue;
        };
        let s = s as usize;
        // Distances saturate at FAR - 1 (never reached on grids within the limits; a
        // saturated distance only weakens the bound).
        if usize::from(dist[s]) != g.min(usize::from(FAR - 1)) {
            continue;
        }
        settled += 1;
        if settled.is_multiple_of(1024) {
            if let Some(limit) = stopped(f, term) {
                return fail(f, limit);
            }
        }
        let (cell, p) = (s / np, s % np);
        let (oi, oj) = sp.pairs[p];
        let mb = f.free[cell];
        let g1 = (g + 1).min(usize::from(FAR - 1)) as u16;
        let g2 = (g + 2).min(usize::from(FAR - 1)) as u16;
        // Foot i anywhere that keeps the state valid (foot j fixed): one clique per (b, oj);
        // the first member settled is the nearest, so each clique is relaxed once.
        let mut relax = |s2: usize, d: u16, dist: &mut Vec<u16>| -> Result<(), Limit> {
            if dist[s2] > d {
                dist[s2] = d;
                ring.push(usize::from(d), s2)?;
            }
            Ok(())
        };
        let mut step = || -> Result<(), Limit> {
            if clique_i.set(cell * n + oj as usize) {
                for oi2 in bits(sh.cm(j, oj, i) & mb) {
                    let p2 = sp.pid[oi2 as usize * n + oj as usize];
                    if p2 != NONE {
                        relax(cell * np + p2 as usize, g2, &mut dist)?;
                    }
                }
            }
            if clique_j.set(cell * n + oi as usize) {
                for oj2 in bits(sh.cm(i, oi, j) & mb) {
                    let p2 = sp.pid[oi as usize * n + oj2 as usize];
                    if p2 != NONE {
                        relax(cell * np + p2 as usize, g2, &mut dist)?;
                    }
                }
            }
            // The body, feet fixed, when one completion is legal at both ends.
            let b = f.cell(cell);
            for m in &sp.moves[sp.moves_start[p]..sp.moves_start[p + 1]] {
                let (dx, dy) = (i32::from(m.dx), i32::from(m.dy));
                let Some(cell2) = f.local(b.offset(dx, dy)) else {
                    continue;
                };
                let s2 = cell2 * np + m.pid2 as usize;
                if dist[s2] <= g1 {
                    continue;
                }
                if sh.edge(sp, p, m.pid2 as usize, dx, dy, mb) {
                    relax(s2, g1, &mut dist)?;
                }
            }
            Ok(())
        };
        if let Err(limit) = step() {
            return fail(f, limit);
        }
    }
    Ok((
        Pattern {
            i,
            j,
            pid: sp.pid.clone(),
            npairs: np,
            dist,
        },
        settled,
    ))
}

//! Boom tensions that maximise the probability that every grasp holds.
//!
//! Grasp `i` holds tension `t_i` with probability `Phi((mu_i - t_i) / sigma_i)` (its
//! pull-out strength is normal, [`GraspStrength`]). Taking the grasps as independent, the
//! tensions that make every grasp most likely to hold solve
//!
//! ```text
//! maximise   f(t) = sum ln Phi((mu_i - t_i) / sigma_i)
//! subject to sum t_i u_i = -load,   lo <= t_i <= hi,   sum t_i >= total
//! ```
//!
//! the feasible set of [`super::tension::hold`] with a strictly concave objective (`ln Phi`
//! is strictly concave), so the optimum is unique. With at most four booms and two balance
//! rows the tensions are `t = t0 + N z` over a null space of dimension `d <= 2` (`N`
//! orthonormal), and the problem is a concave maximisation over a polygon (or a segment).
//!
//! It is solved by a primal active-set Newton method: start at the least-effort tensions
//! of [`super::tension::hold`] (feasible, and the classification of an infeasible
//! problem), take Newton steps in the face of the constraints held active, stop at a
//! blocking constraint and add it, drop a constraint whose multiplier has the wrong sign
//! at a face's optimum. At most [`MAX_NEWTON_STEPS`] steps (at most 19 on the 400 random stances of
//! the tests): a bound, not a
//! tolerance loop that may run long. Every operation is an IEEE-754 basic one (the
//! normal functions of [`super::normal`]), so the tensions are the same bits everywhere.
//! A vanishing regulariser (`1e-15 sum (t_i / hi)^2`) keeps the Hessian definite where
//! every hold probability is 1 to machine precision; it moves the optimum by far less than
//! the files' rounding.

// The solver works on small fixed arrays indexed by boom and axis together; index loops
// read as the formulas do.
#![allow(clippy::needless_range_loop)]

use super::normal::{ln_phi_cdf, ln_phi_cdf_and_mills, phi_cdf};
use super::tension::{hold, TensionBounds, TensionLimit};
use crate::model::physical::GraspStrength;

/// The most Newton steps one solve takes.
pub const MAX_NEWTON_STEPS: usize = 40;

/// Weight of the regulariser (relative to `(t / hi)^2`).
const REG: f64 = 1e-15;

/// The probability that a grasp of strength `g` holds tension `t`: `Phi((mean - t) / sd)`.
pub fn hold_probability(g: GraspStrength, t: f64) -> f64 {
    phi_cdf((g.mean - t) / g.sd)
}

/// `ln` of [`hold_probability`], accurate when the probability is tiny.
pub fn ln_hold_probability(g: GraspStrength, t: f64) -> f64 {
    ln_phi_cdf((g.mean - t) / g.sd)
}

/// Tensions and how likely every grasp is to hold them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LikelyHold {
    /// One tension per direction, in order (unused entries are 0).
    pub tensions: [f64; 4],
    /// `sum ln Phi((mu_i - t_i) / sigma_i)` over the gripping booms: the logarithm of the
    /// probability that all of them hold (independent grasps).
    pub ln_success: f64,
    /// Newton steps taken.
    pub steps: usize,
}

impl LikelyHold {
    /// The probability that every gripping boom's grasp holds.
    pub fn success(&self) -> f64 {
        super::normal::exp(self.ln_success)
    }
}

/// The tensions of the gripping booms along `dirs` (unit vectors, at most four) that
/// balance `load` within `bounds` and maximise the probability that every grasp holds,
/// `grasps[i]` being the strength of boom `i`'s grasp; otherwise the limit that leaves no
/// tensions (the same answer as [`hold`]: the feasible sets are the same).
pub fn most_likely_hold(
    dirs: &[[f64; 2]],
    load: [f64; 2],
    bounds: TensionBounds,
    grasps: &[GraspStrength],
) -> Result<LikelyHold, TensionLimit> {
    let k = dirs.len();
    assert!(
        k <= 4 && grasps.len() >= k,
        "a strength per boom, at most four"
    );
    let t0 = hold(dirs, load, bounds)?;
    Ok(Solver::new(dirs, bounds, &grasps[..k]).run(t0))
}

/// [`most_likely_hold`], answered from the last answers of this thread when it was asked
/// the same problem (the same bits) before ([`memo`]).
pub(crate) fn most_likely_hold_memo(
    dirs: &[[f64; 2]],
    load: [f64; 2],
    bounds: TensionBounds,
    grasps: &[GraspStrength],
) -> Result<LikelyHold, TensionLimit> {
    let key = MemoKey::new(dirs, load, bounds, &grasps[..dirs.len().min(grasps.len())]);
    if let Some(r) = memo::get(&key) {
        return r;
    }
    let r = most_likely_hold(dirs, load, bounds, grasps);
    memo::put(key, r);
    r
}

/// The exact bits of one [`most_likely_hold`] problem: the boom count, then the directions,
/// the load, the bounds and the strengths.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct MemoKey([u64; 22]);

impl MemoKey {
    fn new(dirs: &[[f64; 2]], load: [f64; 2], b: TensionBounds, g: &[GraspStrength]) -> Self {
        let mut w = [0u64; 22];
        w[0] = dirs.len() as u64;
        let bounds = [b.lo, b.hi, b.total];
        let words = dirs
            .iter()
            .flatten()
            .chain(&load)
            .chain(&bounds)
            .copied()
            .chain(g.iter().flat_map(|s| [s.mean, s.sd]));
        for (slot, v) in w[1..].iter_mut().zip(words) {
            *slot = v.to_bits();
        }
        Self(w)
    }

    fn slot(&self) -> usize {
        let h = self.0.iter().fold(0u64, |h, &v| {
            (h.rotate_left(5) ^ v).wrapping_mul(0x517c_c1b7_2722_0a95)
        });
        (h >> (64 - memo::BITS)) as usize
    }
}

/// The last answers by problem, so that a problem asked again is not solved again. The
/// solver is a pure function of its inputs' bits, so an answer from here is the one it
/// would compute: a trajectory asks the same problem at every sample of a foot move (the
/// body still, the same booms gripping), at the nodes its intervals share with the same
/// acceleration, and once more for each action of a shape seen before (success is costed in
/// the body's frame). Direct-mapped, per thread.
mod memo {
    use super::{LikelyHold, MemoKey, TensionLimit};
    use std::cell::RefCell;

    /// `2^BITS` slots (each about 250 bytes).
    pub(super) const BITS: u32 = 9;

    type Entry = Option<(MemoKey, Result<LikelyHold, TensionLimit>)>;

    thread_local! {
        static SLOTS: RefCell<Vec<Entry>> = RefCell::new(vec![None; 1 << BITS]);
    }

    pub(super) fn get(key: &MemoKey) -> Option<Result<LikelyHold, TensionLimit>> {
        SLOTS.with(|s| match &s.borrow()[key.slot()] {
            Some((k, r)) if k == key => Some(*r),
            _ => None,
        })
    }

    pub(super) fn put(key: MemoKey, r: Result<LikelyHold, TensionLimit>) {
        SLOTS.with(|s| s.borrow_mut()[key.slot()] = Some((key, r)));
    }
}

/// A point the solver evaluated: tensions, objective, and per boom `ln Phi` and `phi / Phi`.
#[derive(Clone, Copy, Debug)]
struct Point {
    t: [f64; 4],
    f: f64,
    ln_phi: [f64; 4],
    mills: [f64; 4],
}

/// One constraint `a . z <= b` on the null-space coordinates.
#[derive(Clone, Copy, Debug)]
struct Row {
    a: [f64; 2],
    b: f64,
}

struct Solver<'a> {
    k: usize,
    d: usize,
    /// Null-space basis: column `j` is `n[.][j]`.
    n: [[f64; 2]; 4],
    rows: [Row; 9],
    nrows: usize,
    grasps: &'a [GraspStrength],
    bounds: TensionBounds,
    inv_hi2: f64,
}

impl<'a> Solver<'a> {
    fn new(dirs: &[[f64; 2]], bounds: TensionBounds, grasps: &'a [GraspStrength]) -> Self {
        let k = dirs.len();
        // Orthonormal basis of the row space of A (2 x k), then of its complement, by
        // Gram-Schmidt over the rows and the unit vectors in order.
        let mut basis: Vec<[f64; 4]> = Vec::with_capacity(4);
        let mut null: Vec<[f64; 4]> = Vec::with_capacity(2);
        let dot = |a: &[f64; 4], b: &[f64; 4]| (0..k).map(|i| a[i] * b[i]).sum::<f64>();
        let push = |mut v: [f64; 4], basis: &mut Vec<[f64; 4]>| -> Option<[f64; 4]> {
            let n0 = dot(&v, &v).sqrt();
            for _ in 0..2 {
                for b in basis.iter() {
                    let c = dot(&v, b);
                    for i in 0..k {
                        v[i] -= c * b[i];
                    }
                }
            }
            let n = dot(&v, &v).sqrt();
            if n0 > 0.0 && n > 1e-9 * n0.max(1.0) {
                for x in v.iter_mut().take(k) {
                    *x /= n;
                }
                basis.push(v);
                Some(v)
            } else {
                None
            }
        };
        for c in 0..2 {
            let mut v = [0.0; 4];
            for i in 0..k {
                v[i] = dirs[i][c];
            }
            push(v, &mut basis);
        }
        for j in 0..k {
            let mut e = [0.0; 4];
            e[j] = 1.0;
            if let Some(v) = push(e, &mut basis) {
                null.push(v);
            }
        }
        let d = null.len().min(2);
        let mut n = [[0.0; 2]; 4];
        for (j, v) in null.iter().take(d).enumerate() {
            for i in 0..k {
                n[i][j] = v[i];
            }
        }
        Self {
            k,
            d,
            n,
            rows: [Row {
                a: [0.0; 2],
                b: 0.0,
            }; 9],
            nrows: 0,
            grasps,
            bounds,
            inv_hi2: 1.0 / (bounds.hi * bounds.hi),
        }
    }

    fn tensions(&self, t0: &[f64; 4], z: [f64; 2]) -> [f64; 4] {
        let mut t = [0.0; 4];
        for i in 0..self.k {
            t[i] = t0[i] + self.n[i][0] * z[0] + self.n[i][1] * z[1];
        }
        t
    }

    /// The objective at `t`, with what [`derivatives`](Self::derivatives) and the final
    /// `ln_success` need there (each boom's `ln Phi` and `phi / Phi`, computed together).
    fn value(&self, t: &[f64; 4]) -> Point {
        let mut p = Point {
            t: *t,
            f: 0.0,
            ln_phi: [0.0; 4],
            mills: [0.0; 4],
        };
        for i in 0..self.k {
            let g = self.grasps[i];
            (p.ln_phi[i], p.mills[i]) = ln_phi_cdf_and_mills((g.mean - t[i]) / g.sd);
        }
        p.f = (0..self.k)
            .map(|i| p.ln_phi[i] - REG * t[i] * t[i] * self.inv_hi2)
            .sum();
        p
    }

    /// Gradient and Hessian in `z` at the point `p` ([`value`](Self::value)).
    fn derivatives(&self, p: &Point) -> ([f64; 2], [[f64; 2]; 2]) {
        let (mut g, mut h) = ([0.0; 2], [[0.0; 2]; 2]);
        let t = &p.t;
        for i in 0..self.k {
            let s = self.grasps[i];
            let x = (s.mean - t[i]) / s.sd;
            let m = p.mills[i];
            // d/dt ln Phi((mu - t)/s) = -m / s; d2/dt2 = -m (x + m) / s^2.
            let gi = -m / s.sd - 2.0 * REG * t[i] * self.inv_hi2;
            let hi = -m * (x + m) / (s.sd * s.sd) - 2.0 * REG * self.inv_hi2;
            for a in 0..2 {
                g[a] += gi * self.n[i][a];
                for b in 0..2 {
                    h[a][b] += hi * self.n[i][a] * self.n[i][b];
                }
            }
        }
        (g, h)
    }

    fn run(mut self, t0: [f64; 4]) -> LikelyHold {
        let k = self.k;
        // The final `ln_success`, reusing the last point's `ln Phi` where the clamp below
        // left a tension's bits alone (the same value either way).
        let finish = |s: &Self, t: [f64; 4], at: Option<&Point>, steps: usize| {
            let ln_success = (0..k)
                .map(|i| match at {
                    Some(p) if p.t[i].to_bits() == t[i].to_bits() => p.ln_phi[i],
                    _ => ln_hold_probability(s.grasps[i], t[i]),
                })
                .sum();
            LikelyHold {
                tensions: t,
                ln_success,
                steps,
            }
        };
        if self.d == 0 {
            return finish(&self, t0, None, 0);
        }
        let b = self.bounds;
        let scale = b.hi.max(1.0);
        // Constraints on z, as slacks at z = 0 (t0 is feasible up to the solver's
        // tolerance: slacks are clamped at 0).
        let add = |a: [f64; 2], slack: f64, rows: &mut [Row; 9], nrows: &mut usize| {
            if a[0].abs() + a[1].abs() > 1e-12 {
                rows[*nrows] = Row {
                    a,
                    b: slack.max(0.0),
                };
                *nrows += 1;
            }
        };
        let (mut rows, mut nrows) = (self.rows, 0);
        let mut sum = [0.0; 2];
        for i in 0..k {
            let ni = self.n[i];
            add([-ni[0], -ni[1]], t0[i] - b.lo, &mut rows, &mut nrows);
            add(ni, b.hi - t0[i], &mut rows, &mut nrows);
            sum[0] += ni[0];
            sum[1] += ni[1];
        }
        let total: f64 = t0[..k].iter().sum();
        add([-sum[0], -sum[1]], total - b.total, &mut rows, &mut nrows);
        self.rows = rows;
        self.nrows = nrows;

        let tol = 1e-12 * scale;
        let slack = |s: &Self, r: usize, z: [f64; 2]| {
            let row = s.rows[r];
            row.b - row.a[0] * z[0] - row.a[1] * z[1]
        };
        // The working set: active constraints, independent, at most d.
        let mut work: Vec<usize> = Vec::with_capacity(2);
        let independent = |s: &Self, work: &[usize], r: usize| {
            let a = s.rows[r].a;
            match (s.d, work) {
                (_, []) => true,
                (1, _) => false,
                (_, [w]) => {
                    let c = s.rows[*w].a;
                    let cross = a[0] * c[1] - a[1] * c[0];
                    let norms =
                        (a[0] * a[0] + a[1] * a[1]).sqrt() * (c[0] * c[0] + c[1] * c[1]).sqrt();
                    cross.abs() > 1e-9 * norms
                }
                _ => false,
            }
        };
        let mut z = [0.0f64; 2];
        for r in 0..self.nrows {
            if slack(&self, r, z) <= tol && independent(&self, &work, r) {
                work.push(r);
            }
        }
        let mut cur = self.value(&self.tensions(&t0, z));
        let mut steps = 0;
        // The last step gained no more than the objective's rounding (below).
        let mut stalled = false;
        while steps < MAX_NEWTON_STEPS {
            steps += 1;
            let f = cur.f;
            let (g, h) = self.derivatives(&cur);
            // Newton direction within the face of the working set.
            let p: [f64; 2] = match (self.d, work.len()) {
                (1, 0) => [-g[0] / h[0][0], 0.0],
                (2, 0) => {
                    let det = h[0][0] * h[1][1] - h[0][1] * h[1][0];
                    [
                        -(h[1][1] * g[0] - h[0][1] * g[1]) / det,
                        -(-h[1][0] * g[0] + h[0][0] * g[1]) / det,
                    ]
                }
                (2, 1) => {
                    let a = self.rows[work[0]].a;
                    let e = [-a[1], a[0]];
                    let ehe = e[0] * (h[0][0] * e[0] + h[0][1] * e[1])
                        + e[1] * (h[1][0] * e[0] + h[1][1] * e[1]);
                    let c = -(g[0] * e[0] + g[1] * e[1]) / ehe;
                    [c * e[0], c * e[1]]
                }
                _ => [0.0, 0.0],
            };
            let plen = p[0].abs() + p[1].abs();
            // The Newton decrement g.p bounds what the face has left to gain: below the
            // objective's rounding the face is solved, however flat it is.
            let slope = g[0] * p[0] + g[1] * p[1];
            if std::mem::take(&mut stalled) || !(plen > 1e-10 * scale && slope > 1e-15 * f.abs()) {
                // The optimum of this face: check the multipliers, g = sum lambda_j a_j.
                let drop = match work.len() {
                    0 => None,
                    1 => {
                        let a = self.rows[work[0]].a;
                        let lambda = (g[0] * a[0] + g[1] * a[1]) / (a[0] * a[0] + a[1] * a[1]);
                        (lambda < 0.0).then_some(0)
                    }
                    _ => {
                        let (a, c) = (self.rows[work[0]].a, self.rows[work[1]].a);
                        let det = a[0] * c[1] - a[1] * c[0];
                        let l0 = (g[0] * c[1] - g[1] * c[0]) / det;
                        let l1 = (a[0] * g[1] - a[1] * g[0]) / det;
                        if l0 < 0.0 || l1 < 0.0 {
                            Some(if l0 <= l1 { 0 } else { 1 })
                        } else {
                            None
                        }
                    }
                };
                match drop {
                    Some(j) => {
                        work.remove(j);
                        continue;
                    }
                    None => break,
                }
            }
            // The longest step along p that stays feasible, at most the Newton step.
            let (mut alpha, mut block) = (1.0f64, None);
            for r in 0..self.nrows {
                if work.contains(&r) {
                    continue;
                }
                let a = self.rows[r].a;
                let ap = a[0] * p[0] + a[1] * p[1];
                if ap > 0.0 {
                    let s = slack(&self, r, z).max(0.0) / ap;
                    if s < alpha {
                        alpha = s;
                        block = Some(r);
                    }
                }
            }
            // Backtrack until the objective rises (it is concave along p), up to rounding.
            let mut tries = 0;
            let (znew, next) = loop {
                let zn = [z[0] + alpha * p[0], z[1] + alpha * p[1]];
                let pt = self.value(&self.tensions(&t0, zn));
                if pt.f >= f + 1e-4 * alpha * slope - 1e-15 * f.abs() || tries == 30 {
                    break (zn, pt);
                }
                alpha *= 0.5;
                block = None;
                tries += 1;
            };
            if next.f < f - 1e-15 * f.abs() {
                // No progress is possible (rounding): stop at the best point.
                break;
            }
            if tries > 0 && next.f <= f + 1e-15 * f.abs() {
                // The Newton step failed and the backtracked one gains only rounding: the
                // face is solved as far as the objective can tell (its decrement is just
                // above the test above, where every grasp is nearly sure). Without this the
                // solver crept on by rounding-sized steps, 30 evaluations each, to its step
                // limit.
                stalled = true;
                continue;
            }
            z = znew;
            cur = next;
            if let Some(r) = block {
                if independent(&self, &work, r) {
                    work.push(r);
                }
            }
        }
        // Clamp rounding excursions (at most the solver's tolerance) into the bounds.
        let mut t = cur.t;
        for v in t.iter_mut().take(k) {
            *v = v.clamp(b.lo, b.hi);
        }
        finish(&self, t, Some(&cur), steps)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const H: f64 = std::f64::consts::FRAC_1_SQRT_2;

    fn bounds(lo: f64, hi: f64, total: f64) -> TensionBounds {
        TensionBounds { lo, hi, total }
    }

    fn balance_error(dirs: &[[f64; 2]], load: [f64; 2], t: &[f64; 4]) -> f64 {
        let mut net = load;
        for (i, d) in dirs.iter().enumerate() {
            net[0] += t[i] * d[0];
            net[1] += t[i] * d[1];
        }
        net[0].abs() + net[1].abs()
    }

    #[test]
    fn symmetric_stance_shares_the_load_evenly() {
        let dirs = [[-H, H], [H, H], [-H, -H], [H, -H]];
        let g = [GraspStrength::default_for(30.0); 4];
        let r = most_likely_hold(&dirs, [0.0, -20.0], bounds(0.4, 30.0, 0.4), &g).unwrap();
        let t = r.tensions;
        assert!(balance_error(&dirs, [0.0, -20.0], &t) < 1e-9, "{t:?}");
        // The lower booms sit at the minimum, the upper ones carry 10 sqrt 2 + 0.4 each.
        assert!(
            (t[0] - t[1]).abs() < 1e-9 && (t[2] - 0.4).abs() < 1e-9,
            "{t:?}"
        );
        let want: f64 = t.iter().map(|&v| hold_probability(g[0], v)).product();
        assert!((r.success() - want).abs() < 1e-12);
    }

    #[test]
    fn weak_grasp_is_spared() {
        // Three booms up (60, 90, 120 degrees) and one down, the middle grasp weak: the
        // optimum moves load off it onto its neighbours, unlike least effort.
        let c = 3f64.sqrt() / 2.0;
        let dirs = [[0.5, c], [0.0, 1.0], [-0.5, c], [0.0, -1.0]];
        let mut g = [GraspStrength::default_for(30.0); 4];
        g[1] = GraspStrength {
            mean: 15.0,
            sd: 2.0,
        };
        let load = [0.0, -20.0];
        let b = bounds(0.4, 30.0, 0.4);
        let r = most_likely_hold(&dirs, load, b, &g).unwrap();
        let ls = hold(&dirs, load, b).unwrap();
        assert!(balance_error(&dirs, load, &r.tensions) < 1e-9);
        assert!(r.tensions[1] < ls[1] - 1.0, "{:?} vs {ls:?}", r.tensions);
        let p_ls: f64 = (0..4).map(|i| ln_hold_probability(g[i], ls[i])).sum();
        assert!(r.ln_success > p_ls);
    }

    #[test]
    fn a_flat_optimum_stops_at_the_objectives_rounding() {
        // A stance of rand-1800's first plan under `mass: 10.4, gravity: (0.0, -1.0)`: every
        // grasp nearly sure, the Newton decrement just above the stopping test. It used to
        // creep by rounding-sized steps to the step limit (1,100 evaluations); now 11.
        let dirs = [
            [0.7968098990428659, 0.6042300760366848],
            [0.2769086072363197, -0.9608962603936189],
            [-0.35398279773728303, 0.9352519333880502],
            [-0.9268523345410751, -0.3754260912027279],
        ];
        let load = [1.040000000000001, -10.4];
        let g = [GraspStrength::default_for(30.0); 4];
        let r = most_likely_hold(&dirs, load, bounds(0.4, 30.0, 0.4), &g).unwrap();
        assert!(r.steps <= 12, "{r:?}");
        assert!(balance_error(&dirs, load, &r.tensions) < 1e-9);
        // What the 40 steps reached, to a few roundings of the objective (1.4e-15 relative).
        let before = -2.470255260477347e-4;
        assert!(
            (r.ln_success - before).abs() <= 4e-15 * before.abs(),
            "{r:?}"
        );
    }

    #[test]
    fn infeasible_is_classified_as_hold_does() {
        let dirs = [[-H, H], [H, H], [-H, -H], [H, -H]];
        let g = [GraspStrength::default_for(30.0); 4];
        assert_eq!(
            most_likely_hold(&dirs, [0.0, -100.0], bounds(1.0, 30.0, 1.0), &g),
            Err(TensionLimit::Max)
        );
    }

    /// The best objective on a coarse-to-fine grid over the first `k - 2` tensions (the
    /// others follow from the balance): an independent reference.
    fn brute_force(
        dirs: &[[f64; 2]],
        load: [f64; 2],
        b: TensionBounds,
        g: &[GraspStrength],
    ) -> Option<(f64, [f64; 4])> {
        let k = dirs.len();
        let free = k - 2;
        let (a, c) = (dirs[k - 2], dirs[k - 1]);
        let det = a[0] * c[1] - a[1] * c[0];
        let eval = |x: [f64; 2]| -> Option<(f64, [f64; 4])> {
            let mut t = [0.0; 4];
            let (mut rx, mut ry) = (-load[0], -load[1]);
            for j in 0..free {
                t[j] = x[j];
                rx -= x[j] * dirs[j][0];
                ry -= x[j] * dirs[j][1];
            }
            t[k - 2] = (rx * c[1] - ry * c[0]) / det;
            t[k - 1] = (a[0] * ry - a[1] * rx) / det;
            let ok = t[..k].iter().all(|&v| v >= b.lo && v <= b.hi)
                && t[..k].iter().sum::<f64>() >= b.total;
            ok.then(|| {
                let f = (0..k).map(|i| ln_hold_probability(g[i], t[i])).sum();
                (f, t)
            })
        };
        let mut best: Option<(f64, [f64; 4])> = None;
        let (mut lo, mut hi) = ([b.lo; 2], [b.hi; 2]);
        for _round in 0..12 {
            let n = 60;
            let step = [(hi[0] - lo[0]) / n as f64, (hi[1] - lo[1]) / n as f64];
            let mut round_best = best;
            for i in 0..=n {
                for j in 0..=(if free == 2 { n } else { 0 }) {
                    let x = [lo[0] + step[0] * i as f64, lo[1] + step[1] * j as f64];
                    if let Some(r) = eval(x) {
                        if round_best.is_none_or(|q| r.0 > q.0) {
                            round_best = Some(r);
                        }
                    }
                }
            }
            best = round_best;
            let (_, t) = best?;
            for j in 0..free {
                lo[j] = (t[j] - 3.0 * step[j]).max(b.lo);
                hi[j] = (t[j] + 3.0 * step[j]).min(b.hi);
            }
        }
        best
    }

    #[test]
    fn matches_a_brute_force_grid_on_random_stances() {
        let mut seed: u64 = 2024;
        let mut next = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((seed >> 11) as f64) / ((1u64 << 53) as f64)
        };
        let (mut compared, mut close, mut worst_gap, mut worst_t, mut most_steps) =
            (0, 0, 0.0f64, 0.0f64, 0);
        for case in 0..400 {
            let k = if case % 3 == 0 { 3 } else { 4 };
            let dirs: Vec<[f64; 2]> = (0..k)
                .map(|_| {
                    let (s, c) = crate::motion::angle::sin_cos(next() * std::f64::consts::TAU);
                    [c, s]
                })
                .collect();
            let load = [next() * 30.0 - 15.0, -next() * 30.0];
            let b = bounds(next() * 0.5, 30.0, 0.4);
            let g: Vec<GraspStrength> = (0..k)
                .map(|_| GraspStrength {
                    mean: 10.0 + next() * 30.0,
                    sd: 1.0 + next() * 8.0,
                })
                .collect();
            let Ok(r) = most_likely_hold(&dirs, load, b, &g) else {
                assert!(brute_force(&dirs, load, b, &g).is_none());
                continue;
            };
            most_steps = most_steps.max(r.steps);
            assert!(balance_error(&dirs, load, &r.tensions) < 1e-8, "{dirs:?}");
            let Some((f, t)) = brute_force(&dirs, load, b, &g) else {
                continue;
            };
            compared += 1;
            // Never worse than the grid, and the grid comes close.
            assert!(
                r.ln_success >= f - 1e-9 * f.abs().max(1e-3),
                "{dirs:?} {load:?} {g:?}: {} vs grid {f}",
                r.ln_success
            );
            worst_gap = worst_gap.max(r.ln_success - f);
            // Where the grid comes within 1e-9 of the objective: how far its tensions are
            // (only a measure: where every grasp is nearly sure, the objective is so flat
            // that tensions several newtons apart tie to 1e-15).
            if r.ln_success - f < 1e-9 * f.abs().max(1e-3) {
                close += 1;
                for i in 0..k {
                    worst_t = worst_t.max((r.tensions[i] - t[i]).abs());
                }
            }
        }
        assert!(compared > 150, "{compared}");
        assert!(close > 100, "{close}");
        assert!(most_steps < MAX_NEWTON_STEPS, "{most_steps} steps");
        eprintln!(
            "{compared} compared ({close} close), the grid short by up to {worst_gap:e}, \
             tensions within {worst_t:e} N, {most_steps} steps at most"
        );
    }
}

//! Boom tensions that hold the body: a small quadratic programme solved exactly.
//!
//! With `k` booms gripping (3 or 4) along unit directions `u_i` (body corner to foot), the
//! tensions `t` must balance the external load `f`, stay inside their limits and carry at
//! least the preload in total:
//!
//! ```text
//! minimise   sum t_i^2
//! subject to sum t_i u_i = -f,   lo <= t_i <= hi,   sum t_i >= m
//! ```
//!
//! The least-squares objective picks the least actuator effort, and it is strictly convex,
//! so the optimum is unique. With at most four variables the problem is small enough to
//! solve by enumerating active sets: every boom at its lower bound, at its upper bound or
//! free, and the preload row active or not (3^4 x 2 = 162 cases). For each case the
//! minimum-norm solution of the active equalities is computed directly (a Gram matrix of at
//! most 3 x 3, independent rows chosen greedily). The optimum lies in the relative interior
//! of one face, where it is that face's minimum-norm point, so the feasible candidate of
//! least objective is the optimum; the enumeration stops early at a candidate whose
//! multipliers satisfy the Karush-Kuhn-Tucker conditions, which (the problem being convex)
//! is that optimum. No iteration to converge, no starting point, the same bits on every
//! machine; nalgebra holds the small matrices.

use nalgebra::{Matrix3, Vector3};

/// Which limit leaves no tensions.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum TensionLimit {
    /// Not even unbounded pulling tensions hold the load with the preload: the booms'
    /// directions cannot balance it.
    Equilibrium,
    /// The booms can hold the body only with a boom below its minimum tension.
    Min,
    /// Keeping every boom above its minimum tension needs a boom above its maximum.
    Max,
}

impl TensionLimit {
    /// The name used in files and messages.
    pub fn name(self) -> &'static str {
        match self {
            TensionLimit::Equilibrium => "equilibrium",
            TensionLimit::Min => "tension_min",
            TensionLimit::Max => "tension_max",
        }
    }
}

/// The bounds one tension problem uses.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TensionBounds {
    /// Least tension of each gripping boom.
    pub lo: f64,
    /// Greatest tension of each gripping boom.
    pub hi: f64,
    /// Least total tension.
    pub total: f64,
}

/// Relative tolerance of the feasibility tests (tensions are of the order of the limits).
const TOL: f64 = 1e-9;

/// The optimal tensions, or `None` when the constraints leave none. `dirs` are unit
/// vectors (at most four), `need` the force the booms must produce together.
///
/// The answer is the enumeration's ([`solve_with`]: the first case in its order that is
/// feasible and optimal), found without visiting most cases: a primal-dual active-set
/// guess (fix the boom the last point put furthest out of bounds, or free the one whose
/// multiplier has the wrong sign) usually reaches an optimal case in a few steps, and its tensions tell
/// which cases could be optimal at all: a case that holds a boom at a bound is the optimum
/// only if the optimum's tension is at that bound, so only cases whose every fixed boom
/// (and the preload row, if active) lies within [`NEAR`] of its bound at the guessed
/// optimum are tried, in the enumeration's order, up to the guess's own case. Every case is
/// computed by the same code ([`case`]), so the first of them that passes is the
/// enumeration's answer, bit for bit (test `the_shortcut_is_the_enumeration_bit_for_bit`).
/// When the guess finds no optimal case (no tensions exist, or it stalls), the whole
/// enumeration runs.
fn solve(dirs: &[[f64; 2]], need: [f64; 2], b: TensionBounds) -> Option<[f64; 4]> {
    let p = Problem::new(dirs, need, b);
    let Some((code, sum_active, t)) = p.guess() else {
        return p.enumerate(true);
    };
    let near = NEAR * p.scale;
    let total: f64 = t[..p.k].iter().sum();
    let sum_ok = total <= b.total + near;
    for c in 0..=code {
        let state = p.decode(c);
        let fixed_ok = (0..p.k).all(|i| match state[i] {
            0 => true,
            1 => t[i] <= b.lo + near,
            _ => t[i] >= b.hi - near,
        });
        if !fixed_ok {
            continue;
        }
        for sum in [false, true] {
            if (c, sum) == (code, true) && !sum_active {
                break;
            }
            if sum && !sum_ok {
                continue;
            }
            if let Case::Point { t, kkt: true, .. } = p.case(state, sum) {
                return Some(t);
            }
        }
    }
    // Not reached when the guess is right (its own case passes); kept exact regardless.
    p.enumerate(true)
}

/// How close to a bound (relative to the problem's scale) the guessed optimum's tension must
/// be for a case holding that boom at the bound to be tried. Any case that passes the
/// optimality test has tensions within rounding of the unique optimum (it is a feasible
/// Karush-Kuhn-Tucker point of a strictly convex problem), so a margin far above the
/// tolerance [`TOL`] loses none.
const NEAR: f64 = 1e-2;

/// The enumeration of every case in order, optionally without the early stop (to test that
/// it changes nothing).
#[cfg(test)]
fn solve_with(
    dirs: &[[f64; 2]],
    need: [f64; 2],
    b: TensionBounds,
    early: bool,
) -> Option<[f64; 4]> {
    Problem::new(dirs, need, b).enumerate(early)
}

/// One least-effort problem and its tolerances.
struct Problem<'a> {
    dirs: &'a [[f64; 2]],
    need: [f64; 2],
    b: TensionBounds,
    k: usize,
    scale: f64,
    tol: f64,
    /// States a boom can take: free and at `lo`, and at `hi` when it is finite.
    states: usize,
}

/// What one case (each boom free, at `lo` or at `hi`; the preload row active or not)
/// gives.
enum Case {
    /// Its equalities have no solution.
    Inconsistent,
    /// Their minimum-norm solution: whether it is feasible and whether its multipliers
    /// certify optimality (`kkt`, only for a feasible point), and each fixed boom's
    /// multiplier (`2 t_i - g_i`, the sign it must have being checked in `kkt`).
    Point {
        t: [f64; 4],
        feasible: bool,
        kkt: bool,
        mult: [f64; 4],
        gamma: f64,
    },
}

impl<'a> Problem<'a> {
    fn new(dirs: &'a [[f64; 2]], need: [f64; 2], b: TensionBounds) -> Self {
        let k = dirs.len();
        assert!(k <= 4, "at most four booms");
        let hi_finite = if b.hi.is_finite() { b.hi.abs() } else { 0.0 };
        let scale = hi_finite
            .max(b.lo.abs())
            .max(b.total.abs())
            .max(need[0].abs())
            .max(need[1].abs())
            .max(1.0);
        Self {
            dirs,
            need,
            b,
            k,
            scale,
            tol: TOL * scale,
            states: if b.hi.is_finite() { 3 } else { 2 },
        }
    }

    /// The booms' states of case `code` in the enumeration's order (0 = free, 1 = at lo,
    /// 2 = at hi; boom 0 varies fastest).
    fn decode(&self, code: usize) -> [usize; 4] {
        let mut state = [0usize; 4];
        let mut c = code;
        for s in state.iter_mut().take(self.k) {
            *s = c % self.states;
            c /= self.states;
        }
        state
    }

    fn encode(&self, state: &[usize; 4]) -> usize {
        (0..self.k).rev().fold(0, |c, i| c * self.states + state[i])
    }

    /// Every case in order: the first feasible one satisfying the Karush-Kuhn-Tucker
    /// conditions when `early`, otherwise the feasible one of least objective.
    fn enumerate(&self, early: bool) -> Option<[f64; 4]> {
        let mut best: Option<([f64; 4], f64)> = None;
        let cases = self.states.pow(self.k as u32);
        for code in 0..cases {
            for sum_active in [false, true] {
                let Case::Point {
                    t,
                    feasible: true,
                    kkt,
                    ..
                } = self.case(self.decode(code), sum_active)
                else {
                    continue;
                };
                if kkt && early {
                    return Some(t);
                }
                let obj: f64 = t[..self.k].iter().map(|v| v * v).sum();
                if best.is_none_or(|(_, o)| obj < o) {
                    best = Some((t, obj));
                }
            }
        }
        best.map(|(t, _)| t)
    }

    /// An active-set walk from the all-free case, one change a step, until a case is
    /// optimal: its code, preload row and tensions; `None` when a case is inconsistent or
    /// after eight steps without one (the enumeration then decides). On random loaded
    /// stances of four booms it finds the optimum in about 99 % of problems.
    fn guess(&self) -> Option<(usize, bool, [f64; 4])> {
        let (b, tol) = (self.b, self.tol);
        let (mut state, mut sum_active) = ([0usize; 4], false);
        for _ in 0..8 {
            let Case::Point {
                t,
                feasible,
                kkt,
                mult,
                gamma,
            } = self.case(state, sum_active)
            else {
                return None;
            };
            if feasible && kkt {
                return Some((self.encode(&state), sum_active, t));
            }
            // One change a step, the worst first: a free boom out of bounds is fixed at
            // the bound it crossed; else a fixed boom with a wrong-signed multiplier is
            // freed; else the preload row follows its total or multiplier. (Fixing several
            // at once over-determines the case.)
            let mut next = state;
            let out = (0..self.k)
                .filter(|&i| state[i] == 0)
                .map(|i| (i, (b.lo - t[i]).max(t[i] - b.hi)))
                .filter(|&(_, v)| v > tol)
                .max_by(|a, c| a.1.total_cmp(&c.1));
            let wrong = (0..self.k)
                .filter(|&i| state[i] != 0 && mult[i] < -tol)
                .min_by(|a, c| mult[*a].total_cmp(&mult[*c]));
            let total: f64 = t[..self.k].iter().sum();
            let mut next_sum = sum_active;
            if let Some((i, _)) = out {
                next[i] = if t[i] < b.lo { 1 } else { 2 };
            } else if let Some(i) = wrong {
                next[i] = 0;
            } else if sum_active {
                next_sum = gamma >= -tol;
            } else {
                next_sum = total < b.total - tol;
            }
            if (next, next_sum) == (state, sum_active) {
                return None;
            }
            (state, sum_active) = (next, next_sum);
        }
        None
    }

    /// The minimum-norm solution of one case's equalities, and whether it is feasible and
    /// optimal.
    fn case(&self, state: [usize; 4], sum_active: bool) -> Case {
        let (dirs, b, k, tol) = (self.dirs, self.b, self.k, self.tol);
        let mut t = [0.0f64; 4];
        let mut free = [0usize; 4];
        let mut nf = 0;
        for i in 0..k {
            match state[i] {
                0 => {
                    free[nf] = i;
                    nf += 1;
                }
                1 => t[i] = b.lo,
                _ => t[i] = b.hi,
            }
        }
        // Rows: force x, force y, (preload); right-hand sides net of the fixed booms.
        let mut rows: [[f64; 4]; 3] = [[0.0; 4]; 3];
        let mut rhs = [self.need[0], self.need[1], b.total];
        let m = if sum_active { 3 } else { 2 };
        for i in 0..k {
            if state[i] != 0 {
                rhs[0] -= t[i] * dirs[i][0];
                rhs[1] -= t[i] * dirs[i][1];
                rhs[2] -= t[i];
            }
        }
        for (j, &i) in free[..nf].iter().enumerate() {
            rows[0][j] = dirs[i][0];
            rows[1][j] = dirs[i][1];
            rows[2][j] = 1.0;
        }
        let Some((x, y)) = min_norm(&rows[..m], &rhs[..m], nf, tol) else {
            return Case::Inconsistent;
        };
        for (j, &i) in free[..nf].iter().enumerate() {
            t[i] = x[j];
        }
        let feasible = (0..k).all(|i| t[i] >= b.lo - tol && t[i] <= b.hi + tol)
            && t[..k].iter().sum::<f64>() >= b.total - tol;
        // Karush-Kuhn-Tucker: 2 t = A^T lambda + mu - nu + gamma 1 with mu, nu, gamma >= 0.
        // The free booms' rows give lambda = 2 y and gamma = 2 y_sum; a feasible point
        // whose bound multipliers have the right signs is the (unique) optimum.
        let (lx, ly, gamma) = (2.0 * y[0], 2.0 * y[1], 2.0 * y[2]);
        let mut mult = [0.0; 4];
        for i in 0..k {
            let g = lx * dirs[i][0] + ly * dirs[i][1] + gamma;
            mult[i] = match state[i] {
                0 => 0.0,
                1 => 2.0 * t[i] - g,
                _ => g - 2.0 * t[i],
            };
        }
        let kkt = feasible && gamma >= -tol && (0..k).all(|i| mult[i] >= -tol);
        Case::Point {
            t,
            feasible,
            kkt,
            mult,
            gamma,
        }
    }
}

/// The minimum-norm `x` (length `n`) with `rows x = rhs`, or `None` when inconsistent,
/// with `y` such that `x = sum_r y_r rows_r` (0 for the rows left out). Rows are taken
/// greedily while they stay independent; the rest must then hold.
fn min_norm(rows: &[[f64; 4]], rhs: &[f64], n: usize, tol: f64) -> Option<([f64; 4], [f64; 3])> {
    let dot = |a: &[f64; 4], b: &[f64; 4]| (0..n).map(|j| a[j] * b[j]).sum::<f64>();
    let mut chosen = [0usize; 3];
    let mut nc = 0;
    for i in 0..rows.len() {
        chosen[nc] = i;
        let g = gram(rows, &chosen[..=nc], &dot);
        // Independent when the Gram determinant is clearly non-zero relative to its scale.
        let norms: f64 = chosen[..=nc]
            .iter()
            .map(|&r| dot(&rows[r], &rows[r]))
            .product();
        if norms > 0.0 && g.determinant() > 1e-10 * norms {
            nc += 1;
        }
    }
    let chosen = &chosen[..nc];
    let mut x = [0.0; 4];
    let mut yfull = [0.0; 3];
    if !chosen.is_empty() {
        let g = gram(rows, chosen, &dot);
        let inv = g.try_inverse()?;
        let mut r = Vector3::zeros();
        for (a, &i) in chosen.iter().enumerate() {
            r[a] = rhs[i];
        }
        let y = inv * r;
        for (a, &i) in chosen.iter().enumerate() {
            yfull[i] = y[a];
        }
        for (j, xj) in x.iter_mut().enumerate().take(n) {
            *xj = chosen
                .iter()
                .enumerate()
                .map(|(a, &i)| y[a] * rows[i][j])
                .sum();
        }
    }
    // Every row, chosen or not, must hold.
    for (row, &r) in rows.iter().zip(rhs) {
        if (dot(row, &x) - r).abs() > tol {
            return None;
        }
    }
    Some((x, yfull))
}

/// The Gram matrix of the chosen rows, padded with the identity to 3 x 3.
fn gram(
    rows: &[[f64; 4]],
    chosen: &[usize],
    dot: &dyn Fn(&[f64; 4], &[f64; 4]) -> f64,
) -> Matrix3<f64> {
    let mut g = Matrix3::identity();
    for (a, &i) in chosen.iter().enumerate() {
        for (c, &j) in chosen.iter().enumerate() {
            g[(a, c)] = dot(&rows[i], &rows[j]);
        }
    }
    g
}

/// The least-effort tensions of the gripping booms along `dirs` (unit vectors, at most
/// four) that balance `load` on the body within `bounds`; otherwise the limit that leaves
/// none. The result holds one tension per direction, in order (unused entries are 0).
pub fn hold(
    dirs: &[[f64; 2]],
    load: [f64; 2],
    bounds: TensionBounds,
) -> Result<[f64; 4], TensionLimit> {
    let need = [-load[0], -load[1]];
    if let Some(t) = solve(dirs, need, bounds) {
        return Ok(t);
    }
    let unbounded = TensionBounds {
        lo: 0.0,
        hi: f64::INFINITY,
        total: bounds.total,
    };
    if solve(dirs, need, unbounded).is_none() {
        return Err(TensionLimit::Equilibrium);
    }
    let min_only = TensionBounds {
        hi: f64::INFINITY,
        ..bounds
    };
    if solve(dirs, need, min_only).is_none() {
        Err(TensionLimit::Min)
    } else {
        Err(TensionLimit::Max)
    }
}

/// The least ratio `max t_i / min t_i` over tensions `t > 0` that balance with no load,
/// or `None` when no strictly positive balance exists. Keeping every boom between
/// `tension_min` and `tension_max` with no load is possible exactly when this ratio is at
/// most `tension_max / tension_min`.
///
/// Exact: normalised by `sum t = 1`, the balancing tensions form a segment (four booms) or
/// a point (three) along which each `t_i` is affine, and `max / min` of affine functions is
/// monotone between the points where two of them are equal, so its least value over the
/// open segment is at such a point: one 4 x 4 solve per pair of booms.
pub fn least_ratio(dirs: &[[f64; 2]]) -> Option<f64> {
    let k = dirs.len();
    let ratio = |t: &[f64]| {
        let lo = t.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = t.iter().copied().fold(0.0, f64::max);
        (lo > 1e-12).then(|| hi / lo)
    };
    match k {
        3 => {
            // The balance is unique up to scale: t_i is the cross product of the other two.
            let c = |a: [f64; 2], b: [f64; 2]| a[0] * b[1] - a[1] * b[0];
            let t = [
                c(dirs[1], dirs[2]),
                c(dirs[2], dirs[0]),
                c(dirs[0], dirs[1]),
            ];
            let sign = if t.iter().sum::<f64>() < 0.0 {
                -1.0
            } else {
                1.0
            };
            ratio(&t.map(|v| sign * v))
        }
        4 => {
            let mut best: Option<f64> = None;
            for i in 0..4 {
                for j in i + 1..4 {
                    let mut m = nalgebra::Matrix4::zeros();
                    for c in 0..4 {
                        m[(0, c)] = dirs[c][0];
                        m[(1, c)] = dirs[c][1];
                        m[(2, c)] = 1.0;
                    }
                    m[(3, i)] = 1.0;
                    m[(3, j)] = -1.0;
                    let Some(inv) = m.try_inverse() else { continue };
                    let t = inv * nalgebra::Vector4::new(0.0, 0.0, 1.0, 0.0);
                    if let Some(r) = ratio(t.as_slice()) {
                        best = Some(best.map_or(r, |b: f64| b.min(r)));
                    }
                }
            }
            best
        }
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const H: f64 = std::f64::consts::FRAC_1_SQRT_2;

    fn bounds(lo: f64, hi: f64, total: f64) -> TensionBounds {
        TensionBounds { lo, hi, total }
    }

    /// A small deterministic generator of uniform numbers in [0, 1).
    fn uniform(mut seed: u64) -> impl FnMut() -> f64 {
        move || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((seed >> 11) as f64) / ((1u64 << 53) as f64)
        }
    }

    #[test]
    fn default_stance_pulls_evenly_at_the_minimum() {
        let dirs = [[-H, H], [H, H], [-H, -H], [H, -H]];
        let t = hold(&dirs, [0.0, 0.0], bounds(1.0, 30.0, 1.0)).unwrap();
        for v in t {
            assert!((v - 1.0).abs() < 1e-12, "{t:?}");
        }
        assert_eq!(least_ratio(&dirs), Some(1.0));
    }

    #[test]
    fn three_legs_with_a_straight_gap_hold_with_one_slack() {
        // foot1 lifted from the default stance: foot2 and foot3 are opposed, foot4 must go
        // slack. Allowed with a zero floor (the preload total 1 N is carried by the pair),
        // refused when every holding boom must pull at least 1 N.
        let dirs = [[H, H], [-H, -H], [H, -H]];
        let t = hold(&dirs, [0.0, 0.0], bounds(0.0, 30.0, 1.0)).unwrap();
        assert!(
            (t[0] - 0.5).abs() < 1e-12 && (t[1] - 0.5).abs() < 1e-12 && t[2].abs() < 1e-12,
            "{t:?}"
        );
        assert_eq!(
            hold(&dirs, [0.0, 0.0], bounds(1.0, 30.0, 1.0)),
            Err(TensionLimit::Min)
        );
        assert_eq!(least_ratio(&dirs), None);
    }

    #[test]
    fn all_feet_on_one_side_has_no_equilibrium() {
        let dirs = [[1.0, 0.0], [H, H], [H, -H], [0.0, 1.0]];
        assert_eq!(
            hold(&dirs, [0.0, 0.0], bounds(1.0, 30.0, 1.0)),
            Err(TensionLimit::Equilibrium)
        );
        // Even with the minimum at 0: the preload must be carried by someone.
        assert_eq!(
            hold(&dirs, [0.0, 0.0], bounds(0.0, 30.0, 1.0)),
            Err(TensionLimit::Equilibrium)
        );
        // A load pushing the body away from the feet is held, though.
        assert!(hold(&dirs, [-5.0, 0.0], bounds(0.0, 30.0, 1.0)).is_ok());
    }

    #[test]
    fn a_heavy_load_needs_more_than_the_maximum() {
        let dirs = [[-H, H], [H, H], [-H, -H], [H, -H]];
        // 37.1 N down (10 kg on Mars): the two upper booms carry it, 26.2 N each plus preload.
        let t = hold(&dirs, [0.0, -37.1], bounds(1.0, 30.0, 1.0)).unwrap();
        let net = [
            (0..4).map(|i| t[i] * dirs[i][0]).sum::<f64>(),
            (0..4).map(|i| t[i] * dirs[i][1]).sum::<f64>() - 37.1,
        ];
        assert!(net[0].abs() < 1e-9 && net[1].abs() < 1e-9, "{net:?}");
        assert!(t.iter().all(|&v| (1.0 - 1e-9..=30.0 + 1e-9).contains(&v)));
        assert_eq!(
            hold(&dirs, [0.0, -100.0], bounds(1.0, 30.0, 1.0)),
            Err(TensionLimit::Max)
        );
    }

    /// The least ratio by bisection on feasibility, to check the exact one.
    fn ratio_by_bisection(dirs: &[[f64; 2]]) -> Option<f64> {
        let feasible = |r: f64| solve(dirs, [0.0, 0.0], bounds(1.0, r, 0.0)).is_some();
        let mut hi = 1.0;
        while !feasible(hi) {
            hi *= 2.0;
            if hi > 1e7 {
                return None;
            }
        }
        let mut lo = 0.5;
        while hi - lo > 1e-10 * hi {
            let mid = 0.5 * (lo + hi);
            if feasible(mid) {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        Some(hi)
    }

    #[test]
    fn least_ratio_is_exact() {
        let mut next = uniform(99);
        let mut some = 0;
        for _ in 0..2000 {
            let k = if next() < 0.3 { 3 } else { 4 };
            let dirs: Vec<[f64; 2]> = (0..k)
                .map(|_| {
                    let (s, c) = crate::motion::angle::sin_cos(next() * std::f64::consts::TAU);
                    [c, s]
                })
                .collect();
            let exact = least_ratio(&dirs);
            match (exact, ratio_by_bisection(&dirs)) {
                (Some(a), Some(b)) => {
                    some += 1;
                    assert!((a - b).abs() <= 1e-5 * b, "{dirs:?}: {a} vs {b}");
                }
                (None, None) => {}
                // Nearly degenerate sets may need a ratio beyond the bisection's range.
                (Some(a), None) => assert!(a > 1e6, "{dirs:?}: {a}"),
                (None, Some(b)) => panic!("{dirs:?}: bisection finds {b}"),
            }
        }
        assert!(some > 200, "{some}");
    }

    #[test]
    fn the_early_stop_finds_the_exhaustive_optimum() {
        // Random direction sets, loads and bounds.
        let mut next = uniform(12345);
        let (mut solved, mut refused) = (0, 0);
        for _ in 0..3000 {
            let k = if next() < 0.5 { 3 } else { 4 };
            let dirs: Vec<[f64; 2]> = (0..k)
                .map(|_| {
                    let a = next() * 2.0 * std::f64::consts::PI;
                    let (s, c) = crate::motion::angle::sin_cos(a);
                    [c, s]
                })
                .collect();
            let need = [next() * 20.0 - 10.0, next() * 20.0 - 10.0];
            let b = bounds(next() * 2.0, 5.0 + next() * 30.0, next() * 3.0);
            let fast = solve_with(&dirs, need, b, true);
            let slow = solve_with(&dirs, need, b, false);
            match (fast, slow) {
                (Some(f), Some(s)) => {
                    solved += 1;
                    for i in 0..4 {
                        assert!(
                            (f[i] - s[i]).abs() < 1e-7,
                            "{dirs:?} {need:?} {b:?}: {f:?} vs {s:?}"
                        );
                    }
                }
                (None, None) => refused += 1,
                other => panic!("{dirs:?} {need:?} {b:?}: {other:?}"),
            }
        }
        assert!(
            solved > 500 && refused > 500,
            "{solved} solved, {refused} refused"
        );
    }

    #[test]
    fn the_shortcut_is_the_enumeration_bit_for_bit() {
        let mut next = uniform(777);
        let (mut solved, mut refused) = (0, 0);
        for case in 0..40_000 {
            let k = [3, 4, 4, 2][case % 4];
            // Every fifth set nearly degenerate: directions bunched within a few degrees.
            let spread = if case % 5 == 0 { 0.05 } else { 1.0 };
            let base = next() * std::f64::consts::TAU;
            let dirs: Vec<[f64; 2]> = (0..k)
                .map(|_| {
                    let a = base + (next() - 0.5) * spread * std::f64::consts::TAU;
                    let a = if next() < 0.5 {
                        a
                    } else {
                        a + std::f64::consts::PI
                    };
                    let (s, c) = crate::motion::angle::sin_cos(a);
                    [c, s]
                })
                .collect();
            let need = [next() * 30.0 - 15.0, next() * 30.0 - 15.0];
            let hi = if case % 7 == 0 {
                f64::INFINITY
            } else {
                5.0 + next() * 30.0
            };
            let b = bounds(next() * 2.0, hi, next() * 3.0);
            let fast = solve(&dirs, need, b);
            let slow = solve_with(&dirs, need, b, true);
            assert_eq!(
                fast.map(|t| t.map(f64::to_bits)),
                slow.map(|t| t.map(f64::to_bits)),
                "{dirs:?} {need:?} {b:?}"
            );
            if fast.is_some() {
                solved += 1;
            } else {
                refused += 1;
            }
        }
        assert!(
            solved > 10_000 && refused > 10_000,
            "{solved} solved, {refused} refused"
        );
        eprintln!("{solved} solved, {refused} refused");
        // The answers of the stances trajectories meet, including the default's ties.
        let dirs = [[-H, H], [H, H], [-H, -H], [H, -H]];
        for load in [[0.0, 0.0], [0.0, -37.1], [3.0, -10.4], [0.0, -100.0]] {
            let b = bounds(0.4, 30.0, 0.4);
            let need = [-load[0], -load[1]];
            assert_eq!(solve(&dirs, need, b), solve_with(&dirs, need, b, true));
        }
    }

    #[test]
    fn the_optimum_is_the_least_squares_point() {
        // Compare with a brute-force grid over the 2-D solution set of an asymmetric stance.
        let raw = [[-1.0, 3.0], [2.0, 1.0], [-3.0, -2.0], [1.0, -4.0]];
        let dirs: Vec<[f64; 2]> = raw
            .iter()
            .map(|d: &[f64; 2]| {
                let n = (d[0] * d[0] + d[1] * d[1]).sqrt();
                [d[0] / n, d[1] / n]
            })
            .collect();
        let b = bounds(1.0, 30.0, 1.0);
        let t = hold(&dirs, [0.5, -0.25], b).unwrap();
        let obj = |t: &[f64]| t.iter().map(|v| v * v).sum::<f64>();
        // Fix t0, t1 on a grid; t2, t3 follow from the balance (2 x 2 solve).
        let (a, c) = (dirs[2], dirs[3]);
        let det = a[0] * c[1] - a[1] * c[0];
        let mut best = f64::INFINITY;
        for i in 0..=600 {
            for j in 0..=600 {
                let (t0, t1) = (1.0 + f64::from(i) * 0.01, 1.0 + f64::from(j) * 0.01);
                let rx = -0.5 - t0 * dirs[0][0] - t1 * dirs[1][0];
                let ry = 0.25 - t0 * dirs[0][1] - t1 * dirs[1][1];
                let t2 = (rx * c[1] - ry * c[0]) / det;
                let t3 = (a[0] * ry - a[1] * rx) / det;
                if (1.0..=30.0).contains(&t2) && (1.0..=30.0).contains(&t3) {
                    best = best.min(obj(&[t0, t1, t2, t3]));
                }
            }
        }
        assert!(obj(&t) <= best + 1e-9, "{} vs grid {best}", obj(&t));
        assert!(obj(&t) > best - 0.05, "grid close to the optimum");
    }
}

//! The load on the body under `strict`: whether the gripping booms, each pulling with a
//! tension within its limits, hold it, at one stance or along a whole body move.
//!
//! Decided with a safety margin, never sampled: a stance is accepted only when the force
//! the booms must produce lies inside the set they can produce by at least
//! [`Loading::eps`] newtons, so the rounding of the float arithmetic (about 1e-15 of the
//! forces) can only make the rule refuse, never accept, a stance the model cannot hold.
//! `docs/strict.md` ("Holding a load") gives the proofs.
//!
//! Without a load (no external load, no mass) the strict rules are the force-closure rules
//! of [`crate::model::statics`], plus one question from here: four booms, at a stance and
//! along a body move, must balance zero with tensions within their limits
//! ([`Loading::unloaded`]); a foot in the air needs nothing more (docs/motion.md).

use crate::model::statics::{leg_direction, Dir};
use crate::{Cell, Config, Env};
use std::fmt;

/// Which tension limit leaves no tensions that hold the load.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum HoldLimit {
    /// Not even unbounded pulling tensions balance it: the booms all pull to one side of it.
    Equilibrium,
    /// The booms balance it only with one below its minimum tension (or below the preload).
    TensionMin,
    /// Balancing it needs a boom above `tension_max`.
    TensionMax,
    /// It may be held, but not by the rule's safety margin (or the sweep could not prove it
    /// within its subdivision limit): refused, as the rule is conservative.
    Margin,
}

impl HoldLimit {
    /// The limit's name, as the motion layer names it (`equilibrium`, `tension_min`,
    /// `tension_max`), or `margin`.
    pub fn name(self) -> &'static str {
        match self {
            HoldLimit::Equilibrium => "equilibrium",
            HoldLimit::TensionMin => "tension_min",
            HoldLimit::TensionMax => "tension_max",
            HoldLimit::Margin => "margin",
        }
    }
}

impl fmt::Display for HoldLimit {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            HoldLimit::Equilibrium => write!(f, "no pulling tensions balance it"),
            HoldLimit::TensionMin => {
                write!(f, "only a boom below its minimum tension balances it")
            }
            HoldLimit::TensionMax => write!(f, "it needs a boom above tension_max"),
            HoldLimit::Margin => write!(f, "not by the rule's safety margin of 1e-9"),
        }
    }
}

/// A force in the plane (N, or any unit).
pub(crate) type F2 = [f64; 2];

fn cross(a: F2, b: F2) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

/// The unit vector along a doubled leg direction (what the four-boom checks take; the
/// strict move generator tabulates it per offset).
pub(crate) fn unit(d: Dir) -> F2 {
    let (x, y) = (d.x as f64, d.y as f64);
    let n = x.hypot(y);
    [x / n, y / n]
}

/// Below this, two unit directions count as parallel (the sine of the angle between them).
/// Grid leg directions within any accepted reach are at least 3e-5 apart when they differ;
/// treating closer ones as parallel only refuses more.
const PARALLEL: f64 = 1e-4;

/// The contribution `hi * y+ - lo * y-` of one boom to a facet's support value, for the
/// cross product `y` of the facet's boom with it: increasing in `y`.
fn support(y: f64, lo: f64, hi: f64) -> f64 {
    if y > 0.0 {
        hi * y
    } else {
        lo * y
    }
}

/// The least margin (in the force's unit) by which `x` lies inside the zonotope
/// `{sum t_i u_i : lo <= t_i <= hi}` of unit directions `u`, over its facets (normal to each
/// direction, both sides), or minus infinity when the directions are all parallel (then the
/// facets do not close the zonotope).
fn zonotope_margin(u: &[F2; 4], x: F2, lo: f64, hi: f64) -> f64 {
    // Each pair's cross product once: `cross(b, a)` is exactly `-cross(a, b)` (products
    // commute and `y - x` rounds to `-(x - y)`), so the margin is the same to the bit.
    let mut c = [[0.0; 4]; 4];
    for j in 0..4 {
        for i in j + 1..4 {
            c[j][i] = cross(u[j], u[i]);
            c[i][j] = -c[j][i];
        }
    }
    let mut spread = false;
    let mut m = f64::INFINITY;
    for (j, &uj) in u.iter().enumerate() {
        let b = cross(uj, x);
        let (mut plus, mut minus) = (-b, b);
        for (i, &a) in c[j].iter().enumerate() {
            if i != j {
                spread |= a.abs() > PARALLEL;
                plus += support(a, lo, hi);
                minus += support(-a, lo, hi);
            }
        }
        m = m.min(plus).min(minus);
    }
    if spread {
        m
    } else {
        f64::NEG_INFINITY
    }
}

/// Whether three booms hold: tensions in `[lo + eps, hi - eps]` with total at least
/// `preload + eps` and `sum t_i u_i = x`. The solutions of the balance form a line
/// `t0 + s n` (`n` the cross products, the null vector of the 2x3 system); the
/// constraints cut it to an interval of `s`.
fn hold3(u: &[F2; 3], x: F2, lo: f64, hi: f64, preload: f64, eps: f64) -> bool {
    let n = [cross(u[1], u[2]), cross(u[2], u[0]), cross(u[0], u[1])];
    let r = (0..3)
        .max_by(|&a, &b| n[a].abs().total_cmp(&n[b].abs()))
        .expect("three");
    if n[r].abs() < PARALLEL {
        return false;
    }
    // The best conditioned pair (p, q) = the two other than r, with t_r = 0.
    let (p, q) = ((r + 1) % 3, (r + 2) % 3);
    let mut t0 = [0.0; 3];
    t0[p] = cross(x, u[q]) / n[r];
    t0[q] = cross(u[p], x) / n[r];
    let (mut s_lo, mut s_hi) = (f64::NEG_INFINITY, f64::INFINITY);
    let mut at_least = |alpha: f64, beta: f64, gamma: f64| -> bool {
        // alpha + s beta >= gamma.
        if beta == 0.0 {
            return alpha >= gamma;
        }
        let s = (gamma - alpha) / beta;
        if beta > 0.0 {
            s_lo = s_lo.max(s);
        } else {
            s_hi = s_hi.min(s);
        }
        true
    };
    let mut ok = true;
    for i in 0..3 {
        ok &= at_least(t0[i], n[i], lo + eps);
        ok &= at_least(-t0[i], -n[i], -(hi - eps));
    }
    ok &= at_least(t0.iter().sum(), n.iter().sum(), preload + eps);
    ok && s_lo <= s_hi
}

/// A tension large enough to count as unbounded when naming the limit that fails.
const UNBOUNDED: f64 = 1e12;

/// The load on the body and the tension limits, as the strict rules use them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Loading {
    /// The force the gripping booms must produce together with the body at rest: minus
    /// the load on it (N).
    need: F2,
    /// mass x body_accel: the largest inertial force along a body move (N).
    inertia: f64,
    /// Least tension with four booms gripping.
    lo: f64,
    /// Least tension with three.
    lo_stepping: f64,
    /// Greatest tension.
    hi: f64,
    /// Least total tension.
    preload: f64,
    /// With no load: every stance the other strict rules allow is held, by exhaustion
    /// (`max_reach` at most 5, where no strict-legal stance needs a tension ratio above
    /// 64.04, and `tension_max / tension_min` at least [`HELD_RATIO`]).
    stances_held: bool,
}

/// The stance half of a load (the rule `tension_equilibrium` under a load: four booms
/// within `[tension_min, tension_max]` balance it), in the form the pattern tables keep
/// their completions to and key their cache by: the same numbers and the same test as
/// `Loading::holds_units`, so every stance the rule accepts passes it.
#[derive(Clone, Copy, PartialEq, Eq, Hash)]
pub struct StanceLoad {
    /// The bits of the force needed (x, y), the least and greatest tension and the margin.
    bits: [u64; 5],
}

impl fmt::Debug for StanceLoad {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        // `+ 0.0` prints a need of -0 as 0.
        let [x, y, lo, hi, _] = self.bits.map(|b| f64::from_bits(b) + 0.0);
        write!(
            f,
            "StanceLoad {{ need: [{x}, {y}] N, tensions: [{lo}, {hi}] N }}"
        )
    }
}

impl StanceLoad {
    /// The stance condition of the env's load, or `None` without a load (or mass).
    pub(crate) fn of(env: &Env) -> Option<Self> {
        let l = Loading::of(env)?;
        let eps = l.eps();
        Some(Self {
            bits: [l.need[0], l.need[1], l.lo, l.hi, eps].map(f64::to_bits),
        })
    }

    /// Whether four booms along the unit vectors `u` hold the load at rest
    /// (`Loading::holds_units` under this load).
    pub(crate) fn holds_units(&self, u: &[F2; 4]) -> bool {
        let [x, y, lo, hi, eps] = self.bits.map(f64::from_bits);
        zonotope_margin(u, [x, y], lo, hi) >= eps
    }
}

/// A tension ratio `tension_max / tension_min` that holds every strict-legal stance at
/// `max_reach` up to 5 with no load: the worst needs 64.03 (docs/motion.md, the exhaustive
/// study `worst_tension_ratio_of_strict_stances`); the slack covers the rule's margin.
const HELD_RATIO: f64 = 65.0;

impl Loading {
    /// The loading of the env's robot, or `None` without any load or mass: then the
    /// strict rules are the force-closure rules of today.
    pub(crate) fn of(env: &Env) -> Option<Self> {
        let l = env.limits()?;
        // The one static load (weight plus external load) and the largest inertial term.
        let load = l.body_load();
        let inertia = l.mass * l.body_accel;
        if load == [0.0, 0.0] && inertia == 0.0 {
            return None;
        }
        Some(Self {
            need: [-load[0], -load[1]],
            inertia,
            lo: l.tension_min,
            lo_stepping: l.tension_min_stepping,
            hi: l.tension_max,
            preload: l.tension_min,
            stances_held: false,
        })
    }

    /// The four-boom question with nothing loading the body (no external load, no mass):
    /// tensions within `[tension_min, tension_max]` that balance zero. Force closure alone
    /// is scale-free: it does not bound the ratio `max t_i / min t_i` a stance needs, which
    /// exceeds `tension_max / tension_min` at some stances from `max_reach` 6 on
    /// (docs/motion.md). `None` under a load (then [`Self::of`] decides everything) or
    /// without a valid physical model.
    pub(crate) fn unloaded(env: &Env) -> Option<Self> {
        if Self::of(env).is_some() {
            return None;
        }
        let l = env.limits()?;
        Some(Self {
            need: [0.0, 0.0],
            inertia: 0.0,
            lo: l.tension_min,
            lo_stepping: l.tension_min_stepping,
            hi: l.tension_max,
            preload: l.tension_min,
            stances_held: env.robot().max_reach <= 5.0
                && l.tension_max >= HELD_RATIO * l.tension_min,
        })
    }

    /// The loading four gripping booms must hold (stances and body moves): the load with
    /// one ([`Self::of`]), zero within the tension limits without ([`Self::unloaded`]).
    pub(crate) fn four_booms(env: &Env) -> Option<Self> {
        Self::of(env).or_else(|| Self::unloaded(env))
    }

    /// The force the booms must produce together with the body at rest (N).
    pub(crate) fn need(&self) -> F2 {
        self.need
    }

    /// The greatest tension of a boom (N).
    pub(crate) fn tension_max(&self) -> f64 {
        self.hi
    }

    /// The static load's magnitude in centinewtons (for messages).
    pub(crate) fn load_cn(&self) -> u32 {
        (self.need[0].hypot(self.need[1]) * 100.0).round() as u32
    }

    /// The safety margin (N): 1e-9 of the largest force involved, a million times the
    /// rounding error of the arithmetic.
    pub(crate) fn eps(&self) -> f64 {
        1e-9 * self
            .hi
            .max(self.need[0].hypot(self.need[1]) + self.inertia)
            .max(1.0)
    }

    /// Whether four booms along `u` hold `x`, or the limit that fails. The preload is
    /// implied (four tensions of at least `lo` total at least `lo`).
    fn hold4(&self, u: &[F2; 4], x: F2) -> Result<(), HoldLimit> {
        let eps = self.eps();
        if zonotope_margin(u, x, self.lo, self.hi) >= eps {
            return Ok(());
        }
        Err(if zonotope_margin(u, x, self.lo, UNBOUNDED) >= eps {
            HoldLimit::TensionMax
        } else if zonotope_margin(u, x, 0.0, UNBOUNDED) >= eps {
            HoldLimit::TensionMin
        } else if zonotope_margin(u, x, 0.0, UNBOUNDED) > -eps {
            HoldLimit::Margin
        } else {
            HoldLimit::Equilibrium
        })
    }

    /// Whether the four legs of a stance hold the static load.
    pub(crate) fn hold_stance(&self, cfg: &Config) -> Result<(), HoldLimit> {
        self.hold_directions(&[0, 1, 2, 3].map(|i| leg_direction(cfg, i)))
    }

    /// [`Self::hold_stance`] from the stance's doubled leg directions.
    /// Only for stances the other strict rules allow (positively spanning, within reach).
    pub(crate) fn hold_directions(&self, dirs: &[Dir; 4]) -> Result<(), HoldLimit> {
        if self.stances_held {
            return Ok(());
        }
        self.hold4(&dirs.map(unit), self.need)
    }

    /// Whether [`Self::hold_directions`] accepts the stance, from the legs' [`unit`]
    /// directions and `eps`, [`Self::eps`] (which the caller may keep): the verdict only (a
    /// refusal's limit takes up to three more margins).
    pub(crate) fn holds_units(&self, u: &[F2; 4], eps: f64) -> bool {
        self.stances_held || zonotope_margin(u, self.need, self.lo, self.hi) >= eps
    }

    /// Whether the three legs other than foot `lifted` (0..4) of `cfg` hold the static
    /// load, each within `[tension_min_stepping, tension_max]` and together at least the
    /// preload.
    pub(crate) fn hold_lifted(&self, cfg: &Config, lifted: usize) -> Result<(), HoldLimit> {
        let mut u = [[0.0; 2]; 3];
        for (slot, i) in (0..4).filter(|&i| i != lifted).enumerate() {
            u[slot] = unit(leg_direction(cfg, i));
        }
        let eps = self.eps();
        let (lo, hi, x) = (self.lo_stepping, self.hi, self.need);
        if hold3(&u, x, lo, hi, self.preload, eps) {
            Ok(())
        } else if hold3(&u, x, lo, UNBOUNDED, self.preload, eps) {
            Err(HoldLimit::TensionMax)
        } else if hold3(&u, x, 0.0, UNBOUNDED, 0.0, eps) {
            Err(HoldLimit::TensionMin)
        } else if hold3(&u, x, 0.0, UNBOUNDED, 0.0, -eps) {
            Err(HoldLimit::Margin)
        } else {
            Err(HoldLimit::Equilibrium)
        }
    }

    /// The first place along the body move from `from` to body cell `to` (feet fixed)
    /// where the four legs may fail to hold the load plus the body's inertia: the fraction
    /// of the move and the limit. `None` when they provably hold all along.
    ///
    /// The force they must produce at fraction `s` is `need + m a d` for the unit move
    /// direction `d` and some `a` in `[-body_accel, body_accel]`; the set they can produce
    /// is convex, so holding at both extremes holds in between. Each facet condition is
    /// bounded below on a stretch of the move by interval arithmetic (affine cross
    /// products, leg lengths between their least and greatest on the stretch), and the
    /// stretch halved until every bound is positive or a point fails.
    pub(crate) fn body_move_failure(&self, from: &Config, to: Cell) -> Option<(f64, HoldLimit)> {
        let sweep = Sweep::new(self, from, to);
        // At most this many stretches are examined and this deep halved: what they cannot
        // prove is refused (HoldLimit::Margin).
        const MAX_DEPTH: u32 = 24;
        const MAX_STRETCHES: u32 = 1 << 14;
        let mut stack = vec![(0.0f64, 1.0f64, 0u32)];
        let mut examined = 0;
        while let Some((a, b, depth)) = stack.pop() {
            examined += 1;
            if sweep.lower_bound(a, b) >= 0.0 {
                continue;
            }
            let mid = 0.5 * (a + b);
            for s in [a, mid, b] {
                if let Err(limit) = sweep.at(s) {
                    return Some((s, limit));
                }
            }
            if depth == MAX_DEPTH || examined >= MAX_STRETCHES {
                return Some((a, HoldLimit::Margin));
            }
            // The later half below, so the earlier is examined first.
            stack.push((mid, b, depth + 1));
            stack.push((a, mid, depth + 1));
        }
        None
    }
}

/// One body move under load: the legs' vectors (shoulder to foot, doubled coordinates) at
/// the start and their common change over the move, and the forces to produce.
struct Sweep<'a> {
    ld: &'a Loading,
    v0: [F2; 4],
    delta: F2,
    /// The forces to produce at the two extreme accelerations (one when there is no mass).
    xs: Vec<F2>,
}

impl<'a> Sweep<'a> {
    fn new(ld: &'a Loading, from: &Config, to: Cell) -> Self {
        let v0 = [0, 1, 2, 3].map(|i| {
            let d = leg_direction(from, i);
            [d.x as f64, d.y as f64]
        });
        let delta = [
            2.0 * f64::from(to.x - from.body.x),
            2.0 * f64::from(to.y - from.body.y),
        ];
        let len = delta[0].hypot(delta[1]);
        let mut xs = vec![ld.need];
        if ld.inertia > 0.0 && len > 0.0 {
            let k = ld.inertia / len;
            xs = vec![
                [ld.need[0] + k * delta[0], ld.need[1] + k * delta[1]],
                [ld.need[0] - k * delta[0], ld.need[1] - k * delta[1]],
            ];
        }
        Self { ld, v0, delta, xs }
    }

    /// Leg vector `i` at fraction `s` (the shoulder moves by `delta`, the foot stays).
    fn v(&self, i: usize, s: f64) -> F2 {
        [
            self.v0[i][0] - s * self.delta[0],
            self.v0[i][1] - s * self.delta[1],
        ]
    }

    /// The stance check at fraction `s`, at both extreme accelerations.
    fn at(&self, s: f64) -> Result<(), HoldLimit> {
        let u = [0, 1, 2, 3].map(|i| {
            let v = self.v(i, s);
            let n = v[0].hypot(v[1]);
            [v[0] / n, v[1] / n]
        });
        self.xs.iter().try_for_each(|&x| self.ld.hold4(&u, x))
    }

    /// A lower bound, over fractions in `[a, b]`, of the least facet margin minus the
    /// safety margin (both scaled by the facet leg's length): non-negative proves the
    /// stretch.
    ///
    /// With `v_j` the leg vectors, the facet of leg `j` on side `sg` reads
    /// `-sg (v_j x x) + sum_i support(sg (v_j x v_i)) / |v_i| >= eps |v_j|`. The cross
    /// products are affine in the fraction (both legs move by the same displacement, so the
    /// quadratic term vanishes), hence within the range of their end values; the leg
    /// length `|v_i|` lies between its least distance on the stretch and its larger end
    /// value (it is convex); `support` is increasing. Each term is bounded below by its
    /// worst combination.
    fn lower_bound(&self, a: f64, b: f64) -> f64 {
        let (lo, hi, eps) = (self.ld.lo, self.ld.hi, self.ld.eps());
        let va = [0, 1, 2, 3].map(|i| self.v(i, a));
        let vb = [0, 1, 2, 3].map(|i| self.v(i, b));
        let mut len_max = [0.0; 4];
        let mut len_min = [0.0; 4];
        for i in 0..4 {
            let (la, lb) = (va[i][0].hypot(va[i][1]), vb[i][0].hypot(vb[i][1]));
            len_max[i] = la.max(lb);
            // Least distance from the origin to the segment va..vb.
            let d = [vb[i][0] - va[i][0], vb[i][1] - va[i][1]];
            let dd = d[0] * d[0] + d[1] * d[1];
            let t = if dd > 0.0 {
                (-(va[i][0] * d[0] + va[i][1] * d[1]) / dd).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let p = [va[i][0] + t * d[0], va[i][1] + t * d[1]];
            // Rounding: shave a relative 1e-12 off, so that the bound stays below.
            len_min[i] = p[0].hypot(p[1]).min(la).min(lb) * (1.0 - 1e-12);
            if len_min[i].partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
                // A leg through its foot (the sweep refuses that first): nothing proven.
                return f64::NEG_INFINITY;
            }
        }
        let mut worst = f64::INFINITY;
        for j in 0..4 {
            for &x in &self.xs {
                let (ba, bb) = (cross(va[j], x), cross(vb[j], x));
                for sg in [1.0, -1.0] {
                    let mut g = (-sg * ba).min(-sg * bb);
                    for i in (0..4).filter(|&i| i != j) {
                        let (ca, cb) = (sg * cross(va[j], va[i]), sg * cross(vb[j], vb[i]));
                        let c = support(ca.min(cb), lo, hi);
                        g += if c >= 0.0 {
                            c / len_max[i]
                        } else {
                            c / len_min[i]
                        };
                    }
                    worst = worst.min(g - eps * len_max[j]);
                }
            }
        }
        worst
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Limb, Profile, Robot, World};

    /// A tiny deterministic generator.
    struct Lcg(u64);
    impl Lcg {
        fn next(&mut self) -> u64 {
            self.0 = self
                .0
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            self.0 >> 33
        }
        fn below(&mut self, n: i32) -> i32 {
            (self.next() % n as u64) as i32
        }
        fn unit(&mut self) -> f64 {
            self.next() as f64 / (1u64 << 31) as f64
        }
    }

    /// The independent oracle: feasibility of `sum t_i u_i = x`, `lo <= t_i <= hi`,
    /// `sum t_i >= preload` by brute force over the linear programme's vertices (every
    /// choice of bounds for all booms but two, or but three with the preload active,
    /// solved by Cramer's rule), with every inequality loosened by `tol`.
    fn oracle(u: &[F2], x: F2, lo: f64, hi: f64, preload: f64, tol: f64) -> bool {
        let k = u.len();
        let ok = |t: &[f64]| {
            t.iter().all(|&ti| ti >= lo - tol && ti <= hi + tol)
                && t.iter().sum::<f64>() >= preload - tol
        };
        for code in 0..3usize.pow(k as u32) {
            // 0 free, 1 at lo, 2 at hi.
            let st: Vec<usize> = (0..k).map(|i| code / 3usize.pow(i as u32) % 3).collect();
            let free: Vec<usize> = (0..k).filter(|&i| st[i] == 0).collect();
            let mut t: Vec<f64> = st
                .iter()
                .map(|&s| match s {
                    1 => lo,
                    2 => hi,
                    _ => 0.0,
                })
                .collect();
            let mut r = x;
            for i in 0..k {
                r[0] -= t[i] * u[i][0];
                r[1] -= t[i] * u[i][1];
            }
            match free.len() {
                2 => {
                    let (p, q) = (free[0], free[1]);
                    let det = cross(u[p], u[q]);
                    if det.abs() < 1e-9 {
                        continue;
                    }
                    t[p] = cross(r, u[q]) / det;
                    t[q] = cross(u[p], r) / det;
                }
                3 => {
                    // Rows: x, y, total = preload.
                    let fixed: f64 = t.iter().sum();
                    let m = [
                        [u[free[0]][0], u[free[1]][0], u[free[2]][0]],
                        [u[free[0]][1], u[free[1]][1], u[free[2]][1]],
                        [1.0, 1.0, 1.0],
                    ];
                    let rhs = [r[0], r[1], preload - fixed];
                    let det3 = |m: [[f64; 3]; 3]| {
                        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
                            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
                            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
                    };
                    let d = det3(m);
                    if d.abs() < 1e-9 {
                        continue;
                    }
                    for (c, &f) in free.iter().enumerate() {
                        let mut mc = m;
                        for row in 0..3 {
                            mc[row][c] = rhs[row];
                        }
                        t[f] = det3(mc) / d;
                    }
                }
                _ => continue,
            }
            if ok(&t) {
                return true;
            }
        }
        false
    }

    fn loading(load: F2, inertia: f64, hi: f64) -> Loading {
        Loading {
            need: [-load[0], -load[1]],
            inertia,
            lo: 0.4,
            lo_stepping: 0.0,
            hi,
            preload: 0.4,
            stances_held: false,
        }
    }

    /// A random stance around body (10, 10) with feet within reach 5 whose legs are not
    /// all parallel, legal or not under the other rules (the statics do not care).
    fn random_stance(g: &mut Lcg) -> Config {
        loop {
            let mut feet = [Cell::new(0, 0); 4];
            for f in &mut feet {
                loop {
                    let (dx, dy) = (g.below(11) - 5, g.below(11) - 5);
                    if dx * dx + dy * dy <= 25 && (dx, dy) != (0, 0) {
                        *f = Cell::new(10 + dx, 10 + dy);
                        break;
                    }
                }
            }
            let c = Config::new(feet, Cell::new(10, 10));
            let u = [0, 1, 2, 3].map(|i| unit(leg_direction(&c, i)));
            if (0..4).any(|j| (0..4).any(|i| cross(u[j], u[i]).abs() > 1e-3)) {
                return c;
            }
        }
    }

    #[test]
    fn stances_agree_with_brute_force_over_tensions() {
        let mut g = Lcg(18);
        let (mut held, mut refused) = ([0; 2], [0; 2]);
        for _ in 0..3000 {
            let c = random_stance(&mut g);
            let load = [g.unit() * 30.0 - 15.0, -g.unit() * 45.0];
            let hi = 10.0 + g.unit() * 30.0;
            let ld = loading(load, 0.0, hi);
            let u4 = [0, 1, 2, 3].map(|i| unit(leg_direction(&c, i)));
            let x = ld.need;
            // Four legs.
            let got = ld.hold_stance(&c).is_ok();
            if oracle(&u4, x, 0.4 + 1e-6, hi - 1e-6, 0.4, -1e-6) {
                assert!(got, "{c} {load:?} {hi}: brute force holds it with slack");
            }
            if got {
                assert!(oracle(&u4, x, 0.4, hi, 0.4, 1e-9), "{c} {load:?} {hi}");
                held[0] += 1;
            } else {
                refused[0] += 1;
            }
            // Three legs, one lifted.
            let lifted = g.below(4) as usize;
            let u3: Vec<F2> = (0..4).filter(|&i| i != lifted).map(|i| u4[i]).collect();
            let got = ld.hold_lifted(&c, lifted).is_ok();
            if oracle(&u3, x, 1e-6, hi - 1e-6, 0.4 + 1e-6, 0.0) {
                assert!(got, "{c} lifted {lifted} {load:?} {hi}");
            }
            if got {
                assert!(oracle(&u3, x, 0.0, hi, 0.4, 1e-9), "{c} lifted {lifted}");
                held[1] += 1;
            } else {
                refused[1] += 1;
            }
        }
        // Neither side of the comparison is vacuous.
        assert!(
            held.iter().chain(&refused).all(|&n| n > 200),
            "{held:?} {refused:?}"
        );
    }

    #[test]
    fn small_loads_need_the_preload_while_a_foot_is_up() {
        // Three legs of the default stance hold with one slack; a load of 0.1 N pulling
        // towards the two opposed legs' line still needs 0.4 N of total tension.
        let c = Config::default_stance(Cell::new(6, 6));
        let ld = loading([0.0, -0.1], 0.0, 30.0);
        assert!(ld.hold_lifted(&c, 3).is_ok());
        // A preload larger than the booms can give in total is refused as tension_max.
        let mut heavy = ld;
        heavy.preload = 200.0;
        assert_eq!(heavy.hold_lifted(&c, 3), Err(HoldLimit::TensionMax));
    }

    #[test]
    fn body_moves_never_accept_what_dense_sampling_refuses() {
        let mut g = Lcg(7);
        let (mut accepted, mut refused) = (0, 0);
        let mut tried = 0;
        while tried < 400 {
            let c = random_stance(&mut g);
            let load = [g.unit() * 10.0 - 5.0, -g.unit() * 30.0];
            let ld = loading(load, g.unit() * 3.0, 20.0 + g.unit() * 10.0);
            if ld.hold_stance(&c).is_err() {
                continue;
            }
            tried += 1;
            let (dx, dy) = (g.below(3) - 1, g.below(3) - 1);
            if (dx, dy) == (0, 0) {
                continue;
            }
            let to = Cell::new(10 + dx, 10 + dy);
            let sweep = Sweep::new(&ld, &c, to);
            // Legs through their feet are the sweep's business; skip those moves.
            let through = (0..=1000).any(|k| {
                (0..4).any(|i| {
                    let v = sweep.v(i, f64::from(k) / 1000.0);
                    v[0].hypot(v[1]) < 0.5
                })
            });
            if through {
                continue;
            }
            match ld.body_move_failure(&c, to) {
                None => {
                    accepted += 1;
                    for k in 0..=2000 {
                        let s = f64::from(k) / 2000.0;
                        let u = [0, 1, 2, 3].map(|i| {
                            let v = sweep.v(i, s);
                            let n = v[0].hypot(v[1]);
                            [v[0] / n, v[1] / n]
                        });
                        for &x in &sweep.xs {
                            assert!(
                                oracle(&u, x, ld.lo, ld.hi, ld.preload, 1e-9),
                                "{c} -> {to} at {s}: sampling finds no tensions"
                            );
                        }
                    }
                }
                Some((s, limit)) => {
                    refused += 1;
                    assert!((0.0..=1.0).contains(&s));
                    if limit != HoldLimit::Margin {
                        // A named limit is a real failure at that point.
                        assert!(sweep.at(s).is_err());
                    }
                }
            }
        }
        assert!(accepted > 50 && refused > 20, "{accepted} {refused}");
    }

    fn env_with_load(load: F2) -> Env {
        let mut robot = Robot::new(5.0);
        robot.motion.load = Some(load);
        Env::new(World::empty(14, 14), robot)
    }

    #[test]
    fn legal_and_illegal_under_a_load() {
        let strict = Profile::strict();
        let c = Config::default_stance(Cell::new(6, 6));
        // 10.4 kg at 1 m/s^2: the default stance holds it with all four feet down.
        let e = env_with_load([0.0, -10.4]);
        assert!(super::super::under_load(&e));
        assert!(!super::super::under_load(&env_with_load([0.0, 0.0])));
        assert!(strict.is_legal(&e, &c));
        // Lifting a lower foot leaves both upper legs pulling up: fine.
        assert!(strict
            .check_move(&e, &c, Limb::Foot3, Cell::new(4, 5))
            .is_ok());
        // Lifting an upper foot leaves the other three pulling at most sideways and down
        // (the half-plane from 225 through 315 to 45 degrees): nothing holds a load down.
        let v = strict
            .check_move(&e, &c, Limb::Foot1, Cell::new(4, 8))
            .unwrap_err();
        assert_eq!(v.rule, "support");
        assert_eq!(
            v.to_string(),
            "rule `support`: while foot1 is lifted the other three legs cannot hold the load of 10.40 N within the tension limits: no pulling tensions balance it (limit `equilibrium`)"
        );
        // 100 N: the two upper legs would need 70.7 N each.
        let e = env_with_load([0.0, -100.0]);
        let v = strict.check(&e, &c).unwrap_err();
        assert_eq!(v.rule, "tension_equilibrium");
        assert_eq!(
            v.to_string(),
            "rule `tension_equilibrium`: the four legs cannot hold the load of 100.00 N within the tension limits: it needs a boom above tension_max (limit `tension_max`)"
        );
        // Hanging below all four feet: no force closure, yet the load is held (the booms
        // can pull only, and they all pull up).
        let hang = Config::new(
            [
                Cell::new(4, 9),
                Cell::new(8, 9),
                Cell::new(5, 9),
                Cell::new(7, 9),
            ],
            Cell::new(6, 6),
        );
        let free = Env::new(World::empty(14, 14), Robot::new(5.0));
        assert_eq!(
            strict.check(&free, &hang).unwrap_err().rule,
            "tension_equilibrium"
        );
        let e = env_with_load([0.0, -10.4]);
        assert!(TensionCheck::stance(&e, &hang).is_ok());
    }

    /// The state rule alone (the other rules may refuse `hang` for leg crossings).
    struct TensionCheck;
    impl TensionCheck {
        fn stance(env: &Env, c: &Config) -> Result<(), Violation> {
            use super::super::Constraint;
            super::super::TensionEquilibrium.check(env, c)
        }
    }
    use super::super::Violation;

    #[test]
    fn a_body_move_with_too_much_inertia_is_refused() {
        // A wide stance moving up one cell: it holds 10.4 N down all along; with a mass
        // whose inertia adds 50 N along the move, the upper legs would need more than 30 N.
        let c = Config::new(
            [
                Cell::new(3, 9),
                Cell::new(9, 9),
                Cell::new(3, 3),
                Cell::new(9, 3),
            ],
            Cell::new(6, 6),
        );
        let ld = loading([0.0, -10.4], 0.0, 30.0);
        assert_eq!(ld.body_move_failure(&c, Cell::new(6, 7)), None);
        let heavy = loading([0.0, -10.4], 50.0, 30.0);
        let (s, limit) = heavy.body_move_failure(&c, Cell::new(6, 7)).unwrap();
        assert_eq!((s, limit), (0.0, HoldLimit::TensionMax));
        // The default stance moving up: half-way its upper legs lie flat and nothing
        // holds the load.
        let d = Config::default_stance(Cell::new(6, 6));
        assert_eq!(
            ld.body_move_failure(&d, Cell::new(6, 7)),
            Some((0.5, HoldLimit::Equilibrium))
        );
    }

    #[test]
    fn without_a_load_the_rules_are_force_closure_within_the_tension_limits() {
        // No load and no mass (the default, or a load of zero written out): a foot move
        // needs exactly force closure of the three holding legs; a stance, force closure
        // and a least tension ratio `max t / min t` of at most tension_max / tension_min
        // (30 / 0.4 = 75 by default, 6 / 0.4 = 15 with `tight`), against the motion
        // layer's exact `least_ratio`.
        use super::super::{Constraint, MotionConstraint, SupportWhileLifted, TensionEquilibrium};
        use crate::model::statics::{admit_equilibrium, leg_directions, positively_span};
        let with = |load: Option<F2>, tension_max: Option<f64>| {
            let mut robot = Robot::new(5.0);
            robot.motion.load = load;
            robot.motion.tension_max = tension_max;
            Env::new(World::empty(20, 20), robot)
        };
        let envs = [
            (with(None, None), 75.0),
            (with(Some([0.0, 0.0]), None), 75.0),
            (with(None, Some(6.0)), 15.0),
        ];
        assert!(envs.iter().all(|(e, _)| Loading::of(e).is_none()));
        let mut g = Lcg(3);
        let mut over = [0; 3];
        for _ in 0..2000 {
            let c = random_stance(&mut g);
            let dirs = leg_directions(&c);
            let span = positively_span(&dirs);
            let ratio = crate::motion::least_ratio(&dirs.map(unit));
            for (k, (e, limit)) in envs.iter().enumerate() {
                if span && ratio.is_some_and(|r| (r / limit - 1.0).abs() < 1e-6) {
                    continue;
                }
                // Up to reach 5 with a ratio of 65 or more, every stance the other strict
                // rules allow is held (by exhaustion), so the rule asks force closure only.
                let held = span && (*limit >= HELD_RATIO || ratio.is_some_and(|r| r <= *limit));
                over[k] += usize::from(span && !held);
                let got = TensionEquilibrium.check(e, &c);
                assert_eq!(got.is_ok(), held, "{c}: ratio {ratio:?}");
                if span && !held {
                    assert_eq!(
                        got.unwrap_err().to_string(),
                        "rule `tension_equilibrium`: the four legs cannot hold the load of 0.00 N within the tension limits: it needs a boom above tension_max (limit `tension_max`)"
                    );
                }
                for (k, foot) in Limb::FEET.into_iter().enumerate() {
                    let three: Vec<Dir> = (0..4).filter(|&i| i != k).map(|i| dirs[i]).collect();
                    let to = c.get(foot).offset(0, 1);
                    assert_eq!(
                        SupportWhileLifted.check_motion(e, &c, foot, to).is_ok(),
                        admit_equilibrium(&three)
                    );
                }
            }
        }
        assert!(
            over[2] >= 20,
            "only {over:?} spanning stances above the ratio"
        );
    }
}

//! Time-optimal parameterisation of a body translation under per-boom limits.
//!
//! The body moves along the straight segment `p(s) = p0 + s e`, `0 <= s <= L`, with the
//! feet fixed, so every boom's length `l_i(s)` and angle `th_i(s)` follow from `s`, and
//! with `x = sdot^2`, `u = sddot`:
//!
//! ```text
//! boom rate   ldot  = l'(s) sdot          |ldot|  <= v_ext
//! boom accel  lddot = l''(s) x + l'(s) u  |lddot| <= a_ext
//! swivel      thdot = th'(s) sdot, thddot = th''(s) x + th'(s) u   (<= w, alpha)
//! body        |sdot| <= v_body, |u| <= a_body
//! ```
//!
//! In the leg's frame (`r = alpha - s` along the path, `beta` across it, constant):
//! `l = sqrt(r^2 + beta^2)`, `l' = -r / l`, `l'' = beta^2 / l^3`, `th' = beta / l^2`,
//! `th'' = 2 beta r / l^4`. Each is monotone in `r` or has its extremes at `r = 0` or
//! `r = +-beta/sqrt 3`, so its exact range over any stretch of the path is known in closed
//! form.
//!
//! The path is cut into `N` equal intervals with a constant path acceleration `u_k` on
//! each (so `x` is linear in `s` there). An interval is admissible when every constraint
//! holds for **every** `s` in it, taking each coefficient over its exact range on the
//! interval: this is conservative, never optimistic, so the trajectory obeys every limit at
//! every instant, not only at grid points. Among such profiles the time-optimal one is
//! found exactly by the classic forward pass (accelerate as hard as allowed), backward pass
//! (the same from the end) and their minimum. As `N` grows the coefficient ranges shrink to
//! points and the profile converges to the true time-optimal parameterisation (Bobrow et
//! al. 1985); `docs/motion.md` quotes how far it is from the limit.

use super::kinematics::{body_point, foot_point, shoulder, V2};
use crate::model::physical::leg_below_boom_min;
use crate::model::physical::Limits;
use crate::model::CORNER_OFFSETS;
use crate::Cell;

/// Coefficient ranges of one constraint on one interval: `g` multiplies `x`, `h`
/// multiplies `u` (and `sqrt x` in the rate).
#[derive(Clone, Copy, Debug)]
struct Coeffs {
    glo: f64,
    ghi: f64,
    hlo: f64,
    hhi: f64,
    /// Acceleration limit.
    a: f64,
    /// Rate limit.
    v: f64,
}

impl Coeffs {
    /// The largest `x` any point of the interval may have.
    fn cap(&self) -> f64 {
        let h = self.hlo.abs().max(self.hhi.abs());
        let g = self.ghi.max(-self.glo).max(0.0);
        let mut c = f64::INFINITY;
        if h > 0.0 {
            c = c.min(self.v * self.v / (h * h));
        }
        if g > 0.0 {
            c = c.min(self.a / g);
        }
        c
    }

    /// The largest `y` reachable from `z` over one interval of length `d` while speeding
    /// up (`accel`, from `x = z` to `x = y >= z`) or, read backwards, while braking.
    fn reach(&self, z: f64, d: f64, accel: bool) -> f64 {
        let (p, q) = if accel {
            (self.hhi, -self.hlo)
        } else {
            (-self.hlo, self.hhi)
        };
        let mut y = f64::INFINITY;
        // g x + h u <= a, worst g x is ghi * (the larger x if ghi >= 0, else the smaller).
        if p > 0.0 {
            y = y.min(if self.ghi >= 0.0 {
                (z * p + 2.0 * d * self.a) / (p + 2.0 * d * self.ghi)
            } else {
                z + 2.0 * d * (self.a - self.ghi * z) / p
            });
        }
        // g x + h u >= -a, worst g x is glo * (the smaller x if glo >= 0, else the larger).
        if q > 0.0 {
            y = y.min(if self.glo >= 0.0 {
                z + 2.0 * d * (self.a + self.glo * z) / q
            } else {
                (z * q + 2.0 * d * self.a) / (q - 2.0 * d * self.glo)
            });
        }
        y
    }
}

/// The range of `f` over `[r0, r1]` given the points where its extremes may lie.
fn range(f: impl Fn(f64) -> f64, r0: f64, r1: f64, critical: &[f64]) -> (f64, f64) {
    let (a, b) = (f(r0), f(r1));
    let (mut lo, mut hi) = (a.min(b), a.max(b));
    for &c in critical {
        if c > r0 && c < r1 {
            let v = f(c);
            lo = lo.min(v);
            hi = hi.max(v);
        }
    }
    (lo, hi)
}

/// A time-optimal body translation.
#[derive(Clone, Debug, PartialEq)]
pub struct BodyPath {
    /// Start position of the body.
    pub from: V2,
    /// Unit direction of travel.
    pub dir: V2,
    /// Path length (cells).
    pub length: f64,
    /// `sdot^2` at the grid nodes.
    x: Vec<f64>,
    /// Time at the grid nodes, from 0.
    t: Vec<f64>,
    /// The shortest boom length along the path, and the boom, when below `boom_min`.
    pub too_short: Option<(usize, f64, f64)>,
}

/// Intervals per cell of path, and their bounds.
const PER_CELL: f64 = 32.0;
const MIN_INTERVALS: usize = 16;
const MAX_INTERVALS: usize = 512;

impl BodyPath {
    /// The time-optimal translation of the body from cell `from` to cell `to` with the feet
    /// on `feet`, under `lim`.
    pub fn new(lim: &Limits, feet: &[Cell; 4], from: Cell, to: Cell) -> Self {
        Self::with_intervals(lim, feet, from, to, None)
    }

    /// As [`new`](Self::new) with a given number of intervals (for convergence studies).
    pub fn with_intervals(
        lim: &Limits,
        feet: &[Cell; 4],
        from: Cell,
        to: Cell,
        intervals: Option<usize>,
    ) -> Self {
        let p0 = body_point(from);
        let p1 = body_point(to);
        let dv = [p1[0] - p0[0], p1[1] - p0[1]];
        let length = (dv[0] * dv[0] + dv[1] * dv[1]).sqrt();
        let e = [dv[0] / length, dv[1] / length];
        let n = intervals.unwrap_or_else(|| {
            ((length * PER_CELL).ceil() as usize).clamp(MIN_INTERVALS, MAX_INTERVALS)
        });
        let d = length / n as f64;
        // Each leg in its own frame: alpha along the path, beta across.
        let mut frames = [(0.0, 0.0); 4];
        let mut too_short: Option<(usize, f64, f64)> = None;
        for (i, fr) in frames.iter_mut().enumerate() {
            let s = shoulder(p0, i);
            let f = foot_point(feet[i]);
            let q = [f[0] - s[0], f[1] - s[1]];
            let alpha = q[0] * e[0] + q[1] * e[1];
            let beta = -q[0] * e[1] + q[1] * e[0];
            // Closest approach along the segment.
            let sc = alpha.clamp(0.0, length);
            let lmin = ((alpha - sc).powi(2) + beta * beta).sqrt();
            // Too short by the exact decision the strict rule makes (a leg exactly
            // boom_min long is within the limits, whatever the rounding of `lmin`).
            let (ox, oy) = CORNER_OFFSETS[i];
            let w = [
                2 * i128::from(from.x + ox) - 2 * i128::from(feet[i].x) - 1,
                2 * i128::from(from.y + oy) - 2 * i128::from(feet[i].y) - 1,
            ];
            let dd = [2 * i128::from(to.x - from.x), 2 * i128::from(to.y - from.y)];
            let b = if leg_below_boom_min(w, dd, lim.boom_min).is_some() {
                if too_short.is_none_or(|(_, _, l)| lmin < l) {
                    too_short = Some((i, sc, lmin));
                }
                // Bound the rates as if the boom stayed at its minimum length (the action
                // is reported; the profile stays finite).
                if beta < 0.0 {
                    -lim.boom_min
                } else {
                    lim.boom_min
                }
            } else {
                beta
            };
            *fr = (alpha, b);
        }
        // Per interval: the admissible coefficients of every constraint.
        let mut cons: Vec<[Coeffs; 9]> = Vec::with_capacity(n);
        for k in 0..n {
            let (s0, s1) = (d * k as f64, d * (k + 1) as f64);
            let mut c = [Coeffs {
                glo: 0.0,
                ghi: 0.0,
                hlo: 1.0,
                hhi: 1.0,
                a: lim.body_accel,
                v: lim.body_speed,
            }; 9];
            for (i, &(alpha, beta)) in frames.iter().enumerate() {
                let (r0, r1) = (alpha - s1, alpha - s0);
                let b2 = beta * beta;
                let l = |r: f64| (r * r + b2).sqrt();
                let lp = range(|r| -r / l(r), r0, r1, &[]);
                let lpp = range(|r| b2 / (l(r) * l(r) * l(r)), r0, r1, &[0.0]);
                let tp = range(|r| beta / (r * r + b2), r0, r1, &[0.0]);
                let cr = beta.abs() / 3f64.sqrt();
                let tpp = range(
                    |r| 2.0 * beta * r / ((r * r + b2) * (r * r + b2)),
                    r0,
                    r1,
                    &[-cr, cr],
                );
                c[1 + 2 * i] = Coeffs {
                    glo: lpp.0,
                    ghi: lpp.1,
                    hlo: lp.0,
                    hhi: lp.1,
                    a: lim.extend_accel,
                    v: lim.extend_speed,
                };
                c[2 + 2 * i] = Coeffs {
                    glo: tpp.0,
                    ghi: tpp.1,
                    hlo: tp.0,
                    hhi: tp.1,
                    a: lim.swivel_accel,
                    v: lim.swivel_rate,
                };
            }
            cons.push(c);
        }
        let icap: Vec<f64> = cons
            .iter()
            .map(|c| c.iter().map(Coeffs::cap).fold(f64::INFINITY, f64::min))
            .collect();
        let node_cap = |k: usize| {
            let a = if k > 0 { icap[k - 1] } else { f64::INFINITY };
            let b = if k < n { icap[k] } else { f64::INFINITY };
            a.min(b)
        };
        let mut fwd = vec![0.0; n + 1];
        for k in 0..n {
            let r = cons[k]
                .iter()
                .map(|c| c.reach(fwd[k], d, true))
                .fold(f64::INFINITY, f64::min);
            fwd[k + 1] = r.min(node_cap(k + 1)).max(0.0);
        }
        fwd[n] = 0.0;
        let mut bwd = vec![0.0; n + 1];
        for k in (0..n).rev() {
            let r = cons[k]
                .iter()
                .map(|c| c.reach(bwd[k + 1], d, false))
                .fold(f64::INFINITY, f64::min);
            bwd[k] = r.min(node_cap(k)).max(0.0);
        }
        bwd[0] = 0.0;
        let x: Vec<f64> = fwd.iter().zip(&bwd).map(|(a, b)| a.min(*b)).collect();
        let mut t = vec![0.0; n + 1];
        for k in 0..n {
            t[k + 1] = t[k] + 2.0 * d / (x[k].sqrt() + x[k + 1].sqrt());
        }
        Self {
            from: p0,
            dir: e,
            length,
            x,
            t,
            too_short,
        }
    }

    /// Duration of the translation.
    pub fn duration(&self) -> f64 {
        *self.t.last().expect("at least one interval")
    }

    /// The grid node times (the switching times of the path acceleration).
    pub fn node_times(&self) -> &[f64] {
        &self.t
    }

    /// The path acceleration on interval `k` (between nodes `k` and `k + 1`).
    pub fn interval_accel(&self, k: usize) -> f64 {
        let n = self.x.len() - 1;
        (self.x[k + 1] - self.x[k]) / (2.0 * (self.length / n as f64))
    }

    /// `(s, sdot, sddot)` at time `t` from the start (clamped).
    pub fn at(&self, t: f64) -> (f64, f64, f64) {
        let n = self.x.len() - 1;
        let d = self.length / n as f64;
        if t <= 0.0 {
            return (0.0, 0.0, (self.x[1] - self.x[0]) / (2.0 * d));
        }
        if t >= self.duration() {
            return (self.length, 0.0, 0.0);
        }
        // The interval holding t: the last node time <= t.
        let k = self
            .t
            .partition_point(|&tk| tk <= t)
            .saturating_sub(1)
            .min(n - 1);
        let tau = t - self.t[k];
        let v = self.x[k].sqrt();
        let u = (self.x[k + 1] - self.x[k]) / (2.0 * d);
        let s = (d * k as f64 + v * tau + 0.5 * u * tau * tau).clamp(0.0, self.length);
        (s, (v + u * tau).max(0.0), u)
    }

    /// The body position at path parameter `s`.
    pub fn point(&self, s: f64) -> V2 {
        [
            self.from[0] + s * self.dir[0],
            self.from[1] + s * self.dir[1],
        ]
    }
}

/// A lower bound on any body translation over `distance` cells: the body's own ramp.
pub fn body_lower_bound(lim: &Limits, distance: f64) -> f64 {
    super::ramp::Ramp::new(distance, lim.body_speed, lim.body_accel).duration()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::motion::kinematics::{foot_point, shoulder};
    use crate::{Config, Robot};

    /// Every limit at `n` points of the translation, from the geometry at each point.
    fn assert_limits(lim: &Limits, p: &BodyPath, feet: &[Cell; 4], n: usize) -> usize {
        let mut binding = 0;
        for k in 0..=n {
            let t = p.duration() * k as f64 / n as f64;
            let (s, sd, sdd) = p.at(t);
            assert!(
                sd <= lim.body_speed * (1.0 + 1e-9) && sdd.abs() <= lim.body_accel * (1.0 + 1e-9)
            );
            let body = p.point(s);
            for (i, &foot) in feet.iter().enumerate() {
                let sh = shoulder(body, i);
                let f = foot_point(foot);
                let w = [f[0] - sh[0], f[1] - sh[1]];
                let l = (w[0] * w[0] + w[1] * w[1]).sqrt();
                let r = p.dir[0] * w[0] + p.dir[1] * w[1];
                let beta = -w[0] * p.dir[1] + w[1] * p.dir[0];
                let rate = -r / l * sd;
                let acc = beta * beta / (l * l * l) * sd * sd - r / l * sdd;
                let sw = beta / (l * l) * sd;
                let swa = 2.0 * beta * r / (l * l * l * l) * sd * sd + beta / (l * l) * sdd;
                let ok = |v: f64, m: f64| v.abs() <= m * (1.0 + 1e-9);
                let ctx = format!("t {t} boom {i}: rate {rate} acc {acc} swivel {sw} {swa}");
                assert!(
                    ok(rate, lim.extend_speed) && ok(acc, lim.extend_accel),
                    "{ctx}"
                );
                assert!(
                    ok(sw, lim.swivel_rate) && ok(swa, lim.swivel_accel),
                    "{ctx}"
                );
                if sw.abs() > 0.9 * lim.swivel_rate || swa.abs() > 0.9 * lim.swivel_accel {
                    binding += 1;
                }
            }
        }
        binding
    }

    #[test]
    fn limits_hold_between_grid_nodes_on_coarse_grids() {
        // A slow shoulder and a move that sweeps foot1's boom fast past its foot: the swivel
        // limits bind, with the closest approach inside an interval on coarse grids.
        let robot = Robot::new(5.0);
        let mut lim = Limits::defaults(&robot);
        lim.swivel_rate = 0.2;
        lim.swivel_accel = 0.05;
        // Body (5, 5) to (7, 5): foot1's shoulder runs from (5, 6) to (7, 6), 1.5 cells below
        // the foot's centre (5.5, 7.5), closest a quarter of the way.
        let feet = [
            Cell::new(5, 7),
            Cell::new(8, 8),
            Cell::new(3, 3),
            Cell::new(8, 3),
        ];
        let free = body_lower_bound(&lim, 2.0);
        for n in [3, 5, 16, 64] {
            let p =
                BodyPath::with_intervals(&lim, &feet, Cell::new(5, 5), Cell::new(7, 5), Some(n));
            let binding = assert_limits(&lim, &p, &feet, 4000);
            assert!(
                p.duration() > free * 1.05,
                "{n} intervals: the shoulder slows the body"
            );
            if n == 64 {
                assert!(binding > 0, "the swivel limits bind");
            }
        }
    }

    #[test]
    fn free_body_move_is_the_body_ramp_when_booms_are_not_binding() {
        // Fast booms: only the body limits bind, so the translation is the body's own
        // trapezoid (up to the grid's discretisation of the path acceleration).
        let robot = Robot::new(5.0);
        let mut lim = Limits::defaults(&robot);
        lim.extend_speed = 1e3;
        lim.extend_accel = 1e3;
        lim.swivel_rate = 1e3;
        lim.swivel_accel = 1e3;
        let c = Config::default_stance(Cell::new(5, 5));
        let p = BodyPath::new(&lim, &c.feet, Cell::new(5, 5), Cell::new(6, 5));
        let ramp = body_lower_bound(&lim, 1.0);
        assert!(p.duration() >= ramp - 1e-9);
        assert!(p.duration() < ramp * 1.001, "{} vs {ramp}", p.duration());
        assert_eq!(p.too_short, None);
        let (s, v, _) = p.at(p.duration());
        assert_eq!((s, v), (1.0, 0.0));
    }

    /// The body move of step 21 of a strict reach-7 plan (`reach gen --seed 7300
    /// --constraints strict --max-reach 7 --anchor-density 0.3`): foot4's shoulder runs
    /// from (24, 22) to (21, 18) and passes (23.5, 20.5), the foot's centre, at exactly
    /// 0.5 cells, 0.3 of the way. The rule accepts it; the model, from the rounded
    /// distance 0.4999999999999999, said "shorter than boom_min".
    #[test]
    fn a_leg_exactly_boom_min_long_mid_move_is_within_the_limit() {
        let mut lim = Limits::defaults(&Robot::new(7.0));
        assert_eq!(lim.boom_min, 0.5);
        let feet = [
            Cell::new(17, 19),
            Cell::new(24, 23),
            Cell::new(23, 15),
            Cell::new(23, 20),
        ];
        let (from, to) = (Cell::new(23, 22), Cell::new(20, 18));
        assert_eq!(BodyPath::new(&lim, &feet, from, to).too_short, None);
        // A hair longer boom_min and the leg is too short, at the closest approach.
        lim.boom_min = 0.5 + 1e-12;
        let p = BodyPath::new(&lim, &feet, from, to);
        let (i, s, l) = p.too_short.expect("too short");
        assert_eq!(i, 3);
        assert!(
            (s - 1.5).abs() < 1e-12 && (l - 0.5).abs() < 1e-12,
            "{s} {l}"
        );
    }
}

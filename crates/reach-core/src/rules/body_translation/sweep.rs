//! Exact checking of a body move: a straight translation of the body with the feet fixed.
//!
//! Every intermediate configuration (parameter `t` in the open interval (0, 1), the body's
//! lower-left corner at `b0 + t * (b1 - b0)`) must keep
//! - no leg entering the open body square,
//! - no two legs intersecting (closed segments, as in the state rule),
//! - the body square and every leg out of every obstacle's open interior,
//! - the body held by positive tensions (the leg directions positively span the plane),
//! - every leg at least the robot's fully retracted boom long (`robot.boom_min`): a
//!   shoulder passing close to a foot would need a boom shorter than the robot has
//!   ([`BodyMove::first_too_short`], a quadratic decided apart from the affine sweep below).
//!
//! The reach rule needs no sweep: a foot's distance to the moving body is convex along the
//! line, so it is largest at an end. The ends themselves are judged by the state rules.
//!
//! # Why this is exact, without sampling
//! Each predicate above is a boolean combination of the signs of finitely many quantities,
//! and every one of those quantities is an *affine* function of `t`: coordinate differences
//! between a moving point (a shoulder, the body corner) and a fixed one (a foot centre, an
//! obstacle corner), and cross products `(P - tD) x (Q - tD)` of two vectors that move by
//! the same displacement `D` (leg directions, and the orientations used by the segment
//! tests), where the `t^2 D x D` term vanishes. So each quantity changes sign at most once,
//! at a rational root. Between consecutive roots every sign is constant, hence every
//! predicate is; testing each root and one rational point strictly between each pair of
//! neighbouring roots (their mediant) decides the whole open interval exactly. At a rational
//! `t = n/d` all coordinates are scaled by `d` and the tests run in exact `i128` integers.
//!
//! Magnitudes: doubled coordinates stay below 2^12 on the largest grid (1024 cells a side),
//! the quantities below 2^26, so roots and mediants have denominators below 2^28, scaled
//! coordinates below 2^41 and the products of the tests below 2^85, far inside `i128`.

use crate::model::geometry::{
    centre, orient, rect_corners, segment_enters_open_rect, segments_intersect, Segment, V2,
};
use crate::model::statics::positively_span;
use crate::model::CORNER_OFFSETS;
use crate::{Cell, Config, Env, Limb, MotionCause};

/// A point in doubled coordinates scaled by a parameter's denominator.
type Pt = V2<i128>;

fn wide(p: V2<i64>) -> Pt {
    p.map(i128::from)
}

/// A rational parameter `n / d` with `d > 0`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Param {
    n: i128,
    d: i128,
}

impl Param {
    fn less(self, o: Param) -> bool {
        self.n * o.d < o.n * self.d
    }
    fn same(self, o: Param) -> bool {
        self.n * o.d == o.n * self.d
    }
    fn mediant(self, o: Param) -> Param {
        Param {
            n: self.n + o.n,
            d: self.d + o.d,
        }
    }
}

/// One body move: the start corner, the displacement and the fixed feet, doubled.
struct BodyMove {
    b0: Pt,
    delta: Pt,
    feet: [Pt; 4],
    /// Obstacles that can be touched at all (index, doubled corners).
    obstacles: Vec<(usize, Pt, Pt)>,
}

/// The configuration at parameter `n/d`, every coordinate scaled by `d`.
struct Scene {
    body: Pt,
    side: i128,
    shoulders: [Pt; 4],
    feet: [Pt; 4],
    scale: i128,
}

impl BodyMove {
    fn new(env: &Env, from: &Config, to: Cell) -> Self {
        let b0 = wide(crate::model::geometry::corner(from.body));
        let b1 = wide(crate::model::geometry::corner(to));
        let feet = from.feet.map(|f| wide(centre(f)));
        // Everything swept lies in the bounding box of the feet and both body squares.
        let side = Pt::new(2, 2);
        let mut lo = b0.inf(&b1);
        let mut hi = b0.sup(&b1) + side;
        for f in feet {
            lo = lo.inf(&f);
            hi = hi.sup(&f);
        }
        let obstacles = env
            .world()
            .obstacles
            .iter()
            .enumerate()
            .filter_map(|(i, o)| {
                let (l, h) = (wide(o.lo2()), wide(o.hi2()));
                let touches = (0..2).all(|k| l[k] < hi[k] && h[k] > lo[k]);
                touches.then_some((i, l, h))
            })
            .collect();
        Self {
            b0,
            delta: b1 - b0,
            feet,
            obstacles,
        }
    }

    fn scene(&self, t: Param) -> Scene {
        let body = self.b0 * t.d + self.delta * t.n;
        let shoulders = CORNER_OFFSETS
            .map(|(ox, oy)| body + Pt::new(2 * i128::from(ox), 2 * i128::from(oy)) * t.d);
        Scene {
            body,
            side: 2 * t.d,
            shoulders,
            feet: self.feet.map(|f| f * t.d),
            scale: t.d,
        }
    }

    /// The earliest parameter in (0, 1) at which `bad` holds, as the start of the first bad
    /// stretch: a root where `bad` holds there, or the root (or 0) opening an open interval
    /// on which it holds. `main` lists the affine quantities whose signs decide `bad`;
    /// `degenerate` lists more that matter only when one of `main` vanishes identically.
    fn first_bad(
        &self,
        main: &dyn Fn(&Scene, &mut Vec<i128>),
        degenerate: &dyn Fn(&Scene, &mut Vec<i128>),
        bad: &dyn Fn(&Scene) -> bool,
    ) -> Option<Param> {
        let (s0, s1) = (self.scene(ZERO), self.scene(ONE));
        let (mut q0, mut q1) = (Vec::with_capacity(16), Vec::with_capacity(16));
        main(&s0, &mut q0);
        main(&s1, &mut q1);
        if q0.iter().zip(&q1).any(|(&a, &b)| a == 0 && b == 0) {
            degenerate(&s0, &mut q0);
            degenerate(&s1, &mut q1);
        }
        let mut roots: Vec<Param> = q0
            .iter()
            .zip(&q1)
            .filter_map(|(&a, &b1)| {
                // a + (b1 - a) t = 0 at t = a / (a - b1).
                let (mut n, mut d) = (a, a - b1);
                if d == 0 {
                    return None;
                }
                if d < 0 {
                    (n, d) = (-n, -d);
                }
                (n > 0 && n < d).then(|| {
                    let g = gcd(n, d);
                    Param { n: n / g, d: d / g }
                })
            })
            .collect();
        roots.sort_by(|x, y| {
            if x.same(*y) {
                std::cmp::Ordering::Equal
            } else if x.less(*y) {
                std::cmp::Ordering::Less
            } else {
                std::cmp::Ordering::Greater
            }
        });
        roots.dedup_by(|x, y| x.same(*y));
        let mut prev = ZERO;
        for r in roots.iter().copied().chain(std::iter::once(ONE)) {
            if bad(&self.scene(prev.mediant(r))) {
                return Some(prev);
            }
            if r != ONE && bad(&self.scene(r)) {
                return Some(r);
            }
            prev = r;
        }
        None
    }

    /// The first thing wrong with the scene, if any (the whole predicate at once: the tests'
    /// oracle for the per-condition sweep).
    #[cfg(test)]
    fn failure(&self, s: &Scene) -> Option<MotionCause> {
        let (a, f) = (&s.shoulders, &s.feet);
        for i in 0..4 {
            // A leg enters the open body square exactly when it leaves its corner pointing
            // strictly inwards along both axes.
            let (ox, oy) = CORNER_OFFSETS[i];
            let u = f[i] - a[i];
            let inward_x = if ox == 0 { u[0] > 0 } else { u[0] < 0 };
            let inward_y = if oy == 0 { u[1] > 0 } else { u[1] < 0 };
            if inward_x && inward_y {
                return Some(MotionCause::LegThroughBody {
                    foot: Limb::foot(i),
                });
            }
        }
        for i in 0..4 {
            for j in i + 1..4 {
                if segments_intersect(Segment::new(a[i], f[i]), Segment::new(a[j], f[j])) {
                    return Some(MotionCause::LegsCross {
                        a: Limb::foot(i),
                        b: Limb::foot(j),
                    });
                }
            }
        }
        for &(obstacle, lo, hi) in &self.obstacles {
            let (lo, hi) = (lo * s.scale, hi * s.scale);
            let overlap = (0..2).all(|k| s.body[k] < hi[k] && s.body[k] + s.side > lo[k]);
            if overlap {
                return Some(MotionCause::BodyThroughObstacle { obstacle });
            }
            for i in 0..4 {
                if segment_enters_open_rect(Segment::new(a[i], f[i]), lo, hi) {
                    return Some(MotionCause::LegThroughObstacle {
                        foot: Limb::foot(i),
                        obstacle,
                    });
                }
            }
        }
        let u: [Pt; 4] = [0, 1, 2, 3].map(|i| f[i] - a[i]);
        if !positively_span(&u) {
            return Some(MotionCause::NoTensionEquilibrium);
        }
        None
    }
}

fn gcd(mut a: i128, mut b: i128) -> i128 {
    while b != 0 {
        (a, b) = (b, a % b);
    }
    a.abs()
}

const ZERO: Param = Param { n: 0, d: 1 };
const ONE: Param = Param { n: 1, d: 1 };

fn leg_enters_body(s: &Scene, i: usize) -> bool {
    // A leg enters the open body square exactly when it leaves its corner pointing strictly
    // inwards along both axes.
    let (ox, oy) = CORNER_OFFSETS[i];
    let u = s.feet[i] - s.shoulders[i];
    let inward_x = if ox == 0 { u[0] > 0 } else { u[0] < 0 };
    let inward_y = if oy == 0 { u[1] > 0 } else { u[1] < 0 };
    inward_x && inward_y
}

/// The first failure along the move of the body of `from` to `to`, as the cause and the
/// fraction of the move (numerator, denominator) where the first illegal stretch begins.
/// `None` when every intermediate configuration is legal.
///
/// Each condition is decided on its own, with only the quantities it reads (so only its
/// own critical parameters are visited); the earliest failure wins, ties in the order
/// legs through the body, crossing legs, body through an obstacle, legs through an
/// obstacle, tension, leg length.
pub fn body_move_failure(env: &Env, from: &Config, to: Cell) -> Option<(MotionCause, i128, i128)> {
    if from.body == to {
        return None;
    }
    let mv = BodyMove::new(env, from, to);
    let mut best: Option<(Param, MotionCause)> = None;
    let mut consider = |cause: MotionCause,
                        main: &dyn Fn(&Scene, &mut Vec<i128>),
                        degenerate: &dyn Fn(&Scene, &mut Vec<i128>),
                        bad: &dyn Fn(&Scene) -> bool| {
        if let Some(t) = mv.first_bad(main, degenerate, bad) {
            if best.is_none_or(|(b, _)| t.less(b)) {
                best = Some((t, cause));
            }
        }
    };
    let none = |_: &Scene, _: &mut Vec<i128>| {};
    let u = |s: &Scene, i: usize| s.feet[i] - s.shoulders[i];
    for i in 0..4 {
        consider(
            MotionCause::LegThroughBody {
                foot: Limb::foot(i),
            },
            &|s, out| out.extend_from_slice(u(s, i).as_slice()),
            &none,
            &|s| leg_enters_body(s, i),
        );
    }
    for i in 0..4 {
        for j in i + 1..4 {
            consider(
                MotionCause::LegsCross {
                    a: Limb::foot(i),
                    b: Limb::foot(j),
                },
                &|s, out| {
                    let (a, f) = (&s.shoulders, &s.feet);
                    out.push(orient(a[i], f[i], a[j]));
                    out.push(orient(a[i], f[i], f[j]));
                    out.push(orient(a[j], f[j], a[i]));
                    out.push(orient(a[j], f[j], f[i]));
                },
                // Collinear legs: the overlap tests compare coordinates.
                &|s, out| {
                    let (a, f) = (&s.shoulders, &s.feet);
                    for d in [f[i] - a[j], f[j] - a[i], u(s, i), u(s, j)] {
                        out.extend_from_slice(d.as_slice());
                    }
                },
                &|s| {
                    segments_intersect(
                        Segment::new(s.shoulders[i], s.feet[i]),
                        Segment::new(s.shoulders[j], s.feet[j]),
                    )
                },
            );
        }
    }
    for &(obstacle, lo, hi) in &mv.obstacles {
        consider(
            MotionCause::BodyThroughObstacle { obstacle },
            &|s, out| {
                let (lo, hi) = (lo * s.scale, hi * s.scale);
                for k in 0..2 {
                    out.push(s.body[k] - hi[k]);
                    out.push(s.body[k] + s.side - lo[k]);
                }
            },
            &none,
            &|s| {
                let (lo, hi) = (lo * s.scale, hi * s.scale);
                (0..2).all(|k| s.body[k] < hi[k] && s.body[k] + s.side > lo[k])
            },
        );
    }
    for &(obstacle, lo, hi) in &mv.obstacles {
        for i in 0..4 {
            consider(
                MotionCause::LegThroughObstacle {
                    foot: Limb::foot(i),
                    obstacle,
                },
                &|s, out| {
                    let (lo, hi) = (lo * s.scale, hi * s.scale);
                    let (a, f) = (s.shoulders[i], s.feet[i]);
                    for k in 0..2 {
                        out.push(a[k] - lo[k]);
                        out.push(a[k] - hi[k]);
                    }
                    for c in rect_corners(lo, hi) {
                        out.push(orient(a, f, c));
                    }
                },
                &none,
                &|s| {
                    let (lo, hi) = (lo * s.scale, hi * s.scale);
                    segment_enters_open_rect(Segment::new(s.shoulders[i], s.feet[i]), lo, hi)
                },
            );
        }
    }
    consider(
        MotionCause::NoTensionEquilibrium,
        &|s, out| {
            for i in 0..4 {
                for j in i + 1..4 {
                    out.push(u(s, i).perp(&u(s, j)));
                }
            }
        },
        &none,
        &|s| !positively_span(&[0, 1, 2, 3].map(|i| u(s, i))),
    );
    let boom_min = env.robot().motion.boom_min_or_default();
    for i in 0..4 {
        if let Some(t) = mv.first_too_short(i, boom_min) {
            if best.is_none_or(|(b, _)| t.less(b)) {
                best = Some((
                    t,
                    MotionCause::BoomTooShort {
                        foot: Limb::foot(i),
                    },
                ));
            }
        }
    }
    best.map(|(t, cause)| (cause, t.n, t.d))
}

/// Denominator of the parameter reported for a leg's length: the entry into the short
/// stretch is irrational in general, so it is given as the first multiple of 2^-20 of the
/// move inside it.
const SHORT_DENOM: i128 = 1 << 20;

impl BodyMove {
    /// Where leg `i` first gets shorter than `boom_min` (cells), if it does inside the
    /// move. The squared distance from the moving shoulder `a0 + t D` to the foot `f` is
    /// the quadratic `|w|^2 + 2 t (w.D) + t^2 |D|^2` with `w = a0 - f`; its minimum over
    /// the line is at `t* = -(w.D) / |D|^2`, with value `(|w|^2 |D|^2 - (w.D)^2) / |D|^2`.
    /// The ends are legal stances, whose legs are at least `sqrt(2)/2 >= boom_min` long, so
    /// the leg is too short somewhere exactly when `t*` lies in (0, 1) and that minimum is
    /// below `boom_min^2` (in doubled coordinates, `4 boom_min^2`): decided with the exact
    /// integers on the left and one rounded product on the right.
    fn first_too_short(&self, i: usize, boom_min: f64) -> Option<Param> {
        let a0 = self.scene(ZERO).shoulders[i];
        let w = a0 - self.feet[i];
        let d = self.delta;
        let dd = d[0] * d[0] + d[1] * d[1];
        let wd = w[0] * d[0] + w[1] * d[1];
        let ww = w[0] * w[0] + w[1] * w[1];
        if dd == 0 || !(0 < -wd && -wd < dd) {
            return None;
        }
        // Magnitudes below 2^52: exact in f64.
        let gap = (ww * dd - wd * wd) as f64;
        let limit = 4.0 * boom_min * boom_min;
        if gap >= limit * dd as f64 {
            return None;
        }
        // The entry root of |w + t D|^2 = limit.
        let (dd, wd, ww) = (dd as f64, wd as f64, ww as f64);
        let disc = (wd * wd - dd * (ww - limit)).max(0.0);
        let t = ((-wd - disc.sqrt()) / dd).clamp(0.0, 1.0);
        let n = ((t * SHORT_DENOM as f64).ceil() as i128).clamp(1, SHORT_DENOM - 1);
        let g = gcd(n, SHORT_DENOM);
        Some(Param {
            n: n / g,
            d: SHORT_DENOM / g,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn crossing_legs_are_seen_mid_move() {
        // No move with legal ends in our scans ever crossed two legs (docs/strict.md), so
        // check the test itself on a move whose legs cross throughout: foot1 and foot2
        // swapped sides.
        let env = Env::new(crate::World::empty(12, 12), crate::Robot::new(5.0));
        let from = Config::new(
            [
                Cell::new(8, 9),
                Cell::new(4, 9),
                Cell::new(4, 3),
                Cell::new(8, 3),
            ],
            Cell::new(6, 6),
        );
        let (cause, n, d) = body_move_failure(&env, &from, Cell::new(6, 5)).expect("fails");
        assert_eq!(
            cause,
            MotionCause::LegsCross {
                a: Limb::Foot1,
                b: Limb::Foot2
            }
        );
        assert_eq!((n, d), (0, 1), "from the start");
    }

    #[test]
    fn exact_never_misses_what_fine_sampling_finds() {
        // Strict-legal body moves near an obstacle, a deterministic subsample: whenever
        // sampling at 1/128 of the move finds an illegal configuration, the exact sweep
        // must have found one too (and it finds some that sampling misses).
        let mut w = crate::World::empty(14, 14);
        w.obstacles
            .push(crate::Rect::new(Cell::new(8, 4), Cell::new(10, 6)));
        let env = Env::new(w, crate::Robot::new(3.0));
        let strict = crate::Profile::strict();
        let body = Cell::new(7, 7);
        let cells: Vec<Cell> = env.cells_within_reach(body).collect();
        // Each foot on its own side of the body (foot1 up-left, ... foot4 down-right).
        let side = |i: usize| -> Vec<Cell> {
            let (ox, oy) = crate::model::STANCE_OFFSETS[i];
            cells
                .iter()
                .copied()
                .filter(|c| (c.x - body.x) * ox >= 0 && (c.y - body.y) * oy >= 0)
                .collect()
        };
        let sides = [side(0), side(1), side(2), side(3)];
        let (mut moves, mut sampled_fail, mut exact_fail) = (0, 0, 0);
        let combos = sides.iter().map(Vec::len).product::<usize>();
        for idx in 0..combos {
            let mut k = idx;
            let feet = [0, 1, 2, 3].map(|i| {
                let c = sides[i][k % sides[i].len()];
                k /= sides[i].len();
                c
            });
            let from = Config::new(feet, body);
            if !strict.is_legal(&env, &from) {
                continue;
            }
            for &to in &cells {
                if to == body || !strict.is_legal(&env, &from.with(Limb::Body, to)) {
                    continue;
                }
                moves += 1;
                let mv = BodyMove::new(&env, &from, to);
                let sampled =
                    (1..128).any(|k| mv.failure(&mv.scene(Param { n: k, d: 128 })).is_some());
                let exact = body_move_failure(&env, &from, to).is_some();
                assert!(exact || !sampled, "{from} -> {to}");
                sampled_fail += usize::from(sampled);
                exact_fail += usize::from(exact);
            }
        }
        assert!(moves > 500, "{moves}");
        assert!(sampled_fail > 10, "{sampled_fail}");
        assert!(exact_fail >= sampled_fail);
        println!("{moves} moves, {sampled_fail} sampled failures, {exact_fail} exact failures");
    }

    #[test]
    fn exact_covers_sampling_on_random_moves() {
        // 20,000 random body moves (SplitMix64, seed 5) near one or two small obstacles,
        // feet stretched outwards from the default stance: whenever sampling at 1/64 of the
        // move finds an illegal configuration, the exact sweep does too, and its first
        // illegal stretch begins no later than the first bad sample.
        let mut r = reach_bench::rng::SplitMix64::new(5);
        let reach = 6.0;
        let strict = crate::Profile::strict();
        let (mut legal, mut sampled_fail, mut exact_fail) = (0, 0, 0);
        for _ in 0..20_000 {
            let mut w = crate::World::empty(16, 16);
            let body = Cell::new(r.range(4, 11) as i32, r.range(4, 11) as i32);
            // Small obstacles close to the body, where moves go wrong.
            for _ in 0..r.range(1, 2) {
                let x = body.x + r.range(-3, 3) as i32;
                let y = body.y + r.range(-3, 3) as i32;
                let (sx, sy) = (r.range(1, 2) as i32, r.range(1, 2) as i32);
                w.obstacles
                    .push(crate::Rect::new(Cell::new(x, y), Cell::new(x + sx, y + sy)));
            }
            let env = Env::new(w, crate::Robot::new(reach));
            let mut from = Config::default_stance(body);
            for (i, foot) in from.feet.iter_mut().enumerate() {
                let (ox, oy) = crate::model::STANCE_OFFSETS[i];
                *foot = foot.offset(ox * r.range(0, 3) as i32, oy * r.range(0, 3) as i32);
            }
            let to = body.offset(r.range(-4, 4) as i32, r.range(-4, 4) as i32);
            if to == body
                || !strict.is_legal(&env, &from)
                || !strict.is_legal(&env, &from.with(Limb::Body, to))
            {
                continue;
            }
            legal += 1;
            let mv = BodyMove::new(&env, &from, to);
            let sampled = (1..64).find(|&k| mv.failure(&mv.scene(Param { n: k, d: 64 })).is_some());
            let exact = body_move_failure(&env, &from, to);
            exact_fail += usize::from(exact.is_some());
            if let Some(k) = sampled {
                sampled_fail += 1;
                let (_, n, d) = exact.unwrap_or_else(|| panic!("{from} -> {to}"));
                assert!(n * 64 <= k * d, "{from} -> {to}");
            }
        }
        // Pinned: 679 moves with legal ends, 20 of them blocked (sampling finds all 20 here).
        assert_eq!((legal, sampled_fail, exact_fail), (679, 20, 20));
    }
}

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
//! Two entries share one sweep: [`body_move_failure`] finds the earliest failure and its
//! cause (what the rule reports), [`translation_legal`] only the verdict, stopping at the
//! first condition that fails (what the strict move generator asks, and what the rule asks
//! first).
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
//! `t = n/d` all coordinates are scaled by `d` and the tests run in exact integers.
//!
//! Magnitudes: coordinates are doubled and taken relative to the body's lower-left corner
//! at the start, and obstacles are clipped to the move's surroundings, so every coordinate
//! is at most `M = 4 R + 6` in size for a reach of `R` cells (feet within `2R + 1`, the
//! displacement within `4R`, the clip margin 2). Quantities are then below `8 M^2`, roots
//! and mediants have denominators below `32 M^2`, scaled coordinates below `32 M^3` and the
//! products of the tests below `2^13 M^6`: inside `i64` up to `M = 322` (reach 79, above the
//! caps' 64), far inside `i128`, which the rule uses.

use crate::model::geometry::{
    centre, corner, orient, rect_corners, segment_enters_open_rect, segments_intersect, Exact,
    Segment, P2, V2,
};
use crate::model::physical::leg_below_boom_min;
use crate::model::statics::positively_span;
use crate::model::CORNER_OFFSETS;
use crate::{Cell, Config, Env, Limb, MotionCause};
use std::ops::{Div, Neg, Rem};

/// The exact integer a sweep runs in: `i128` for the rule, `i64` for the strict move
/// generator (see the magnitudes above).
pub(crate) trait SweepInt:
    Exact + From<i64> + Into<i128> + Neg<Output = Self> + Div<Output = Self> + Rem<Output = Self>
{
}

impl<T> SweepInt for T where
    T: Exact + From<i64> + Into<i128> + Neg<Output = T> + Div<Output = T> + Rem<Output = T>
{
}

fn wide<T: SweepInt>(p: P2) -> V2<T> {
    p.map(T::from)
}

/// A rational parameter `n / d` with `d > 0`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Param<T> {
    n: T,
    d: T,
}

impl<T: SweepInt> Param<T> {
    fn zero() -> Self {
        Param {
            n: T::zero(),
            d: T::from(1),
        }
    }
    fn one() -> Self {
        Param {
            n: T::from(1),
            d: T::from(1),
        }
    }
    fn less(self, o: Self) -> bool {
        self.n * o.d < o.n * self.d
    }
    fn mediant(self, o: Self) -> Self {
        Param {
            n: self.n + o.n,
            d: self.d + o.d,
        }
    }
}

/// One body move, doubled, relative to the body's lower-left corner at the start: the
/// displacement and the fixed feet.
pub(crate) struct BodyMove<T> {
    delta: V2<T>,
    feet: [V2<T>; 4],
    /// Obstacles that can be touched at all (index in the world, doubled corners clipped
    /// to the move's surroundings).
    obstacles: Vec<(usize, V2<T>, V2<T>)>,
}

/// The configuration at parameter `n/d`, every coordinate scaled by `d`.
struct Scene<T> {
    body: V2<T>,
    side: T,
    shoulders: [V2<T>; 4],
    feet: [V2<T>; 4],
    scale: T,
}

/// One condition of the rule, whose failure names one [`MotionCause`].
#[derive(Clone, Copy, Debug)]
enum Condition {
    /// Leg `i` enters the open body square.
    LegThroughBody(usize),
    /// Legs `i < j` intersect.
    LegsCross(usize, usize),
    /// The body square enters obstacle `k` (an index into `BodyMove::obstacles`).
    BodyThroughObstacle(usize),
    /// Leg `i` enters obstacle `k`: `(k, i)`.
    LegThroughObstacle(usize, usize),
    /// The legs no longer span the plane positively.
    Tension,
}

impl Condition {
    fn cause<T>(self, mv: &BodyMove<T>) -> MotionCause {
        match self {
            Condition::LegThroughBody(i) => MotionCause::LegThroughBody {
                foot: Limb::foot(i),
            },
            Condition::LegsCross(i, j) => MotionCause::LegsCross {
                a: Limb::foot(i),
                b: Limb::foot(j),
            },
            Condition::BodyThroughObstacle(k) => MotionCause::BodyThroughObstacle {
                obstacle: mv.obstacles[k].0,
            },
            Condition::LegThroughObstacle(k, i) => MotionCause::LegThroughObstacle {
                foot: Limb::foot(i),
                obstacle: mv.obstacles[k].0,
            },
            Condition::Tension => MotionCause::NoTensionEquilibrium,
        }
    }

    /// Appends the affine quantities whose signs decide the condition.
    fn quantities<T: SweepInt>(self, mv: &BodyMove<T>, s: &Scene<T>, out: &mut Vec<T>) {
        let (a, f) = (&s.shoulders, &s.feet);
        match self {
            Condition::LegThroughBody(i) => out.extend_from_slice((f[i] - a[i]).as_slice()),
            Condition::LegsCross(i, j) => {
                out.push(orient(a[i], f[i], a[j]));
                out.push(orient(a[i], f[i], f[j]));
                out.push(orient(a[j], f[j], a[i]));
                out.push(orient(a[j], f[j], f[i]));
            }
            Condition::BodyThroughObstacle(k) => {
                let (lo, hi) = mv.obstacle(k, s);
                for k in 0..2 {
                    out.push(s.body[k] - hi[k]);
                    out.push(s.body[k] + s.side - lo[k]);
                }
            }
            Condition::LegThroughObstacle(k, i) => {
                let (lo, hi) = mv.obstacle(k, s);
                for k in 0..2 {
                    out.push(a[i][k] - lo[k]);
                    out.push(a[i][k] - hi[k]);
                }
                for c in rect_corners(lo, hi) {
                    out.push(orient(a[i], f[i], c));
                }
            }
            Condition::Tension => {
                for i in 0..4 {
                    for j in i + 1..4 {
                        out.push((f[i] - a[i]).perp(&(f[j] - a[j])));
                    }
                }
            }
        }
    }

    /// Appends the quantities that matter only when one of [`Self::quantities`] vanishes
    /// all along the move: collinear legs, whose overlap tests compare coordinates.
    fn degenerate<T: SweepInt>(self, s: &Scene<T>, out: &mut Vec<T>) {
        if let Condition::LegsCross(i, j) = self {
            let (a, f) = (&s.shoulders, &s.feet);
            for d in [f[i] - a[j], f[j] - a[i], f[i] - a[i], f[j] - a[j]] {
                out.extend_from_slice(d.as_slice());
            }
        }
    }

    /// Whether the condition fails in the scene.
    fn bad<T: SweepInt>(self, mv: &BodyMove<T>, s: &Scene<T>) -> bool {
        let (a, f) = (&s.shoulders, &s.feet);
        match self {
            Condition::LegThroughBody(i) => {
                // A leg enters the open body square exactly when it leaves its corner
                // pointing strictly inwards along both axes.
                let (ox, oy) = CORNER_OFFSETS[i];
                let u = f[i] - a[i];
                let zero = T::zero();
                let inward_x = if ox == 0 { u[0] > zero } else { u[0] < zero };
                let inward_y = if oy == 0 { u[1] > zero } else { u[1] < zero };
                inward_x && inward_y
            }
            Condition::LegsCross(i, j) => {
                segments_intersect(Segment::new(a[i], f[i]), Segment::new(a[j], f[j]))
            }
            Condition::BodyThroughObstacle(k) => {
                let (lo, hi) = mv.obstacle(k, s);
                (0..2).all(|k| s.body[k] < hi[k] && s.body[k] + s.side > lo[k])
            }
            Condition::LegThroughObstacle(k, i) => {
                let (lo, hi) = mv.obstacle(k, s);
                segment_enters_open_rect(Segment::new(a[i], f[i]), lo, hi)
            }
            Condition::Tension => !positively_span(&[0, 1, 2, 3].map(|i| f[i] - a[i])),
        }
    }
}

/// The quantities and roots of one condition (buffers reused across conditions).
struct Work<T> {
    q0: Vec<T>,
    q1: Vec<T>,
    roots: Vec<Param<T>>,
}

impl<T: SweepInt> BodyMove<T> {
    /// The move of the body of `from` to `to` in `env`'s world.
    fn new(env: &Env, from: &Config, to: Cell) -> Self {
        let obstacles = env.world().obstacles.iter().map(|o| (o.lo2(), o.hi2()));
        Self::between(
            corner(from.body),
            from.feet.map(centre),
            corner(to),
            obstacles,
        )
    }

    /// The move of the body's lower-left corner from `b0` to `b1` with the feet's centres
    /// at `feet`, among `obstacles` (lower and upper corners, in the world's order), all
    /// doubled.
    fn between(b0: P2, feet: [P2; 4], b1: P2, obstacles: impl Iterator<Item = (P2, P2)>) -> Self {
        let delta = b1 - b0;
        let feet = feet.map(|f| f - b0);
        // Everything swept lies in the closed bounding box of the feet and both body
        // squares. An obstacle's open interior meets that box exactly when its part inside
        // the box grown by 2 does, so obstacles are clipped to the grown box (which also
        // bounds every coordinate by the reach).
        let zero = P2::zeros();
        let (mut lo, mut hi) = (zero.inf(&delta), zero.sup(&delta) + P2::new(2, 2));
        for f in feet {
            lo = lo.inf(&f);
            hi = hi.sup(&f);
        }
        let (lo, hi) = (lo - P2::new(2, 2), hi + P2::new(2, 2));
        let obstacles = obstacles
            .enumerate()
            .filter_map(|(i, (l, h))| {
                let (l, h) = ((l - b0).sup(&lo), (h - b0).inf(&hi));
                (l.x < h.x && l.y < h.y).then(|| (i, wide(l), wide(h)))
            })
            .collect();
        Self {
            delta: wide(delta),
            feet: feet.map(wide),
            obstacles,
        }
    }

    fn scene(&self, t: Param<T>) -> Scene<T> {
        let body = self.delta * t.n;
        let shoulders = CORNER_OFFSETS.map(|(ox, oy)| {
            body + V2::new(T::from(2 * i64::from(ox)), T::from(2 * i64::from(oy))) * t.d
        });
        Scene {
            body,
            side: T::from(2) * t.d,
            shoulders,
            feet: self.feet.map(|f| f * t.d),
            scale: t.d,
        }
    }

    /// Obstacle `k`'s corners scaled like the scene.
    fn obstacle(&self, k: usize, s: &Scene<T>) -> (V2<T>, V2<T>) {
        let (_, lo, hi) = self.obstacles[k];
        (lo * s.scale, hi * s.scale)
    }

    /// Every condition, in the order ties are broken.
    fn conditions(&self) -> impl Iterator<Item = Condition> {
        let n = self.obstacles.len();
        (0..4)
            .map(Condition::LegThroughBody)
            .chain((0..4).flat_map(|i| (i + 1..4).map(move |j| Condition::LegsCross(i, j))))
            .chain((0..n).map(Condition::BodyThroughObstacle))
            .chain((0..n).flat_map(|k| (0..4).map(move |i| Condition::LegThroughObstacle(k, i))))
            .chain(std::iter::once(Condition::Tension))
    }

    /// The conditions that may fail somewhere along the move ([`Self::may_fail`]): the
    /// sweeps decide only these.
    fn pruned(&self) -> impl Iterator<Item = Condition> + '_ {
        let boxes = self.swept_boxes();
        self.conditions().filter(move |&c| self.may_fail(c, &boxes))
    }

    /// The closed bounding boxes (scale 1) of what each leg sweeps, the triangle of its
    /// shoulder's two ends and its foot, and (last) of the body square's two ends: every
    /// intermediate leg and body lies inside its box.
    fn swept_boxes(&self) -> [(V2<T>, V2<T>); 5] {
        let two = T::from(2);
        let hull = |pts: &[V2<T>]| {
            let mut lo = pts[0];
            let mut hi = pts[0];
            for p in &pts[1..] {
                for k in 0..2 {
                    lo[k] = lo[k].min(p[k]);
                    hi[k] = hi[k].max(p[k]);
                }
            }
            (lo, hi)
        };
        let zero = V2::new(T::zero(), T::zero());
        let mut out = [(zero, zero); 5];
        for (i, (ox, oy)) in CORNER_OFFSETS.into_iter().enumerate() {
            let a0 = V2::new(T::from(2 * i64::from(ox)), T::from(2 * i64::from(oy)));
            out[i] = hull(&[a0, a0 + self.delta, self.feet[i]]);
        }
        let corner = V2::new(two, two);
        out[4] = hull(&[zero, corner, self.delta, self.delta + corner]);
        out
    }

    /// Whether condition `c` can fail anywhere along the move: `false` only where the
    /// swept boxes prove it cannot (two legs whose boxes are apart never touch; a leg or
    /// the body whose box stays off an obstacle's open interior never enters it), which
    /// skips its roots without changing any verdict or failure.
    fn may_fail(&self, c: Condition, boxes: &[(V2<T>, V2<T>); 5]) -> bool {
        let apart = |(alo, ahi): (V2<T>, V2<T>), (blo, bhi): (V2<T>, V2<T>)| {
            (0..2).any(|k| ahi[k] < blo[k] || bhi[k] < alo[k])
        };
        let off_open = |(alo, ahi): (V2<T>, V2<T>), k: usize| {
            let (_, lo, hi) = self.obstacles[k];
            (0..2).any(|d| ahi[d] <= lo[d] || alo[d] >= hi[d])
        };
        match c {
            Condition::LegsCross(i, j) => !apart(boxes[i], boxes[j]),
            Condition::BodyThroughObstacle(k) => !off_open(boxes[4], k),
            Condition::LegThroughObstacle(k, i) => !off_open(boxes[i], k),
            Condition::LegThroughBody(_) | Condition::Tension => true,
        }
    }

    /// The earliest parameter in (0, 1) at which condition `c` fails, as the start of the
    /// first bad stretch: a root where it fails there, or the root (or 0) opening an open
    /// interval on which it fails. `ends` are the scenes at 0, 1 and 1/2.
    fn first_bad(&self, c: Condition, ends: &[Scene<T>; 3], w: &mut Work<T>) -> Option<Param<T>> {
        let zero = T::zero();
        w.q0.clear();
        w.q1.clear();
        c.quantities(self, &ends[0], &mut w.q0);
        c.quantities(self, &ends[1], &mut w.q1);
        if w.q0
            .iter()
            .zip(&w.q1)
            .any(|(&a, &b)| a == zero && b == zero)
        {
            c.degenerate(&ends[0], &mut w.q0);
            c.degenerate(&ends[1], &mut w.q1);
        }
        w.roots.clear();
        w.roots
            .extend(w.q0.iter().zip(&w.q1).filter_map(|(&a, &b1)| {
                // a + (b1 - a) t = 0 at t = a / (a - b1).
                let (mut n, mut d) = (a, a - b1);
                if d == zero {
                    return None;
                }
                if d < zero {
                    (n, d) = (-n, -d);
                }
                (n > zero && n < d).then(|| {
                    let g = gcd(n, d);
                    Param { n: n / g, d: d / g }
                })
            }));
        // Reduced fractions: equal values are equal pairs.
        w.roots
            .sort_unstable_by(|x, y| (x.n * y.d).cmp(&(y.n * x.d)));
        w.roots.dedup();
        let mut prev = Param::zero();
        for r in w.roots.iter().copied().chain(std::iter::once(Param::one())) {
            // Most conditions have no root inside the move: their one test is at 1/2.
            let mid = if w.roots.is_empty() {
                None
            } else {
                Some(self.scene(prev.mediant(r)))
            };
            if c.bad(self, mid.as_ref().unwrap_or(&ends[2])) {
                return Some(prev);
            }
            if r != Param::one() && c.bad(self, &self.scene(r)) {
                return Some(r);
            }
            prev = r;
        }
        None
    }

    /// The scenes at 0, 1 and 1/2.
    fn ends(&self) -> [Scene<T>; 3] {
        let half = Param::zero().mediant(Param::one());
        [
            self.scene(Param::zero()),
            self.scene(Param::one()),
            self.scene(half),
        ]
    }

    fn work() -> Work<T> {
        Work {
            q0: Vec::with_capacity(16),
            q1: Vec::with_capacity(16),
            roots: Vec::with_capacity(16),
        }
    }

    /// The first thing wrong with the scene, if any (the whole predicate at once: the tests'
    /// oracle for the sweep).
    #[cfg(test)]
    fn failure(&self, s: &Scene<T>) -> Option<MotionCause> {
        self.conditions()
            .find(|c| c.bad(self, s))
            .map(|c| c.cause(self))
    }

    /// Whether every configuration strictly inside the move is legal.
    fn legal(&self, boom_min: f64) -> bool {
        if (0..4).any(|i| self.too_short(i, boom_min).is_some()) {
            return false;
        }
        let ends = self.ends();
        let mut w = Self::work();
        self.pruned()
            .all(|c| self.first_bad(c, &ends, &mut w).is_none())
    }

    /// The first failure and where its illegal stretch begins.
    fn failure_along(&self, boom_min: f64) -> Option<(Param<T>, MotionCause)> {
        self.failure_over(boom_min, self.pruned())
    }

    /// [`Self::failure_along`] among `conditions` (and the legs' lengths).
    fn failure_over(
        &self,
        boom_min: f64,
        conditions: impl Iterator<Item = Condition>,
    ) -> Option<(Param<T>, MotionCause)> {
        let ends = self.ends();
        let mut w = Self::work();
        let mut best: Option<(Param<T>, MotionCause)> = None;
        for c in conditions {
            if let Some(t) = self.first_bad(c, &ends, &mut w) {
                if best.is_none_or(|(b, _)| t.less(b)) {
                    best = Some((t, c.cause(self)));
                }
            }
        }
        for i in 0..4 {
            if let Some(t) = self.first_too_short(i, boom_min) {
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
        best
    }
}

fn gcd<T: SweepInt>(mut a: T, mut b: T) -> T {
    let zero = T::zero();
    while b != zero {
        (a, b) = (b, a % b);
    }
    if a < zero {
        -a
    } else {
        a
    }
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
    let boom_min = env.robot().motion.boom_min_or_default();
    BodyMove::<i128>::new(env, from, to)
        .failure_along(boom_min)
        .map(|(t, cause)| (cause, t.n, t.d))
}

/// Whether every configuration strictly inside the move of the body of `from` to `to` is
/// legal: the verdict of [`body_move_failure`] without its reason.
pub fn body_move_legal(env: &Env, from: &Config, to: Cell) -> bool {
    let boom_min = env.robot().motion.boom_min_or_default();
    from.body == to || BodyMove::<i128>::new(env, from, to).legal(boom_min)
}

/// [`body_move_legal`] in the scalar `T`, for a move given by the body's lower-left corner
/// `b0` before and `b1` after, the feet's centres and every obstacle's corners (all
/// doubled): what the strict move generator calls, in `i64`, without building a
/// configuration.
pub fn translation_legal<T: SweepInt>(
    b0: P2,
    feet: [P2; 4],
    b1: P2,
    obstacles: impl Iterator<Item = (P2, P2)>,
    boom_min: f64,
) -> bool {
    b0 == b1 || BodyMove::<T>::between(b0, feet, b1, obstacles).legal(boom_min)
}

/// Denominator of the parameter reported for a leg's length: the entry into the short
/// stretch is irrational in general, so it is given as the first multiple of 2^-20 of the
/// move inside it.
const SHORT_DENOM: i64 = 1 << 20;

impl<T: SweepInt> BodyMove<T> {
    /// `(|D|^2, w.D, |w|^2)` of leg `i` when it gets shorter than `boom_min` (cells)
    /// inside the move, in doubled coordinates (`leg_below_boom_min`, the decision the
    /// motion model shares).
    fn too_short(&self, i: usize, boom_min: f64) -> Option<(i128, i128, i128)> {
        let (ox, oy) = CORNER_OFFSETS[i];
        let a0 = V2::new(T::from(2 * i64::from(ox)), T::from(2 * i64::from(oy)));
        let w = (a0 - self.feet[i]).map(Into::<i128>::into);
        let d = self.delta.map(Into::<i128>::into);
        leg_below_boom_min([w[0], w[1]], [d[0], d[1]], boom_min)
    }

    /// Where leg `i` first gets shorter than `boom_min` (cells), if it does inside the
    /// move ([`Self::too_short`]).
    fn first_too_short(&self, i: usize, boom_min: f64) -> Option<Param<T>> {
        let (dd, wd, ww) = self.too_short(i, boom_min)?;
        // The entry root of |w + t D|^2 = limit.
        let limit = 4.0 * boom_min * boom_min;
        let (dd, wd, ww) = (dd as f64, wd as f64, ww as f64);
        let disc = (wd * wd - dd * (ww - limit)).max(0.0);
        let t = ((-wd - disc.sqrt()) / dd).clamp(0.0, 1.0);
        let n = ((t * SHORT_DENOM as f64).ceil() as i64).clamp(1, SHORT_DENOM - 1);
        let g = gcd(n, SHORT_DENOM);
        Some(Param {
            n: T::from(n / g),
            d: T::from(SHORT_DENOM / g),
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
                let mv = BodyMove::<i128>::new(&env, &from, to);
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
            add_obstacles(&mut r, &mut w, body, (1, 2), (-3, 3), (1, 2));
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
            let mv = BodyMove::<i128>::new(&env, &from, to);
            let sampled = (1..64).find(|&k| mv.failure(&mv.scene(Param { n: k, d: 64 })).is_some());
            let exact = body_move_failure(&env, &from, to);
            exact_fail += usize::from(exact.is_some());
            // Both verdict-only entries, in both scalars, agree with the failure.
            assert_eq!(body_move_legal(&env, &from, to), exact.is_none());
            let obstacles = env.world().obstacles.iter().map(|o| (o.lo2(), o.hi2()));
            let (feet, b0, b1) = (from.feet.map(centre), corner(from.body), corner(to));
            let boom_min = env.robot().motion.boom_min_or_default();
            assert_eq!(
                translation_legal::<i64>(b0, feet, b1, obstacles, boom_min),
                exact.is_none()
            );
            if let Some(k) = sampled {
                sampled_fail += 1;
                let (_, n, d) = exact.unwrap_or_else(|| panic!("{from} -> {to}"));
                assert!(n * 64 <= k * d, "{from} -> {to}");
            }
        }
        // Pinned: 679 moves with legal ends, 20 of them blocked (sampling finds all 20 here).
        assert_eq!((legal, sampled_fail, exact_fail), (679, 20, 20));
    }

    /// Adds `count` random obstacles (a range) to `w`, each with its lower-left corner
    /// within `spread` of `body` in x and y and sides `sides` cells more.
    fn add_obstacles(
        r: &mut reach_bench::rng::SplitMix64,
        w: &mut crate::World,
        body: Cell,
        count: (i64, i64),
        spread: (i64, i64),
        sides: (i64, i64),
    ) {
        for _ in 0..r.range(count.0, count.1) {
            let x = body.x + r.range(spread.0, spread.1) as i32;
            let y = body.y + r.range(spread.0, spread.1) as i32;
            let (sx, sy) = (
                r.range(sides.0, sides.1) as i32,
                r.range(sides.0, sides.1) as i32,
            );
            w.obstacles
                .push(crate::Rect::new(Cell::new(x, y), Cell::new(x + sx, y + sy)));
        }
    }

    #[test]
    fn skipping_conditions_the_swept_boxes_rule_out_changes_no_failure() {
        // 20,000 random body moves (SplitMix64, seed 9), ends legal or not, feet stretched
        // outwards from the default stance or anywhere within 5 cells (half each), one to
        // three obstacles near the body: the earliest failure over the conditions the
        // boxes leave equals the one over every condition, and a skipped condition is bad
        // at none of 65 points of the move (its ends included).
        let mut r = reach_bench::rng::SplitMix64::new(9);
        let (mut kept, mut all, mut failing) = (0usize, 0usize, 0usize);
        for _ in 0..20_000 {
            let mut w = crate::World::empty(20, 20);
            let body = Cell::new(r.range(6, 13) as i32, r.range(6, 13) as i32);
            add_obstacles(&mut r, &mut w, body, (1, 3), (-6, 5), (0, 3));
            let env = Env::new(w, crate::Robot::new(5.0));
            let mut from = Config::default_stance(body);
            let stretched = r.range(0, 1) == 0;
            for (i, foot) in from.feet.iter_mut().enumerate() {
                let (ox, oy) = crate::model::STANCE_OFFSETS[i];
                *foot = if stretched {
                    foot.offset(ox * r.range(0, 3) as i32, oy * r.range(0, 3) as i32)
                } else {
                    body.offset(r.range(-5, 5) as i32, r.range(-5, 5) as i32)
                };
            }
            let to = body.offset(r.range(-5, 5) as i32, r.range(-5, 5) as i32);
            if to == body {
                continue;
            }
            let mv = BodyMove::<i128>::new(&env, &from, to);
            kept += mv.pruned().count();
            all += mv.conditions().count();
            let pruned = mv.failure_along(0.5);
            failing += usize::from(pruned.is_some());
            assert_eq!(
                pruned,
                mv.failure_over(0.5, mv.conditions()),
                "{from} -> {to}"
            );
            let boxes = mv.swept_boxes();
            for c in mv.conditions().filter(|&c| !mv.may_fail(c, &boxes)) {
                for k in 0..=64 {
                    assert!(
                        !c.bad(&mv, &mv.scene(Param { n: k, d: 64 })),
                        "{from} -> {to}"
                    );
                }
            }
        }
        // Pinned: the boxes leave 77% of the conditions here; 18,938 moves fail somewhere.
        assert_eq!((kept, all, failing), (233_096, 303_341, 18_938));
    }
}

//! Exact planar geometry in doubled coordinates, the one geometry every rule is decided in.
//!
//! Every point the model needs (cell corners, cell centres, the body's centre lines) lies on
//! the half-integer lattice, so doubling every coordinate makes them integers and every
//! predicate here (orientation, segment intersection, containment) exact: no float
//! tolerances, no epsilon. A cell `(x, y)` has doubled centre `(2x+1, 2y+1)` and doubled
//! corners `(2x, 2y)` .. `(2x+2, 2y+2)`.
//!
//! The predicates are generic over the integer scalar ([`Exact`]): the state rules run them
//! on `i64` vectors of a configuration, the body-translation sweep
//! ([`BodyTranslation`](crate::rules::BodyTranslation)) on `i128` vectors scaled to a
//! rational point of a move. One algorithm for both, on nalgebra's vectors: `perp` is the
//! orientation test, `dot` the direction test, and points move by vector arithmetic.

use super::config::CORNER_OFFSETS;
use super::{Cell, Config};
use nalgebra::{ClosedAddAssign, ClosedMulAssign, ClosedSubAssign, Scalar, Vector2};
use num_traits::Zero;
use std::cmp::Ordering;

/// An exact integer scalar the predicates run in (`i64`, `i128`).
pub trait Exact:
    Scalar + Copy + Ord + Zero + ClosedAddAssign + ClosedSubAssign + ClosedMulAssign
{
}

impl<T> Exact for T where
    T: Scalar + Copy + Ord + Zero + ClosedAddAssign + ClosedSubAssign + ClosedMulAssign
{
}

/// A point or vector in doubled coordinates (each coordinate is twice the real one).
pub type V2<T> = Vector2<T>;

/// A point of a configuration in doubled coordinates.
pub type P2 = V2<i64>;

/// A closed segment between two doubled points.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Segment<T: Exact = i64> {
    /// One end.
    pub a: V2<T>,
    /// The other end.
    pub b: V2<T>,
}

impl<T: Exact> Segment<T> {
    /// The segment from `a` to `b`.
    pub fn new(a: V2<T>, b: V2<T>) -> Self {
        Self { a, b }
    }

    /// The direction `b - a`.
    pub fn direction(&self) -> V2<T> {
        self.b - self.a
    }
}

/// Doubled centre of a cell.
pub fn centre(c: Cell) -> P2 {
    P2::new(2 * i64::from(c.x) + 1, 2 * i64::from(c.y) + 1)
}

/// Doubled corner point `(x, y)` of a cell (its lower-left corner).
pub fn corner(c: Cell) -> P2 {
    P2::new(2 * i64::from(c.x), 2 * i64::from(c.y))
}

/// Doubled body corner where foot `i` (0..4) attaches.
pub fn shoulder(body: Cell, i: usize) -> P2 {
    let (ox, oy) = CORNER_OFFSETS[i];
    corner(body.offset(ox, oy))
}

/// Leg `i` of a configuration: from its body corner to the centre of its foot cell.
pub fn leg(cfg: &Config, i: usize) -> Segment {
    Segment::new(shoulder(cfg.body, i), centre(cfg.feet[i]))
}

/// The two centre lines of a body cell (horizontal, then vertical), the "plus" that any leg
/// crossing the body square must meet.
pub fn body_plus(body: Cell) -> [Segment; 2] {
    let lo = corner(body);
    [
        Segment::new(lo + P2::new(0, 1), lo + P2::new(2, 1)),
        Segment::new(lo + P2::new(1, 0), lo + P2::new(1, 2)),
    ]
}

/// Twice the signed area of the triangle `(a, b, c)`: positive when counter-clockwise.
pub fn orient<T: Exact>(a: V2<T>, b: V2<T>, c: V2<T>) -> T {
    (b - a).perp(&(c - a))
}

fn sign<T: Exact>(x: T) -> Ordering {
    x.cmp(&T::zero())
}

/// Whether `p` lies in the closed bounding box of `a` and `b`.
fn in_box<T: Exact>(a: V2<T>, b: V2<T>, p: V2<T>) -> bool {
    (0..2).all(|k| p[k] >= a[k].min(b[k]) && p[k] <= a[k].max(b[k]))
}

/// Whether two closed segments share at least one point (touching counts, as in shapely's
/// `intersects`, which the reference implementation uses).
pub fn segments_intersect<T: Exact>(s: Segment<T>, t: Segment<T>) -> bool {
    use Ordering::{Equal, Greater, Less};
    let d1 = sign(orient(t.a, t.b, s.a));
    let d2 = sign(orient(t.a, t.b, s.b));
    let d3 = sign(orient(s.a, s.b, t.a));
    let d4 = sign(orient(s.a, s.b, t.b));
    let opposite = |x: Ordering, y: Ordering| matches!((x, y), (Less, Greater) | (Greater, Less));
    if opposite(d1, d2) && opposite(d3, d4) {
        return true;
    }
    (d1 == Equal && in_box(t.a, t.b, s.a))
        || (d2 == Equal && in_box(t.a, t.b, s.b))
        || (d3 == Equal && in_box(s.a, s.b, t.a))
        || (d4 == Equal && in_box(s.a, s.b, t.b))
}

/// The four corners of the rectangle `lo..hi`, counter-clockwise from `lo`.
pub fn rect_corners<T: Exact>(lo: V2<T>, hi: V2<T>) -> [V2<T>; 4] {
    [lo, V2::new(hi.x, lo.y), hi, V2::new(lo.x, hi.y)]
}

/// Whether a closed segment passes through the open interior of an axis-aligned rectangle
/// given by doubled corners `lo` and `hi` (touching an edge or corner does not count).
///
/// Separating axes: a closed convex polygon misses an open one exactly when one of their
/// edge normals weakly separates them; here the two box axes and the segment's normal. The
/// test reads only the signs of coordinate differences and of the orientations of the
/// segment against the box corners, which is what lets the body-translation sweep decide it
/// along a whole move.
pub fn segment_enters_open_rect<T: Exact>(s: Segment<T>, lo: V2<T>, hi: V2<T>) -> bool {
    for k in 0..2 {
        if s.a[k].max(s.b[k]) <= lo[k] || s.a[k].min(s.b[k]) >= hi[k] {
            return false;
        }
    }
    let o = rect_corners(lo, hi).map(|c| sign(orient(s.a, s.b, c)));
    !(o.iter().all(|&x| x != Ordering::Less) || o.iter().all(|&x| x != Ordering::Greater))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn seg(ax: i64, ay: i64, bx: i64, by: i64) -> Segment {
        Segment::new(P2::new(ax, ay), P2::new(bx, by))
    }

    #[test]
    fn crossing_touching_and_disjoint_segments() {
        assert!(segments_intersect(seg(0, 0, 4, 4), seg(0, 4, 4, 0)));
        assert!(
            segments_intersect(seg(0, 0, 2, 2), seg(2, 2, 4, 0)),
            "shared end point"
        );
        assert!(
            segments_intersect(seg(0, 0, 4, 0), seg(2, 0, 6, 0)),
            "collinear overlap"
        );
        assert!(
            segments_intersect(seg(0, 0, 4, 0), seg(2, 0, 2, 3)),
            "T junction"
        );
        assert!(
            !segments_intersect(seg(0, 0, 4, 0), seg(5, 0, 6, 0)),
            "collinear apart"
        );
        assert!(
            !segments_intersect(seg(0, 0, 4, 4), seg(0, 1, 3, 4)),
            "parallel"
        );
        assert!(!segments_intersect(seg(0, 0, 1, 1), seg(3, 0, 2, 1)));
    }

    #[test]
    fn open_rectangle_entry() {
        let (lo, hi) = (P2::new(0, 0), P2::new(4, 4));
        assert!(segment_enters_open_rect(seg(-2, 2, 6, 2), lo, hi));
        assert!(segment_enters_open_rect(seg(1, 1, 2, 2), lo, hi), "inside");
        assert!(
            !segment_enters_open_rect(seg(-2, 0, 6, 0), lo, hi),
            "along an edge"
        );
        assert!(
            !segment_enters_open_rect(seg(-2, 2, 2, 6), lo, hi),
            "through a corner"
        );
        assert!(
            !segment_enters_open_rect(seg(-2, -2, -1, 6), lo, hi),
            "outside"
        );
        assert!(
            !segment_enters_open_rect(seg(4, 2, 8, 2), lo, hi),
            "starts on an edge, leaves"
        );
        assert!(
            segment_enters_open_rect(seg(4, 2, 2, 2), lo, hi),
            "starts on an edge, enters"
        );
    }

    /// Liang-Barsky clipping against the open box in exact rationals: an independent way
    /// to decide [`segment_enters_open_rect`], kept as the test's oracle.
    fn clips_open_rect(s: Segment, lo: P2, hi: P2) -> bool {
        let d = s.b - s.a;
        let (mut t0n, mut t0d) = (0i64, 1i64);
        let (mut t1n, mut t1d) = (1i64, 1i64);
        for axis in 0..2 {
            let (p0, dp, l, h) = (s.a[axis], d[axis], lo[axis], hi[axis]);
            if dp == 0 {
                if p0 <= l || p0 >= h {
                    return false;
                }
                continue;
            }
            let (mut en, mut ex) = ((l - p0, dp), (h - p0, dp));
            if dp < 0 {
                std::mem::swap(&mut en, &mut ex);
            }
            let norm = |(n, d): (i64, i64)| if d < 0 { (-n, -d) } else { (n, d) };
            let (en_n, en_d) = norm(en);
            let (ex_n, ex_d) = norm(ex);
            if en_n * t0d > t0n * en_d {
                (t0n, t0d) = (en_n, en_d);
            }
            if ex_n * t1d < t1n * ex_d {
                (t1n, t1d) = (ex_n, ex_d);
            }
        }
        t0n * t1d < t1n * t0d
    }

    #[test]
    fn open_rect_test_agrees_with_clipping_on_every_lattice_segment() {
        // Every segment between lattice points of a small window against one box.
        let (lo, hi) = (P2::new(2, 2), P2::new(6, 4));
        let pts: Vec<P2> = (0..9)
            .flat_map(|x| (0..7).map(move |y| P2::new(x, y)))
            .collect();
        let mut entered = 0;
        for &a in &pts {
            for &b in &pts {
                if a == b {
                    continue;
                }
                let s = Segment::new(a, b);
                let expect = clips_open_rect(s, lo, hi);
                assert_eq!(segment_enters_open_rect(s, lo, hi), expect, "{a:?} {b:?}");
                let wide = Segment::new(a.map(i128::from), b.map(i128::from));
                assert_eq!(
                    segment_enters_open_rect(wide, lo.map(i128::from), hi.map(i128::from)),
                    expect
                );
                entered += usize::from(expect);
            }
        }
        assert!(entered > 100);
    }
}

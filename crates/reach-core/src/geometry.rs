//! Exact planar geometry in doubled coordinates.
//!
//! Every point the model needs (cell corners, cell centres, the body's centre lines) lies on
//! the half-integer lattice, so doubling every coordinate makes them integers and every
//! predicate here (orientation, segment intersection, containment) exact: no float
//! tolerances, no epsilon. A cell `(x, y)` has doubled centre `(2x+1, 2y+1)` and doubled
//! corners `(2x, 2y)` .. `(2x+2, 2y+2)`.

use crate::config::CORNER_OFFSETS;
use crate::{Cell, Config};
use nalgebra::Vector2;

/// A point in doubled coordinates (each coordinate is twice the real one).
pub type P2 = Vector2<i64>;

/// A closed segment between two doubled points.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Segment {
    /// One end.
    pub a: P2,
    /// The other end.
    pub b: P2,
}

impl Segment {
    /// The segment from `a` to `b`.
    pub fn new(a: P2, b: P2) -> Self {
        Self { a, b }
    }
}

/// Doubled centre of a cell.
pub fn centre(c: Cell) -> P2 {
    P2::new(2 * i64::from(c.x) + 1, 2 * i64::from(c.y) + 1)
}

/// Doubled body corner where foot `i` (0..4) attaches.
pub fn shoulder(body: Cell, i: usize) -> P2 {
    let (ox, oy) = CORNER_OFFSETS[i];
    P2::new(2 * i64::from(body.x + ox), 2 * i64::from(body.y + oy))
}

/// Leg `i` of a configuration: from its body corner to the centre of its foot cell.
pub fn leg(cfg: &Config, i: usize) -> Segment {
    Segment::new(shoulder(cfg.body, i), centre(cfg.feet[i]))
}

/// The two centre lines of a body cell (horizontal, then vertical), the "plus" that any leg
/// crossing the body square must meet.
pub fn body_plus(body: Cell) -> [Segment; 2] {
    let x = 2 * i64::from(body.x);
    let y = 2 * i64::from(body.y);
    [
        Segment::new(P2::new(x, y + 1), P2::new(x + 2, y + 1)),
        Segment::new(P2::new(x + 1, y), P2::new(x + 1, y + 2)),
    ]
}

/// Twice the signed area of the triangle `(a, b, c)`: positive when counter-clockwise.
pub fn orient(a: P2, b: P2, c: P2) -> i64 {
    let ab = b - a;
    let ac = c - a;
    ab.x * ac.y - ab.y * ac.x
}

fn on_segment_box(a: P2, b: P2, p: P2) -> bool {
    p.x >= a.x.min(b.x) && p.x <= a.x.max(b.x) && p.y >= a.y.min(b.y) && p.y <= a.y.max(b.y)
}

/// Whether two closed segments share at least one point (touching counts, as in shapely's
/// `intersects`, which the reference implementation uses).
pub fn segments_intersect(s: Segment, t: Segment) -> bool {
    let d1 = orient(t.a, t.b, s.a);
    let d2 = orient(t.a, t.b, s.b);
    let d3 = orient(s.a, s.b, t.a);
    let d4 = orient(s.a, s.b, t.b);
    if ((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0)) {
        return true;
    }
    (d1 == 0 && on_segment_box(t.a, t.b, s.a))
        || (d2 == 0 && on_segment_box(t.a, t.b, s.b))
        || (d3 == 0 && on_segment_box(s.a, s.b, t.a))
        || (d4 == 0 && on_segment_box(s.a, s.b, t.b))
}

/// Whether a closed segment passes through the open interior of an axis-aligned rectangle
/// given by doubled corners `lo` and `hi` (touching an edge or corner does not count).
pub fn segment_enters_open_rect(s: Segment, lo: P2, hi: P2) -> bool {
    // Liang-Barsky clipping against the open box, in exact rationals: parameter t in [0, 1]
    // as a fraction num/den kept with positive denominators.
    let d = s.b - s.a;
    // Interval (t0, t1) of parameters strictly inside, as fractions; start with [0, 1].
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
        // Entering and leaving parameters for this slab: (l - p0)/dp and (h - p0)/dp.
        let (mut en, mut ex) = ((l - p0, dp), (h - p0, dp));
        if dp < 0 {
            std::mem::swap(&mut en, &mut ex);
        }
        let norm = |(n, d): (i64, i64)| if d < 0 { (-n, -d) } else { (n, d) };
        let (en_n, en_d) = norm(en);
        let (ex_n, ex_d) = norm(ex);
        if en_n * t0d > t0n * en_d {
            t0n = en_n;
            t0d = en_d;
        }
        if ex_n * t1d < t1n * ex_d {
            t1n = ex_n;
            t1d = ex_d;
        }
    }
    // Non-empty open overlap of the segment's parameter range with the open slabs.
    t0n * t1d < t1n * t0d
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
}

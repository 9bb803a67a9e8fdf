//! Continuous geometry of the booms: lengths and angles at any body position.
//!
//! Coordinates are cells. The body's position is its cell's lower-left corner (`[x, y]`,
//! equal to the body cell at rest); boom `i` runs from the body corner
//! [`CORNER_OFFSETS`]`[i]` to the centre of its foot cell, as the legs of the grid model do.

use super::angle::{atan2, wrap};
use crate::model::CORNER_OFFSETS;
use crate::{Cell, Config};
use std::f64::consts::PI;

/// A point or vector in cells.
pub type V2 = [f64; 2];

/// The body position of a body cell.
pub fn body_point(c: Cell) -> V2 {
    [f64::from(c.x), f64::from(c.y)]
}

/// The centre of a foot cell.
pub fn foot_point(c: Cell) -> V2 {
    [f64::from(c.x) + 0.5, f64::from(c.y) + 0.5]
}

/// Boom `i`'s shoulder (body corner) for the body at `body`.
pub fn shoulder(body: V2, i: usize) -> V2 {
    let (ox, oy) = CORNER_OFFSETS[i];
    [body[0] + f64::from(ox), body[1] + f64::from(oy)]
}

/// Length and angle of a boom whose tip is at `tip`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Polar {
    /// Length (cells).
    pub length: f64,
    /// Angle from the +x axis, counter-clockwise, in `(-pi, pi]` (rad).
    pub angle: f64,
}

/// The polar coordinates of the vector `v`.
pub fn polar(v: V2) -> Polar {
    Polar {
        length: (v[0] * v[0] + v[1] * v[1]).sqrt(),
        angle: atan2(v[1], v[0]),
    }
}

/// Boom `i` of a configuration at rest.
pub fn boom(cfg: &Config, i: usize) -> Polar {
    leg(body_point(cfg.body), cfg.feet[i], i)
}

/// Boom `i` with the body at `body` and the foot on `foot`.
pub fn leg(body: V2, foot: Cell, i: usize) -> Polar {
    let s = shoulder(body, i);
    let f = foot_point(foot);
    polar([f[0] - s[0], f[1] - s[1]])
}

/// The unit vector of boom `i` (shoulder to foot), for the tension balance.
pub fn unit(body: V2, foot: Cell, i: usize) -> V2 {
    let s = shoulder(body, i);
    let f = foot_point(foot);
    let d = [f[0] - s[0], f[1] - s[1]];
    let n = (d[0] * d[0] + d[1] * d[1]).sqrt();
    [d[0] / n, d[1] / n]
}

/// The direction from corner `i` into the body square (the middle of the quadrant a boom
/// can never point into): corner (0,1) looks down-right, and so on.
fn into_body(i: usize) -> f64 {
    let (ox, oy) = CORNER_OFFSETS[i];
    let dx = if ox == 0 { 1.0 } else { -1.0 };
    let dy = if oy == 0 { 1.0 } else { -1.0 };
    atan2(dy, dx)
}

/// The signed swivel (rad) that turns boom `i` from angle `from` to angle `to` without
/// sweeping through the body square: of the two arcs, the one that does not contain the
/// direction into the body. Legal legs never point into the body square, so the other arc
/// avoids the whole quadrant.
pub fn swivel(i: usize, from: f64, to: f64) -> f64 {
    let ccw = (to - from).rem_euclid(2.0 * PI);
    if ccw == 0.0 {
        return 0.0;
    }
    let body = (into_body(i) - from).rem_euclid(2.0 * PI);
    if body < ccw {
        ccw - 2.0 * PI
    } else {
        ccw
    }
}

/// The angle reached after swivelling by `delta` from `from`, wrapped to `(-pi, pi]`.
pub fn turned(from: f64, delta: f64) -> f64 {
    wrap(from + delta)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_4;

    #[test]
    fn default_stance_booms() {
        let c = Config::default_stance(Cell::new(5, 5));
        for i in 0..4 {
            let b = boom(&c, i);
            assert!((b.length - std::f64::consts::FRAC_1_SQRT_2).abs() < 1e-15);
        }
        assert!((boom(&c, 0).angle - 3.0 * FRAC_PI_4).abs() < 1e-15);
        assert!((boom(&c, 3).angle + FRAC_PI_4).abs() < 1e-15);
    }

    #[test]
    fn swivel_goes_around_the_outside() {
        // Boom 1 (top-left corner) from pointing right-up (45 deg) to pointing down-left
        // (-135 deg): the short way (clockwise through -45 deg) would cut the body, so it
        // turns counter-clockwise by 180 degrees through "up" and "left".
        let d = swivel(0, FRAC_PI_4, -3.0 * FRAC_PI_4);
        assert!((d - PI).abs() < 1e-15, "{d}");
        // Boom 4 (bottom-right) from down-left (-135) to up-right (45): through -45 (down-
        // right, outside), not through 135 (into the body).
        let d = swivel(3, -3.0 * FRAC_PI_4, FRAC_PI_4);
        assert!((d - PI).abs() < 1e-15, "{d}");
        // A small turn the short way.
        let d = swivel(1, 0.5, 0.7);
        assert!((d - 0.2).abs() < 1e-15);
        assert_eq!(swivel(2, 1.0, 1.0), 0.0);
    }
}

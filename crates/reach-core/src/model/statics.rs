//! Statics of the body: when can the legs' tensions hold it in equilibrium?
//!
//! # The force model
//! Each boom can only pull: leg `i` applies a force `t_i * u_i` with tension `t_i >= 0` along
//! its direction `u_i`, from its body corner (the shoulder) to the centre of its foot cell.
//! The booms are pinned at both ends (a swivel at the shoulder and one at the gripper), so
//! each carries force along its own line only.
//!
//! We balance **forces only**, as a point force balance on the leg directions: the sum
//! `sum t_i u_i` must vanish. The forces act at four different corners of the rigid body
//! square, so they also exert a moment about its centre; we do not demand that it vanish.
//! The grid model has no body orientation (the paper: "we are not yet considering angular
//! orientations of the body"), so we take the body's orientation to be held by the shoulder
//! actuators, which point the booms, rather than by the tensions. A full rigid-body (wrench)
//! balance would be a stricter rule: it is recorded as a known limitation in the tests of
//! `tension_equilibrium`.
//!
//! # The two conditions
//! - **Held under tension** (all legs pulling, every `t_i > 0`): the directions *positively
//!   span* the plane. Equivalently no closed half-plane through the origin holds them all,
//!   or: sorted by angle, no gap between neighbouring directions reaches 180 degrees.
//!   (Positive spanning, not merely `sum t_i u_i = 0` with `t > 0`, so that two opposed legs
//!   alone, which cannot resist a sideways push, do not count.)
//! - **Can be held** (some legs may go slack, `t_i >= 0`, not all zero): the origin lies in
//!   the convex hull of the directions. Equivalently no open half-plane holds them all: no
//!   angular gap exceeds 180 degrees.
//!
//! Both are decided with exact integer cross (`perp`) and dot products of the (doubled)
//! direction vectors, in the model's one geometry ([`super::geometry`]), no angles and no float tolerances: a set fails to positively span exactly when
//! one of its vectors `a` has every other vector on one closed side of it (all
//! `cross(a, b) >= 0`, or all `<= 0`); it lies in an open half-plane exactly when one `a`
//! has every `b` strictly to its left or pointing the same way as `a`.

use super::geometry::{leg, Exact, V2};
use super::Config;

/// A direction vector in exact integer coordinates (doubled, possibly further scaled).
pub type Dir<T = i64> = V2<T>;

/// The direction of leg `i` of a configuration: shoulder to foot-cell centre, doubled.
pub fn leg_direction(cfg: &Config, i: usize) -> Dir {
    leg(cfg, i).direction()
}

/// The four leg directions of a configuration.
pub fn leg_directions(cfg: &Config) -> [Dir; 4] {
    [0, 1, 2, 3].map(|i| leg_direction(cfg, i))
}

/// Whether the directions positively span the plane: positive tensions along all of them
/// can balance (the body is held with every leg pulling). A zero vector never helps.
#[inline]
pub fn positively_span<T: Exact>(dirs: &[Dir<T>]) -> bool {
    let zero = T::zero();
    // Fewer than three vectors never span the plane positively.
    dirs.len() >= 3
        && dirs.iter().all(|a| {
            // Branch-free: the move generator runs this on every candidate stance.
            let (mut left, mut right) = (false, false);
            for b in dirs {
                let c = a.perp(b);
                left |= c > zero;
                right |= c < zero;
            }
            left && right
        })
}

/// Whether non-negative tensions, not all zero, along the directions can balance: the
/// origin lies in their convex hull (no angular gap exceeds 180 degrees).
#[inline]
pub fn admit_equilibrium<T: Exact>(dirs: &[Dir<T>]) -> bool {
    let zero = T::zero();
    if dirs.iter().any(|d| d.x == zero && d.y == zero) {
        return true;
    }
    // They lie in an open half-plane exactly when some `a` sees every `b` strictly to its
    // left or along itself.
    let in_open_half_plane = dirs.iter().any(|a| {
        dirs.iter().all(|b| {
            let c = a.perp(b);
            c > zero || (c == zero && a.dot(b) > zero)
        })
    });
    !dirs.is_empty() && !in_open_half_plane
}

#[cfg(test)]
mod tests {
    use super::*;

    fn d(x: i64, y: i64) -> Dir {
        Dir::new(x, y)
    }

    #[test]
    fn default_stance_directions_span_but_any_three_only_balance() {
        let all = [d(-1, 1), d(1, 1), d(-1, -1), d(1, -1)];
        assert!(positively_span(&all));
        assert!(admit_equilibrium(&all));
        for lifted in 0..4 {
            let three: Vec<Dir> = (0..4).filter(|&i| i != lifted).map(|i| all[i]).collect();
            assert!(!positively_span(&three), "a gap of exactly 180 degrees");
            assert!(admit_equilibrium(&three), "the two opposed legs balance");
        }
    }

    #[test]
    fn half_planes() {
        // All in the upper half-plane: neither.
        let up = [d(1, 1), d(-1, 1), d(3, 1)];
        assert!(!positively_span(&up));
        assert!(!admit_equilibrium(&up));
        // Three at 120 degrees (approximately): both.
        let tri = [d(2, 0), d(-1, 2), d(-1, -2)];
        assert!(positively_span(&tri));
        assert!(admit_equilibrium(&tri));
        // Two opposed: balance, but do not span.
        let line = [d(1, 3), d(-1, -3)];
        assert!(!positively_span(&line));
        assert!(admit_equilibrium(&line));
        // Two the same way: nothing.
        let same = [d(1, 3), d(2, 6)];
        assert!(!admit_equilibrium(&same));
        assert!(!admit_equilibrium::<i64>(&[]));
        assert!(!positively_span(&[d(0, 0), d(1, 0), d(-1, 1), d(-1, -1)]));
    }
}

//! Motion rule (strict): a body move is a straight translation that stays legal throughout,
//! decided exactly along the whole move ([`sweep`]).

mod sweep;

use super::{MotionConstraint, Violation, ViolationKind};
use crate::{Cell, Config, Env, Limb};
use sweep::body_move_failure;

/// A body move translates the body in a straight line with the feet fixed; every
/// intermediate configuration keeps the legs uncrossed and out of the body square, the body
/// square and the legs out of obstacle interiors, and the body held by positive tensions.
/// Decided exactly, not sampled (the module's `sweep`). Foot moves are not judged here: a
/// foot move retracts its boom, swivels and extends it, so only its end configuration and
/// the [`SupportWhileLifted`](super::SupportWhileLifted) rule matter.
#[derive(Clone, Copy, Debug, Default)]
pub struct BodyTranslation;

impl MotionConstraint for BodyTranslation {
    fn name(&self) -> &'static str {
        "body_translation"
    }
    fn rule(&self) -> &'static str {
        "every configuration along a body move (a straight translation, feet fixed) keeps legs uncrossed, legs and body clear of obstacles and the body in tension"
    }
    fn check_motion(
        &self,
        env: &Env,
        from: &Config,
        limb: Limb,
        to: Cell,
    ) -> Result<(), Violation> {
        if limb != Limb::Body {
            return Ok(());
        }
        match body_move_failure(env, from, to) {
            None => Ok(()),
            Some((cause, n, d)) => {
                // n / d lies in (0, 1): the permille fits.
                let at_permille = u32::try_from(n * 1000 / d).unwrap_or(999);
                Err(Violation::new(
                    self.name(),
                    ViolationKind::MotionBlocked {
                        limb,
                        at_permille,
                        cause,
                    },
                ))
            }
        }
    }
    /// Foot moves always pass. Two body translations in a row may go around an obstacle
    /// corner (or keep the body in tension) where the straight one does not.
    fn merges_repeated_moves(&self, limb: Limb) -> bool {
        limb != Limb::Body
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{MotionCause, Profile, Rect, Robot, World};

    type Corners = ((i32, i32), (i32, i32));

    fn env(size: i32, reach: f64, obstacles: &[Corners]) -> Env {
        let mut w = World::empty(size, size);
        w.obstacles = obstacles
            .iter()
            .map(|&(a, b)| Rect::new(Cell::from(a), Cell::from(b)))
            .collect();
        Env::new(w, Robot { max_reach: reach })
    }

    fn cfg(feet: [(i32, i32); 4], body: (i32, i32)) -> Config {
        Config::new(feet.map(Cell::from), Cell::from(body))
    }

    /// Checks that both ends are strict-legal and returns the motion verdict.
    fn verdict(env: &Env, from: Config, to: (i32, i32)) -> Result<(), Violation> {
        let strict = Profile::strict();
        let to = Cell::from(to);
        assert!(strict.is_legal(env, &from), "start {from}");
        assert!(strict.is_legal(env, &from.with(Limb::Body, to)), "end");
        BodyTranslation.check_motion(env, &from, Limb::Body, to)
    }

    fn cause(v: Violation) -> (MotionCause, u32) {
        match v.kind {
            ViolationKind::MotionBlocked {
                cause, at_permille, ..
            } => (cause, at_permille),
            other => panic!("not a motion violation: {other:?}"),
        }
    }

    #[test]
    fn a_plain_move_is_legal_and_foot_moves_are_not_judged() {
        let e = env(14, 5.0, &[]);
        let from = cfg([(3, 9), (9, 9), (3, 3), (9, 3)], (6, 6));
        assert!(verdict(&e, from, (7, 6)).is_ok());
        assert!(verdict(&e, from, (6, 7)).is_ok());
        assert!(verdict(&e, from, (5, 6)).is_ok());
        assert!(BodyTranslation
            .check_motion(&e, &from, Limb::Foot1, Cell::new(2, 9))
            .is_ok());
    }

    #[test]
    fn body_cutting_an_obstacle_corner() {
        // Body (5, 6) to (6, 7) diagonally past the corner (6, 7) of the 1x1 obstacle
        // (6, 6)-(7, 7): both end squares only touch it, the moving square overlaps it from
        // the first instant (the report gives where the illegal stretch begins) to half-way.
        let e = env(14, 3.0, &[((6, 6), (7, 7))]);
        let from = cfg([(3, 7), (7, 8), (4, 5), (7, 5)], (5, 6));
        let v = verdict(&e, from, (6, 7)).unwrap_err();
        assert_eq!(v.rule, "body_translation");
        assert_eq!(
            cause(v),
            (MotionCause::BodyThroughObstacle { obstacle: 0 }, 0)
        );
        assert_eq!(
            v.to_string(),
            "rule `body_translation`: moving body passes through an illegal configuration at 0.000 of the move: the body passes through obstacle #0"
        );
    }

    #[test]
    fn leg_sweeping_over_an_obstacle() {
        // The body slides right from (5, 10) to (8, 10) above foot3 at (6, 5): foot3's leg
        // touches the obstacle's corners (6, 7) at the start and (7, 7) at the end, and
        // sweeps through the obstacle in between.
        let e = env(16, 6.0, &[((6, 7), (7, 8))]);
        let from = cfg([(3, 13), (10, 13), (6, 5), (10, 7)], (5, 10));
        let (c, _) = cause(verdict(&e, from, (8, 10)).unwrap_err());
        assert_eq!(
            c,
            MotionCause::LegThroughObstacle {
                foot: Limb::Foot3,
                obstacle: 0
            }
        );
    }

    #[test]
    fn leg_crossing_the_moving_body() {
        let e = env(14, 4.0, &[]);
        let from = cfg([(2, 6), (5, 9), (5, 6), (7, 5)], (6, 6));
        let (c, at) = cause(verdict(&e, from, (4, 7)).unwrap_err());
        assert_eq!(c, MotionCause::LegThroughBody { foot: Limb::Foot3 });
        // The leg enters the body square from a quarter of the way on.
        assert_eq!(at, 250);
    }

    #[test]
    fn tension_lost_half_way() {
        // Legal at both ends, but half-way (body at (5.5, 6.5)) every leg pulls into one
        // half-plane.
        let e = env(14, 4.0, &[]);
        let from = cfg([(2, 6), (4, 9), (5, 6), (8, 5)], (6, 6));
        let (c, at) = cause(verdict(&e, from, (5, 7)).unwrap_err());
        assert_eq!((c, at), (MotionCause::NoTensionEquilibrium, 500));
    }
}

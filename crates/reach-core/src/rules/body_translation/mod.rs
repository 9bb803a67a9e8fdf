//! Motion rule (strict): a body move is a straight translation that stays legal throughout,
//! decided exactly along the whole move ([`sweep`]).

mod sweep;

use super::load::Loading;
use super::{MotionConstraint, Violation, ViolationKind};
use crate::{Cell, Config, Env, Limb, MotionCause};
pub(crate) use sweep::translation_legal;
use sweep::{body_move_failure, body_move_legal};

/// A body move translates the body in a straight line with the feet fixed; every
/// intermediate configuration keeps the legs uncrossed and out of the body square, the body
/// square and the legs out of obstacle interiors, the body held by positive tensions, and
/// every leg at least the robot's fully retracted boom (`robot.boom_min`) long.
/// Decided exactly, not sampled (the module's `sweep`). Foot moves are not judged here: a
/// foot move retracts its boom, swivels and extends it, so only its end configuration and
/// the [`SupportWhileLifted`](super::SupportWhileLifted) rule matter.
///
/// Under a load (the robot's `load`, or a mass) the four legs must also hold, all along
/// the move, the load plus the body's inertia (mass x acceleration, at most `body_accel`
/// either way along the move) with tensions within `[tension_min, tension_max]`: proved by
/// interval bounds on stretches of the move, never sampled (docs/strict.md).
#[derive(Clone, Copy, Debug, Default)]
pub struct BodyTranslation;

impl MotionConstraint for BodyTranslation {
    fn name(&self) -> &'static str {
        "body_translation"
    }
    fn rule(&self) -> &'static str {
        "every configuration along a body move (a straight translation, feet fixed) keeps legs uncrossed, legs and body clear of obstacles, the body in tension and every leg at least boom_min long"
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
        let blocked = |at_permille: u32, cause| {
            Err(Violation::new(
                self.name(),
                ViolationKind::MotionBlocked {
                    limb,
                    at_permille,
                    cause,
                },
            ))
        };
        // The verdict first; the earliest failure and its cause only for a refusal.
        let failure = if body_move_legal(env, from, to) {
            None
        } else {
            body_move_failure(env, from, to)
        };
        if let Some((cause, n, d)) = failure {
            // n / d lies in (0, 1): the permille fits.
            return blocked(u32::try_from(n * 1000 / d).unwrap_or(999), cause);
        }
        if let Some(ld) = Loading::four_booms(env) {
            if let Some((s, limit)) = ld.body_move_failure(from, to) {
                // s lies in [0, 1]: the permille fits.
                let at = ((s * 1000.0).floor() as u32).min(999);
                return blocked(at, MotionCause::LoadNotHeld { limit });
            }
        }
        Ok(())
    }
    /// Foot moves always pass. Two body translations in a row may go around an obstacle
    /// corner (or keep the body in tension) where the straight one does not.
    fn merges_repeated_moves(&self, limb: Limb) -> bool {
        limb != Limb::Body
    }
    /// Foot moves always pass; a translation's sweep starts where the body stands.
    fn moves_ignore_own_cell(&self, limb: Limb) -> bool {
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
        Env::new(w, Robot::new(reach))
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

    /// `env` with a boom that retracts to `boom_min` cells.
    fn env_with_boom(size: i32, reach: f64, boom_min: f64) -> Env {
        let mut robot = Robot::new(reach);
        robot.motion.boom_min = Some(boom_min);
        Env::new(World::empty(size, size), robot)
    }

    #[test]
    fn leg_crossing_the_moving_body() {
        // Foot3's shoulder passes 0.25 cells from its foot as the leg enters the body: with
        // the default boom_min (0.5) the leg is too short first, so a shorter boom here.
        let e = env_with_boom(14, 4.0, 0.1);
        let from = cfg([(2, 6), (5, 9), (5, 6), (7, 5)], (6, 6));
        let (c, at) = cause(verdict(&e, from, (4, 7)).unwrap_err());
        assert_eq!(c, MotionCause::LegThroughBody { foot: Limb::Foot3 });
        // The leg enters the body square from a quarter of the way on.
        assert_eq!(at, 250);
    }

    #[test]
    fn a_leg_through_its_foot_is_too_short_before_the_tension_is_lost() {
        // Legal at both ends; half-way (body at (5.5, 6.5)) foot3's shoulder passes over the
        // foot's centre, its leg turns round and every leg pulls into one half-plane. Before
        // that the leg is shorter than the boom can retract: from 0.146 of the move with the
        // default boom_min 0.5, from 0.429 with 0.1.
        let from = cfg([(2, 6), (4, 9), (5, 6), (8, 5)], (6, 6));
        let short = MotionCause::BoomTooShort { foot: Limb::Foot3 };
        let e = env(14, 4.0, &[]);
        assert_eq!(cause(verdict(&e, from, (5, 7)).unwrap_err()), (short, 146));
        let e = env_with_boom(14, 4.0, 0.1);
        assert_eq!(cause(verdict(&e, from, (5, 7)).unwrap_err()), (short, 429));
    }

    #[test]
    fn with_no_load_the_tension_ratio_is_bounded_all_along() {
        // Both ends need a tension ratio max t / min t of at least 2.80 and 3.15 (with no
        // load); the middle of the move about 3.8. Booms of 0.4 N to 1.4 N (ratio 3.5)
        // hold both ends but not the whole move; 30 N booms hold it all.
        let from = cfg([(5, 9), (7, 7), (5, 4), (9, 3)], (6, 6));
        let mut robot = Robot::new(5.0);
        robot.motion.tension_max = Some(1.4);
        let e = Env::new(World::empty(14, 14), robot);
        let (c, at) = cause(verdict(&e, from, (6, 7)).unwrap_err());
        assert_eq!(
            c,
            MotionCause::LoadNotHeld {
                limit: crate::rules::HoldLimit::TensionMax
            }
        );
        assert!((100..900).contains(&at), "{at}");
        assert!(verdict(&env(14, 5.0, &[]), from, (6, 7)).is_ok());
    }

    #[test]
    fn a_leg_exactly_boom_min_long_mid_move_is_legal() {
        // Foot4's shoulder passes its foot's centre at exactly 0.5 cells, 0.3 of the way
        // (a strict reach-7 plan's step; the model agrees, `motion::path`'s test).
        let from = cfg([(17, 19), (24, 23), (23, 15), (23, 20)], (23, 22));
        let e = env_with_boom(40, 7.0, 0.5);
        assert!(verdict(&e, from, (20, 18)).is_ok());
        let e = env_with_boom(40, 7.0, 0.5 + 1e-12);
        let short = MotionCause::BoomTooShort { foot: Limb::Foot4 };
        assert_eq!(
            cause(verdict(&e, from, (20, 18)).unwrap_err()),
            (short, 300)
        );
    }

    #[test]
    fn boom_too_short_is_exact_against_dense_sampling() {
        // Every body move of one cell or a diagonal from a stance around (6, 6) with feet
        // within reach 3: the rule says a leg gets shorter than boom_min exactly when dense
        // sampling of the shoulder's path finds a point closer than boom_min to the foot
        // (the minimum is never within 1e-9 of the limit here, so sampling decides too).
        let strict = Profile::strict();
        let mut refused = 0;
        for boom_min in [0.3, 0.5, 0.7] {
            let e = env_with_boom(14, 5.0, boom_min);
            let near: Vec<Cell> = (3..=9)
                .flat_map(|x| (3..=9).map(move |y| Cell::new(x, y)))
                .collect();
            for (k, &f3) in near.iter().enumerate() {
                // A fixed stance with foot3 varying: the others far from the moves.
                let from = Config::new(
                    [Cell::new(3, 9), Cell::new(9, 9), f3, Cell::new(9, 3)],
                    Cell::new(6, 6),
                );
                if !strict.is_legal(&e, &from) {
                    continue;
                }
                for (dx, dy) in [
                    (1, 0),
                    (-1, 0),
                    (0, 1),
                    (0, -1),
                    (1, 1),
                    (-1, -1),
                    (1, -1),
                    (-1, 1),
                ] {
                    let to = Cell::new(6 + dx, 6 + dy);
                    let got = sweep::body_move_failure(&e, &from, to)
                        .is_some_and(|(c, _, _)| matches!(c, MotionCause::BoomTooShort { .. }));
                    let mut shortest = f64::INFINITY;
                    for i in 0..4 {
                        let (ox, oy) = crate::model::CORNER_OFFSETS[i];
                        let f = from.feet[i];
                        let (fx, fy) = (f64::from(f.x) + 0.5, f64::from(f.y) + 0.5);
                        for s in 0..=4096 {
                            let t = f64::from(s) / 4096.0;
                            let sx = 6.0 + f64::from(ox) + t * f64::from(dx);
                            let sy = 6.0 + f64::from(oy) + t * f64::from(dy);
                            shortest = shortest.min(((sx - fx).powi(2) + (sy - fy).powi(2)).sqrt());
                        }
                    }
                    // Another cause may come first; a short leg must never go unseen.
                    if shortest < boom_min - 1e-3 {
                        let any = sweep::body_move_failure(&e, &from, to);
                        assert!(any.is_some(), "{k}: {from} -> {to}: leg {shortest} unseen");
                    }
                    if got {
                        refused += 1;
                        assert!(
                            shortest < boom_min,
                            "{from} -> {to}: {shortest} >= {boom_min}"
                        );
                    }
                }
            }
        }
        assert!(refused >= 5, "only {refused} moves refused for a short leg");
    }
}

//! Motion rule (strict): while a foot is in the air, the other three legs hold the body.

use super::load::Loading;
use super::{MotionConstraint, Violation, ViolationKind};
use crate::model::statics::{admit_equilibrium, leg_direction, Dir};
use crate::{Cell, Config, Env, Limb};

/// While a foot moves (it lets go, swings and grips again) the other three legs alone must
/// admit an equilibrium of the body with non-negative tensions: the origin lies in the
/// convex hull of their directions, i.e. no angular gap between them exceeds 180 degrees.
/// This is the paper's STRIPS precondition for moving a foot, which it left unimplemented.
///
/// Strictly positive spanning is not demanded here: three directions positively span the
/// plane only when every gap is below 180 degrees, and in the default stance the three legs
/// left when any foot lifts have a gap of exactly 180 degrees (two of them point in
/// opposite diagonal directions), so with strict spanning no foot could ever lift from the
/// default stance and the robot could not take a single step. With non-negative tensions
/// the two opposed legs hold the body and the third goes slack for the moment. Body moves
/// are unaffected: all four feet grip then.
///
/// Under a load (the robot's `load`, or a mass) the three legs must hold it with tensions
/// within `[tension_min_stepping, tension_max]` totalling at least the preload
/// (`tension_min`), as the motion model demands from release to grasp. The body is at
/// rest during a foot move and the three legs keep their feet, so their directions and the
/// load are the same at every instant of it: one check of the three-leg stance covers the
/// whole move, whatever the moving boom does (it carries nothing).
#[derive(Clone, Copy, Debug, Default)]
pub struct SupportWhileLifted;

impl MotionConstraint for SupportWhileLifted {
    fn name(&self) -> &'static str {
        "support"
    }
    fn rule(&self) -> &'static str {
        "while a foot is in the air the other three legs hold the body with non-negative tensions"
    }
    fn check_motion(
        &self,
        env: &Env,
        from: &Config,
        limb: Limb,
        _to: Cell,
    ) -> Result<(), Violation> {
        let Some(lifted) = limb.foot_index() else {
            return Ok(());
        };
        if let Some(ld) = Loading::of(env) {
            return ld.hold_lifted(from, lifted).map_err(|limit| {
                let kind = ViolationKind::LoadNotHeld {
                    lifted: Some(limb),
                    limit,
                    load_cn: ld.load_cn(),
                };
                Violation::new(self.name(), kind)
            });
        }
        let mut dirs: [Dir; 3] = [Dir::zeros(); 3];
        for (slot, i) in (0..4).filter(|&i| i != lifted).enumerate() {
            dirs[slot] = leg_direction(from, i);
        }
        if admit_equilibrium(&dirs) {
            Ok(())
        } else {
            Err(Violation::new(
                self.name(),
                ViolationKind::NoSupport { lifted: limb },
            ))
        }
    }
    /// The rule looks only at the three legs that stay put, which are the same for a
    /// foot's first and second move, so the merged move passes too; body moves always pass.
    fn merges_repeated_moves(&self, _limb: Limb) -> bool {
        true
    }
    /// The same three legs (and, under a load, the same load) whatever the lifted foot's
    /// cell; body moves always pass.
    fn moves_ignore_own_cell(&self, _limb: Limb) -> bool {
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::statics::{leg_directions, positively_span};
    use crate::{Robot, World};

    fn env() -> Env {
        Env::new(World::empty(12, 12), Robot::new(5.0))
    }

    #[test]
    fn every_foot_may_lift_from_the_default_stance() {
        let from = Config::default_stance(Cell::new(6, 6));
        for foot in Limb::FEET {
            let to = from.get(foot).offset(0, 1);
            assert!(SupportWhileLifted
                .check_motion(&env(), &from, foot, to)
                .is_ok());
        }
    }

    #[test]
    fn strict_spanning_would_pin_the_default_stance() {
        // The claim in the docs: with strictly positive spanning demanded of the three legs
        // left, no foot of the default stance could ever lift.
        let from = Config::default_stance(Cell::new(6, 6));
        let dirs = leg_directions(&from);
        for lifted in 0..4 {
            let three: Vec<_> = (0..4).filter(|&i| i != lifted).map(|i| dirs[i]).collect();
            assert!(!positively_span(&three), "foot{} lifted", lifted + 1);
        }
    }

    #[test]
    fn lifting_the_only_leg_pulling_one_way_is_refused() {
        // All feet in the body's row (legal under strict): foot1 is the only leg pulling
        // down-left; without it foot2 (down-right), foot3 (up-left) and foot4 (up-right)
        // leave a gap of more than 180 degrees.
        let from = Config::new(
            [
                Cell::new(3, 6),
                Cell::new(9, 6),
                Cell::new(4, 6),
                Cell::new(7, 6),
            ],
            Cell::new(6, 6),
        );
        assert!(crate::Profile::strict().is_legal(&env(), &from));
        let v = SupportWhileLifted
            .check_motion(&env(), &from, Limb::Foot1, Cell::new(3, 7))
            .unwrap_err();
        assert_eq!(
            v.kind,
            ViolationKind::NoSupport {
                lifted: Limb::Foot1
            }
        );
        assert_eq!(
            v.to_string(),
            "rule `support`: while foot1 is lifted the other three legs cannot hold the body"
        );
        // Lifting foot3 or foot4 is fine there.
        for foot in [Limb::Foot3, Limb::Foot4] {
            let to = from.get(foot).offset(0, -1);
            assert!(SupportWhileLifted
                .check_motion(&env(), &from, foot, to)
                .is_ok());
        }
        // Body moves are not judged by this rule.
        assert!(SupportWhileLifted
            .check_motion(&env(), &from, Limb::Body, Cell::new(6, 7))
            .is_ok());
    }
}

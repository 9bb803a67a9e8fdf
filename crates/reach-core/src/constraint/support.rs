//! Motion rule (strict): while a foot is in the air, the other three legs hold the body.

use super::{MotionConstraint, Violation, ViolationKind};
use crate::statics::{admit_equilibrium, leg_direction, Dir};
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
        _env: &Env,
        from: &Config,
        limb: Limb,
        _to: Cell,
    ) -> Result<(), Violation> {
        let Some(lifted) = limb.foot_index() else {
            return Ok(());
        };
        let mut dirs: [Dir; 3] = [[0, 0]; 3];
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
}

//! Motion rule (strict): a body move is a straight translation that stays legal throughout.

use super::{MotionConstraint, Violation, ViolationKind};
use crate::sweep::body_move_failure;
use crate::{Cell, Config, Env, Limb};

/// A body move translates the body in a straight line with the feet fixed; every
/// intermediate configuration keeps the legs uncrossed and out of the body square, the body
/// square and the legs out of obstacle interiors, and the body held by positive tensions.
/// Decided exactly, not sampled (see [`crate::sweep`]). Foot moves are not judged here: a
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
}

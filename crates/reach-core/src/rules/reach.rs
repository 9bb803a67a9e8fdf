//! Rule: every foot within boom reach of the body.

use super::{Constraint, Violation, ViolationKind};
use crate::{Config, Env, Limb};

/// Every foot cell lies within Euclidean distance `max_reach` of the body cell
/// (cell coordinates, as the reference code measures it).
#[derive(Clone, Copy, Debug, Default)]
pub struct Reach;

impl Constraint for Reach {
    fn name(&self) -> &'static str {
        "reach"
    }
    fn rule(&self) -> &'static str {
        "every foot cell lies within Euclidean distance max_reach of the body cell"
    }
    fn check(&self, env: &Env, cfg: &Config) -> Result<(), Violation> {
        for (i, &foot) in cfg.feet.iter().enumerate() {
            let dist_sq = foot.dist_sq(cfg.body);
            if dist_sq > env.reach_sq() {
                let kind = ViolationKind::OutOfReach {
                    foot: Limb::foot(i),
                    dist_sq,
                };
                return Err(Violation::new(self.name(), kind));
            }
        }
        Ok(())
    }
}

//! Rule: no two legs intersect.

use super::{Constraint, Violation, ViolationKind};
use crate::model::geometry::{leg, segments_intersect};
use crate::{Config, Env, Limb};

/// No two legs intersect, as closed segments (touching counts).
#[derive(Clone, Copy, Debug, Default)]
pub struct LegsDoNotCross;

impl Constraint for LegsDoNotCross {
    fn name(&self) -> &'static str {
        "legs_do_not_cross"
    }
    fn rule(&self) -> &'static str {
        "no two legs (body corner to foot-cell centre, closed segments) intersect"
    }
    fn check(&self, _env: &Env, cfg: &Config) -> Result<(), Violation> {
        let legs = [leg(cfg, 0), leg(cfg, 1), leg(cfg, 2), leg(cfg, 3)];
        for i in 0..4 {
            for j in i + 1..4 {
                if segments_intersect(legs[i], legs[j]) {
                    let kind = ViolationKind::LegsCross {
                        a: Limb::foot(i),
                        b: Limb::foot(j),
                    };
                    return Err(Violation::new(self.name(), kind));
                }
            }
        }
        Ok(())
    }
}

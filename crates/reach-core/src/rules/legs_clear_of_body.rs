//! Rule: no leg crosses the body square.

use super::{Constraint, Violation, ViolationKind};
use crate::model::geometry::{body_plus, leg, segments_intersect};
use crate::{Config, Env, Limb};

/// No leg meets either centre line of the body cell. A leg leaving its corner away from the
/// body never touches them; one that cuts across the body square must.
#[derive(Clone, Copy, Debug, Default)]
pub struct LegsClearOfBody;

impl Constraint for LegsClearOfBody {
    fn name(&self) -> &'static str {
        "legs_clear_of_body"
    }
    fn rule(&self) -> &'static str {
        "no leg meets either centre line (the plus) of the body cell"
    }
    fn check(&self, _env: &Env, cfg: &Config) -> Result<(), Violation> {
        let plus = body_plus(cfg.body);
        for i in 0..4 {
            let l = leg(cfg, i);
            if plus.iter().any(|&p| segments_intersect(l, p)) {
                let kind = ViolationKind::LegThroughBody {
                    foot: Limb::foot(i),
                };
                return Err(Violation::new(self.name(), kind));
            }
        }
        Ok(())
    }
}

//! Rule: no part on a blocked cell.

use super::{Constraint, Violation, ViolationKind};
use crate::{Config, Env, Limb};

/// No foot and not the body stands on a cell whose centre lies in an obstacle.
#[derive(Clone, Copy, Debug, Default)]
pub struct NotBlocked;

impl Constraint for NotBlocked {
    fn name(&self) -> &'static str {
        "not_blocked"
    }
    fn rule(&self) -> &'static str {
        "no foot and not the body stands on a cell whose centre lies in a (closed) obstacle"
    }
    fn check(&self, env: &Env, cfg: &Config) -> Result<(), Violation> {
        for limb in Limb::ALL {
            let cell = cfg.get(limb);
            if env.blocked(cell) {
                let obstacle = env.blocking_obstacle(cell).unwrap_or(0);
                return Err(Violation::new(
                    self.name(),
                    ViolationKind::Blocked {
                        limb,
                        cell,
                        obstacle,
                    },
                ));
            }
        }
        Ok(())
    }
}

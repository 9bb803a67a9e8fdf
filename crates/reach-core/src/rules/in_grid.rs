//! Rule: every part inside the grid.

use super::{Constraint, Violation, ViolationKind};
use crate::{Config, Env, Limb};

/// Every foot cell and the body cell lie inside the grid.
#[derive(Clone, Copy, Debug, Default)]
pub struct InGrid;

impl Constraint for InGrid {
    fn name(&self) -> &'static str {
        "in_grid"
    }
    fn rule(&self) -> &'static str {
        "every foot cell and the body cell lie inside the grid"
    }
    fn check(&self, env: &Env, cfg: &Config) -> Result<(), Violation> {
        for limb in Limb::ALL {
            let cell = cfg.get(limb);
            if !env.inside(cell) {
                return Err(Violation::new(
                    self.name(),
                    ViolationKind::OutsideGrid { limb, cell },
                ));
            }
        }
        Ok(())
    }
}

//! Rule: the five parts occupy five different cells.

use super::{Constraint, Violation, ViolationKind};
use crate::{Config, Env, Limb};

/// No two of the five parts share a cell (each cell holds one grasp point).
#[derive(Clone, Copy, Debug, Default)]
pub struct DistinctCells;

impl Constraint for DistinctCells {
    fn name(&self) -> &'static str {
        "distinct_cells"
    }
    fn rule(&self) -> &'static str {
        "no two of the five parts (four feet, body) share a cell"
    }
    fn check(&self, _env: &Env, cfg: &Config) -> Result<(), Violation> {
        for i in 0..5 {
            for j in i + 1..5 {
                let (a, b) = (Limb::ALL[i], Limb::ALL[j]);
                if cfg.get(a) == cfg.get(b) {
                    let kind = ViolationKind::SharedCell {
                        a,
                        b,
                        cell: cfg.get(a),
                    };
                    return Err(Violation::new(self.name(), kind));
                }
            }
        }
        Ok(())
    }
}

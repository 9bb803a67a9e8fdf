//! Rule (the paper's tension approximation): body strictly inside the feet's bounding box.

use super::{Constraint, Violation, ViolationKind};
use crate::{Config, Env};

/// The body cell lies strictly inside the bounding box of the four foot cells, in x and in
/// y. The paper's approximation of "all legs can pull the body into equilibrium"; it accepts
/// some configurations with no such equilibrium (the paper's Figure 5a).
#[derive(Clone, Copy, Debug, Default)]
pub struct TensionBox;

impl Constraint for TensionBox {
    fn name(&self) -> &'static str {
        "tension_box"
    }
    fn rule(&self) -> &'static str {
        "the body cell lies strictly inside the bounding box of the foot cells, in x and in y"
    }
    fn check(&self, _env: &Env, cfg: &Config) -> Result<(), Violation> {
        let xs = cfg.feet.map(|f| f.x);
        let ys = cfg.feet.map(|f| f.y);
        for (axis, vals, body) in [('x', xs, cfg.body.x), ('y', ys, cfg.body.y)] {
            let lo = *vals.iter().min().expect("four feet");
            let hi = *vals.iter().max().expect("four feet");
            if !(lo < body && body < hi) {
                let kind = ViolationKind::OutsideFeetBox { axis, body, lo, hi };
                return Err(Violation::new(self.name(), kind));
            }
        }
        Ok(())
    }
}

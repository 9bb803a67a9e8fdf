//! Rule: feet stand only on anchor points, when the world lists them.

use super::{Constraint, Violation, ViolationKind};
use crate::{Config, Env, Limb};

/// Every foot stands on a graspable cell: any cell when the world lists no anchors (the
/// paper's assumption, so the rule is then a no-op), otherwise only a listed anchor cell.
/// The body needs no anchor: it hangs on the legs.
#[derive(Clone, Copy, Debug, Default)]
pub struct OnAnchors;

impl Constraint for OnAnchors {
    fn name(&self) -> &'static str {
        "on_anchors"
    }
    fn rule(&self) -> &'static str {
        "when the world lists anchor points, every foot stands on one"
    }
    fn check(&self, env: &Env, cfg: &Config) -> Result<(), Violation> {
        for (i, &cell) in cfg.feet.iter().enumerate() {
            if !env.graspable(cell) {
                let kind = ViolationKind::NotAnAnchor {
                    foot: Limb::foot(i),
                    cell,
                };
                return Err(Violation::new(self.name(), kind));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Cell, Robot, World};

    #[test]
    fn no_anchor_list_means_every_cell() {
        let env = Env::new(World::empty(10, 10), Robot::new(5.0));
        let cfg = Config::default_stance(Cell::new(5, 5));
        assert!(OnAnchors.check(&env, &cfg).is_ok());
    }

    #[test]
    fn feet_must_stand_on_listed_anchors() {
        let cfg = Config::default_stance(Cell::new(5, 5));
        let mut w = World::empty(10, 10);
        // The body cell (5, 5) needs no anchor.
        w.anchors = Some(cfg.feet.to_vec());
        let env = Env::new(w.clone(), Robot::new(5.0));
        assert!(OnAnchors.check(&env, &cfg).is_ok());
        w.anchors = Some(vec![cfg.feet[0], cfg.feet[1], cfg.feet[3]]);
        let env = Env::new(w, Robot::new(5.0));
        let v = OnAnchors.check(&env, &cfg).unwrap_err();
        assert_eq!(
            v.kind,
            ViolationKind::NotAnAnchor {
                foot: Limb::Foot3,
                cell: Cell::new(4, 4)
            }
        );
        assert_eq!(
            v.to_string(),
            "rule `on_anchors`: foot3 at (4, 4) is not on an anchor point"
        );
    }
}

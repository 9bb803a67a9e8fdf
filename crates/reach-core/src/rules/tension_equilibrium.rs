//! Rule (strict): tension as physics: positive leg tensions hold the body in equilibrium.

use super::load::Loading;
use super::{Constraint, Violation, ViolationKind};
use crate::model::statics::{leg_directions, positively_span};
use crate::{Config, Env};

/// With every boom pulling, the body is in equilibrium: positive tensions along the four leg
/// directions (body corner to foot-cell centre) sum to zero, and the directions positively
/// span the plane so the legs resist a push from any side. This replaces the paper's
/// bounding-box approximation ([`TensionBox`](super::TensionBox)); the force model (forces
/// only, no moment balance) is documented in `model/statics.rs`. Exact integer arithmetic on
/// doubled coordinates.
///
/// Under a load (the robot's `load`, or a mass), the rule is the physical one instead:
/// four tensions within `[tension_min, tension_max]` balance the load (docs/strict.md,
/// "Holding a load"), decided with a safety margin.
#[derive(Clone, Copy, Debug, Default)]
pub struct TensionEquilibrium;

impl Constraint for TensionEquilibrium {
    fn name(&self) -> &'static str {
        "tension_equilibrium"
    }
    fn rule(&self) -> &'static str {
        "positive tensions along the four legs hold the body in equilibrium (the leg directions positively span the plane)"
    }
    fn check(&self, env: &Env, cfg: &Config) -> Result<(), Violation> {
        if let Some(ld) = Loading::of(env) {
            return ld.hold_stance(cfg).map_err(|limit| {
                let kind = ViolationKind::LoadNotHeld {
                    lifted: None,
                    limit,
                    load_cn: ld.load_cn(),
                };
                Violation::new(self.name(), kind)
            });
        }
        let dirs = leg_directions(cfg);
        if !positively_span(&dirs) {
            return Err(Violation::new(
                self.name(),
                ViolationKind::NoTensionEquilibrium,
            ));
        }
        // Force closure is scale-free: the tension limits bound the ratio it may need
        // (decided for the stances the other strict rules allow; up to reach 5 every such
        // stance is held by exhaustion, `rules::load`).
        match Loading::unloaded(env) {
            Some(ld) => ld.hold_directions(&dirs).map_err(|limit| {
                let kind = ViolationKind::LoadNotHeld {
                    lifted: None,
                    limit,
                    load_cn: 0,
                };
                Violation::new(self.name(), kind)
            }),
            None => Ok(()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rules::{Profile, TensionBox, ViolationKind};
    use crate::{Cell, Robot, World};

    fn cfg(feet: [(i32, i32); 4], body: (i32, i32)) -> Config {
        Config::new(feet.map(Cell::from), Cell::from(body))
    }

    fn empty() -> Env {
        Env::new(World::empty(12, 12), Robot::new(5.0))
    }

    #[test]
    fn default_stance_is_in_tension() {
        let c = Config::default_stance(Cell::new(6, 6));
        assert!(TensionEquilibrium.check(&empty(), &c).is_ok());
    }

    #[test]
    fn reference_plan_action_8_has_no_equilibrium() {
        // The reference Python plan for the cluttered scenario, 8th action: inside the
        // feet's bounding box, but every leg points left or down-right: directions
        // (doubled) (-1, 1), (-1, 3), (-1, -7), (1, -7) leave a gap of more than 180
        // degrees, so nothing pulls to the right and up.
        let c = cfg([(4, 11), (5, 12), (4, 6), (6, 6)], (5, 10));
        let env = crate::scenario::Scenario::from_ron(
            include_str!("../../../../scenarios/cluttered.ron"),
            "cluttered.ron",
        )
        .expect("scenario")
        .problem()
        .env;
        assert!(TensionBox.check(&env, &c).is_ok());
        assert!(Profile::paper().is_legal(&env, &c), "the paper accepts it");
        let v = Profile::strict().check(&env, &c).unwrap_err();
        assert_eq!(v.rule, "tension_equilibrium");
        assert_eq!(v.kind, ViolationKind::NoTensionEquilibrium);
        assert_eq!(
            v.to_string(),
            "rule `tension_equilibrium`: no positive leg tensions hold the body in equilibrium"
        );
    }

    #[test]
    fn figure_5a_inside_the_box_but_not_in_tension() {
        // The paper's Figure 5a situation: the body is strictly inside the feet's bounding
        // box (x 5..10, y 5..10 around body (6, 6)), yet all four legs pull into one
        // half-plane (directions between -6 and 98 degrees): nothing pulls left and down.
        let c = cfg([(5, 10), (9, 9), (10, 5), (10, 8)], (6, 6));
        let env = empty();
        assert!(Profile::paper().is_legal(&env, &c), "paper-legal");
        let v = Profile::strict().check(&env, &c).unwrap_err();
        assert_eq!(v.rule, "tension_equilibrium");
    }

    #[test]
    fn in_tension_although_outside_the_box() {
        // All feet in the body's own row: the bounding box is flat, so the paper's rule
        // refuses it, yet the top corners pull down-left and down-right and the bottom
        // corners up-left and up-right: positive tensions balance.
        let c = cfg([(3, 6), (9, 6), (4, 6), (7, 6)], (6, 6));
        let env = empty();
        assert_eq!(
            Profile::paper().check(&env, &c).unwrap_err().rule,
            "tension_box"
        );
        assert!(Profile::strict().is_legal(&env, &c), "strict-legal");
    }

    /// The null vector of four wrenches `(fx, fy, moment)`: the signed 3x3 minors.
    fn wrench_null_vector(c: &Config) -> [i128; 4] {
        let dirs = crate::model::statics::leg_directions(c);
        let centre = crate::model::geometry::centre(c.body);
        let w: Vec<[i128; 3]> = (0..4)
            .map(|i| {
                let s = crate::model::geometry::shoulder(c.body, i);
                let (r, u) = ((s - centre).map(i128::from), dirs[i].map(i128::from));
                [u.x, u.y, r.perp(&u)]
            })
            .collect();
        let det3 = |a: [i128; 3], b: [i128; 3], c: [i128; 3]| {
            a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0])
                + a[2] * (b[0] * c[1] - b[1] * c[0])
        };
        let mut n = [0; 4];
        for (j, slot) in n.iter_mut().enumerate() {
            let cols: Vec<[i128; 3]> = (0..4).filter(|&k| k != j).map(|k| w[k]).collect();
            let sign = if j % 2 == 0 { 1 } else { -1 };
            *slot = sign * det3(cols[0], cols[1], cols[2]);
        }
        n
    }

    #[test]
    fn known_limitation_moments_are_not_balanced() {
        // The rule balances forces only (see `crate::model::statics`). With the moments about the
        // body centre balanced too, one ordinary step would already be illegal: foot2 of
        // the default stance moved from (7, 7) to (8, 9). The only balancing tensions
        // (the null vector of the 3x4 wrench matrix, up to scale) leave foot2 and foot3
        // slack, so no equilibrium with every leg pulling exists; the force rule accepts it.
        let mut c = Config::default_stance(Cell::new(6, 6));
        c.feet[1] = Cell::new(8, 9);
        assert!(Profile::strict().is_legal(&empty(), &c));
        assert_eq!(wrench_null_vector(&c), [4, 0, 0, 4]);
        // Where the wrench balance does hold, the rule agrees: the row example above.
        let row = cfg([(3, 6), (9, 6), (4, 6), (7, 6)], (6, 6));
        assert_eq!(wrench_null_vector(&row), [52, 56, 32, 76]);
    }
}

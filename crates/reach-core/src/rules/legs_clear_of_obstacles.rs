//! Rule (strict): no leg passes through the interior of an obstacle.

use super::{Constraint, Violation, ViolationKind};
use crate::model::geometry::{leg, segment_enters_open_rect};
use crate::{Config, Env, Limb};

/// No leg (body corner to foot-cell centre) passes through the open interior of an obstacle.
/// A boom may touch an obstacle's edge or corner: the reference code never checks legs
/// against obstacles at all, and its cluttered plan has legs touching corners.
#[derive(Clone, Copy, Debug, Default)]
pub struct LegsClearOfObstacles;

impl Constraint for LegsClearOfObstacles {
    fn name(&self) -> &'static str {
        "legs_clear_of_obstacles"
    }
    fn rule(&self) -> &'static str {
        "no leg passes through the interior of an obstacle (touching an edge or corner is fine)"
    }
    fn keeps_legs_clear_of_obstacles(&self) -> bool {
        true
    }
    fn check(&self, env: &Env, cfg: &Config) -> Result<(), Violation> {
        for i in 0..4 {
            let l = leg(cfg, i);
            let hit = env
                .world()
                .obstacles
                .iter()
                .position(|o| segment_enters_open_rect(l, o.lo2(), o.hi2()));
            if let Some(obstacle) = hit {
                let kind = ViolationKind::LegThroughObstacle {
                    foot: Limb::foot(i),
                    obstacle,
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
    use crate::{Cell, Rect, Robot, World};

    fn env(obstacles: Vec<Rect>) -> Env {
        let mut w = World::empty(20, 20);
        w.obstacles = obstacles;
        Env::new(w, Robot::new(5.0))
    }

    fn rect(x0: i32, y0: i32, x1: i32, y1: i32) -> Rect {
        Rect::new(Cell::new(x0, y0), Cell::new(x1, y1))
    }

    #[test]
    fn legs_clear_pass() {
        let cfg = Config::default_stance(Cell::new(10, 10));
        let e = env(vec![rect(0, 0, 5, 5), rect(14, 14, 18, 18)]);
        assert!(LegsClearOfObstacles.check(&e, &cfg).is_ok());
    }

    #[test]
    fn leg_through_an_obstacle_fails() {
        // foot2 far up-right at (14, 14); an obstacle (12,12)-(13,13) sits on its leg, whose
        // doubled line runs from (22, 22) to (29, 29): through the open square (24..26)^2.
        let mut cfg = Config::default_stance(Cell::new(10, 10));
        cfg.feet[1] = Cell::new(14, 14);
        let e = env(vec![rect(0, 0, 2, 2), rect(12, 12, 13, 13)]);
        let v = LegsClearOfObstacles.check(&e, &cfg).unwrap_err();
        assert_eq!(
            v.kind,
            ViolationKind::LegThroughObstacle {
                foot: Limb::Foot2,
                obstacle: 1
            }
        );
        assert_eq!(
            v.to_string(),
            "rule `legs_clear_of_obstacles`: the leg of foot2 passes through obstacle #1"
        );
    }

    #[test]
    fn touching_a_corner_or_edge_is_legal() {
        // foot2's leg from the shoulder (11, 11) to (14.5, 14.5) runs through the point
        // (12, 12) where two obstacles meet corner to corner, entering neither.
        let mut cfg = Config::default_stance(Cell::new(10, 10));
        cfg.feet[1] = Cell::new(14, 14);
        let between = env(vec![rect(12, 10, 14, 12), rect(10, 12, 12, 14)]);
        assert!(LegsClearOfObstacles.check(&between, &cfg).is_ok());
        // An obstacle whose top-left corner is foot2's shoulder (11, 11) and whose left
        // edge holds foot4's shoulder (11, 10); both legs leave it outwards.
        let mut cfg = Config::default_stance(Cell::new(10, 10));
        cfg.feet[3] = Cell::new(10, 6);
        let hugging = env(vec![rect(11, 8, 14, 11)]);
        assert!(LegsClearOfObstacles.check(&hugging, &cfg).is_ok());
        // Moving foot4 under that obstacle puts its leg through it.
        cfg.feet[3] = Cell::new(11, 6);
        assert!(LegsClearOfObstacles.check(&hugging, &cfg).is_err());
    }
}

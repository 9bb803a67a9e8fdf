//! Legal and illegal examples for every rule of the paper profile, including the paper's
//! Figure 4 cases, and the known limitation of its tension approximation (Figure 5a).

use reach_core::rules::*;
use reach_core::{Cell, Config, Env, Limb, Rect, Robot, World};

fn env(w: i32, h: i32, reach: f64) -> Env {
    Env::new(World::empty(w, h), Robot::new(reach))
}

fn cfg(feet: [(i32, i32); 4], body: (i32, i32)) -> Config {
    Config::new(feet.map(Cell::from), Cell::from(body))
}

/// The default stance around (5, 5) on an empty 12x12 grid: legal under every rule.
fn legal() -> (Env, Config) {
    (env(12, 12, 5.0), Config::default_stance(Cell::new(5, 5)))
}

#[test]
fn default_stance_obeys_every_rule() {
    let (e, c) = legal();
    assert_eq!(Profile::paper().violations(&e, &c), vec![]);
    for rule in Profile::paper().state_rules() {
        assert!(
            rule.check(&e, &c).is_ok(),
            "{} rejects the default stance",
            rule.name()
        );
    }
}

#[test]
fn paper_profile_lists_the_seven_rules_in_checking_order() {
    // The paper's seven, plus the anchor rule (a no-op on worlds without anchors).
    let names: Vec<_> = Profile::paper().state_rules().map(|r| r.name()).collect();
    assert_eq!(
        names,
        [
            "in_grid",
            "not_blocked",
            "on_anchors",
            "distinct_cells",
            "reach",
            "tension_box",
            "legs_clear_of_body",
            "legs_do_not_cross"
        ]
    );
    assert!(!Profile::paper().has_motion_rules());
}

#[test]
fn only_strict_keeps_legs_clear_of_obstacles() {
    // The typed query the pattern tables' leg clearance reads (not the rule's name).
    assert!(!Profile::paper().keeps_legs_clear_of_obstacles());
    assert!(Profile::strict().keeps_legs_clear_of_obstacles());
    let only: Vec<_> = Profile::strict()
        .state_rules()
        .filter(|r| r.keeps_legs_clear_of_obstacles())
        .map(|r| r.name())
        .collect();
    assert_eq!(only, ["legs_clear_of_obstacles"]);
}

#[test]
fn in_grid() {
    let e = env(6, 6, 5.0);
    assert!(InGrid
        .check(&e, &Config::default_stance(Cell::new(1, 1)))
        .is_ok());
    let v = InGrid
        .check(&e, &Config::default_stance(Cell::new(5, 2)))
        .unwrap_err();
    assert_eq!(
        v.kind,
        ViolationKind::OutsideGrid {
            limb: Limb::Foot2,
            cell: Cell::new(6, 3)
        }
    );
    assert_eq!(
        v.to_string(),
        "rule `in_grid`: foot2 at (6, 3) is outside the grid"
    );
    let v = InGrid
        .check(&e, &Config::default_stance(Cell::new(0, 3)))
        .unwrap_err();
    assert_eq!(
        v.kind,
        ViolationKind::OutsideGrid {
            limb: Limb::Foot1,
            cell: Cell::new(-1, 4)
        }
    );
}

#[test]
fn not_blocked() {
    let world = World {
        obstacles: vec![Rect::new(Cell::new(6, 4), Cell::new(8, 6))],
        ..World::empty(12, 12)
    };
    let e = Env::new(world, Robot::new(5.0));
    // Foot2 of the stance around (4, 4) is (5, 5): centre (5.5, 5.5) is left of x = 6.
    assert!(NotBlocked
        .check(&e, &Config::default_stance(Cell::new(4, 4)))
        .is_ok());
    // Around (5, 4) foot2 is (6, 5), centre (6.5, 5.5) inside [6,8]x[4,6].
    let v = NotBlocked
        .check(&e, &Config::default_stance(Cell::new(5, 4)))
        .unwrap_err();
    assert_eq!(
        v.kind,
        ViolationKind::Blocked {
            limb: Limb::Foot2,
            cell: Cell::new(6, 5),
            obstacle: 0
        }
    );
    // The body itself on an obstacle cell.
    // Around (7, 5): foot1 (6, 6) has centre y 6.5 above the obstacle; foot3 (6, 4) is the
    // first part inside it.
    let v = NotBlocked
        .check(&e, &Config::default_stance(Cell::new(7, 5)))
        .unwrap_err();
    assert_eq!(
        v.kind,
        ViolationKind::Blocked {
            limb: Limb::Foot3,
            cell: Cell::new(6, 4),
            obstacle: 0
        }
    );
    assert_eq!(
        v.to_string(),
        "rule `not_blocked`: foot3 at (6, 4) stands on obstacle #0"
    );
}

#[test]
fn blocked_cells_use_the_closed_rectangle_of_centres() {
    let r = Rect::new(Cell::new(2, 2), Cell::new(4, 3));
    assert!(r.blocks(Cell::new(2, 2)));
    assert!(r.blocks(Cell::new(3, 2)));
    assert!(!r.blocks(Cell::new(4, 2)), "centre 4.5 is right of 4");
    assert!(!r.blocks(Cell::new(2, 3)), "centre 3.5 is above 3");
    assert!(!r.blocks(Cell::new(1, 2)));
}

#[test]
fn distinct_cells_figure_4b() {
    let (e, _) = legal();
    // Figure 4(b): two feet on one square.
    let c = cfg([(4, 6), (4, 6), (4, 4), (6, 4)], (5, 5));
    let v = DistinctCells.check(&e, &c).unwrap_err();
    assert_eq!(
        v.kind,
        ViolationKind::SharedCell {
            a: Limb::Foot1,
            b: Limb::Foot2,
            cell: Cell::new(4, 6)
        }
    );
    // A foot on the body's cell.
    let c = cfg([(4, 6), (6, 6), (4, 4), (5, 5)], (5, 5));
    let v = DistinctCells.check(&e, &c).unwrap_err();
    assert_eq!(
        v.kind,
        ViolationKind::SharedCell {
            a: Limb::Foot4,
            b: Limb::Body,
            cell: Cell::new(5, 5)
        }
    );
    assert!(DistinctCells
        .check(&e, &cfg([(4, 6), (6, 6), (4, 4), (6, 4)], (5, 5)))
        .is_ok());
}

#[test]
fn reach_figure_4a() {
    // Figure 4(a) uses booms of two cells.
    let e = env(12, 12, 2.0);
    assert!(
        Reach
            .check(&e, &cfg([(3, 7), (7, 7), (4, 4), (6, 4)], (5, 5)))
            .is_err(),
        "distance 2.83 > 2"
    );
    let ok = cfg([(3, 5), (7, 5), (5, 3), (6, 4)], (5, 5)); // distance exactly 2 is within reach
    assert!(Reach.check(&e, &ok).is_ok());
    let far = cfg([(3, 5), (8, 5), (5, 3), (6, 4)], (5, 5));
    let v = Reach.check(&e, &far).unwrap_err();
    assert_eq!(
        v.kind,
        ViolationKind::OutOfReach {
            foot: Limb::Foot2,
            dist_sq: 9
        }
    );
    assert_eq!(
        v.to_string(),
        "rule `reach`: foot2 is 3.00 cells from the body, beyond max_reach"
    );
}

#[test]
fn reach_is_exact_for_fractional_booms() {
    // 2.5^2 = 6.25: (2, 1) at distance sqrt 5 is in, (2, 2) at sqrt 8 is out.
    let e = env(12, 12, 2.5);
    assert!(Reach
        .check(&e, &cfg([(3, 6), (7, 6), (4, 4), (6, 4)], (5, 5)))
        .is_ok());
    assert!(Reach
        .check(&e, &cfg([(3, 7), (7, 6), (4, 4), (6, 4)], (5, 5)))
        .is_err());
}

#[test]
fn tension_box_figure_4d() {
    let (e, c) = legal();
    assert!(TensionBox.check(&e, &c).is_ok());
    // Figure 4(d): all feet on one side of the body.
    let one_side = cfg([(7, 7), (8, 6), (7, 3), (8, 4)], (5, 5));
    let v = TensionBox.check(&e, &one_side).unwrap_err();
    assert_eq!(
        v.kind,
        ViolationKind::OutsideFeetBox {
            axis: 'x',
            body: 5,
            lo: 7,
            hi: 8
        }
    );
    // On the box edge is not strictly inside.
    let edge = cfg([(5, 7), (7, 7), (5, 3), (7, 3)], (5, 5));
    assert!(matches!(
        TensionBox.check(&e, &edge).unwrap_err().kind,
        ViolationKind::OutsideFeetBox { axis: 'x', .. }
    ));
    let flat = cfg([(3, 5), (7, 6), (3, 6), (7, 5)], (5, 5));
    assert!(matches!(
        TensionBox.check(&e, &flat).unwrap_err().kind,
        ViolationKind::OutsideFeetBox { axis: 'y', .. }
    ));
}

/// Whether leg directions positively span the plane (no angular gap of 180 degrees or
/// more): a slow float reference for the claim below, independent of the library.
fn positively_spanning(cfg: &Config) -> bool {
    let corners = [(0.0, 1.0), (1.0, 1.0), (0.0, 0.0), (1.0, 0.0)];
    let mut angles: Vec<f64> = (0..4)
        .map(|i| {
            let sx = f64::from(cfg.body.x) + corners[i].0;
            let sy = f64::from(cfg.body.y) + corners[i].1;
            let (fx, fy) = (
                f64::from(cfg.feet[i].x) + 0.5,
                f64::from(cfg.feet[i].y) + 0.5,
            );
            (fy - sy).atan2(fx - sx)
        })
        .collect();
    angles.sort_by(f64::total_cmp);
    let mut gaps: Vec<f64> = angles.windows(2).map(|w| w[1] - w[0]).collect();
    gaps.push(angles[0] + std::f64::consts::TAU - angles[3]);
    gaps.iter().all(|&g| g < std::f64::consts::PI - 1e-9)
}

/// The paper's Figure 5a: the body inside the feet's bounding box, yet no positive leg
/// tensions hold it. The paper profile accepts such configurations: a known limitation of
/// its tension approximation (the strict profile's tension model rejects them). The case
/// is the one the reference code itself reaches at its 8th action on the cluttered map.
#[test]
fn known_limitation_figure_5a_passes_the_bounding_box_rule() {
    let e = env(40, 40, 5.0);
    let c = cfg([(4, 11), (5, 12), (4, 6), (6, 6)], (5, 10));
    assert!(TensionBox.check(&e, &c).is_ok());
    assert!(
        Profile::paper().is_legal(&e, &c),
        "the paper profile accepts it"
    );
    // Leg directions: (-0.5, 0.5), (-0.5, 1.5), (-0.5, -3.5), (0.5, -3.5): nothing pulls
    // right and up, so no positive combination balances them.
    assert!(!positively_spanning(&c));
    // The default stance, by contrast, is held.
    assert!(positively_spanning(&Config::default_stance(Cell::new(
        5, 5
    ))));
}

#[test]
fn legs_clear_of_body() {
    let (e, c) = legal();
    assert!(LegsClearOfBody.check(&e, &c).is_ok());
    // Foot1 (top-left corner) reaching to the lower right cuts across the body square.
    let across = cfg([(7, 3), (7, 7), (3, 3), (7, 5)], (5, 5));
    let v = LegsClearOfBody.check(&e, &across).unwrap_err();
    assert_eq!(v.kind, ViolationKind::LegThroughBody { foot: Limb::Foot1 });
    // A foot straight right of the top-right corner runs along the top edge: clear.
    assert!(LegsClearOfBody
        .check(&e, &cfg([(3, 6), (8, 6), (3, 3), (7, 3)], (5, 5)))
        .is_ok());
}

#[test]
fn legs_do_not_cross_figure_4c() {
    let (e, _) = legal();
    // Foot1 (top-left) and foot2 (top-right) swapped sides: their legs cross above the body.
    let crossed = cfg([(7, 7), (3, 7), (3, 3), (7, 3)], (5, 5));
    let v = LegsDoNotCross.check(&e, &crossed).unwrap_err();
    assert_eq!(
        v.kind,
        ViolationKind::LegsCross {
            a: Limb::Foot1,
            b: Limb::Foot2
        }
    );
    assert_eq!(
        v.to_string(),
        "rule `legs_do_not_cross`: the legs of foot1 and foot2 intersect"
    );
    // Touching counts: foot2's leg from (6, 6) towards (1.5, 7.5) passes exactly through
    // foot1's foot centre (4.5, 6.5), one third of the way.
    let touching = cfg([(4, 6), (1, 7), (3, 3), (7, 3)], (5, 5));
    assert_eq!(
        LegsDoNotCross.check(&e, &touching).unwrap_err().kind,
        ViolationKind::LegsCross {
            a: Limb::Foot1,
            b: Limb::Foot2
        }
    );
    // One cell higher it passes above foot1's leg without touching it.
    let near_miss = cfg([(4, 6), (1, 8), (3, 3), (7, 3)], (5, 5));
    assert!(LegsDoNotCross.check(&e, &near_miss).is_ok());
}

#[test]
fn violations_lists_every_broken_rule_once() {
    let e = env(12, 12, 2.0);
    let c = cfg([(9, 9), (9, 9), (4, 4), (6, 4)], (5, 5));
    let rules: Vec<_> = Profile::paper()
        .violations(&e, &c)
        .iter()
        .map(|v| v.rule)
        .collect();
    assert_eq!(rules, ["distinct_cells", "reach", "legs_do_not_cross"]);
}

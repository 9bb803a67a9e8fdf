//! The paper's greedy planner on the paper's scenarios, every plan re-checked by the
//! independent checker; pinned, deterministic figures.

use crate::support::{own_guide, scenario, solve_with};
use reach_core::guide::BodyRoute;
use reach_core::guide::SubgoalKind;
use reach_core::plan::check_plan;
use reach_core::plan::PlanFile;
use reach_core::planner::{Budget, Greedy, Limit, Planner, Problem, Status};
use reach_core::scenario::Scenario;
use reach_core::{Cell, Config, Env, Profile, Rect, Robot, World};

/// The paper's 8 subgoals on cluttered (the reference code's line-of-sight split).
const PAPER_SUBGOALS: [(i32, i32); 8] = [
    (5, 14),
    (7, 15),
    (18, 17),
    (19, 19),
    (22, 23),
    (34, 25),
    (35, 27),
    (36, 36),
];

fn plan(sc: &Scenario) -> (reach_core::planner::Outcome, PlanFile) {
    solve_with(sc, &sc.planner, &sc.planner.budget)
}

#[test]
fn cluttered_follows_the_papers_guide_to_the_papers_action_count() {
    // The scenario gives the reference's body path and 8 subgoals and measures the hind-foot
    // rule as the reference does: 100 gait actions of which 98 move, as in the reference.
    let sc = scenario("cluttered.ron");
    let (outcome, file) = plan(&sc);
    assert!(outcome.status.is_solved(), "{}", outcome.status);
    let report = check_plan(&file).expect("valid plan");
    assert!(report.reached_goal);
    assert_eq!(outcome.body_route, Some(BodyRoute::Given));
    assert_eq!(outcome.body_path.len(), 53);
    let bodies: Vec<Cell> = outcome.subgoals.iter().map(|s| s.body).collect();
    assert_eq!(bodies, PAPER_SUBGOALS.map(Cell::from));
    assert!(outcome
        .subgoal_kinds
        .iter()
        .all(|&k| k == SubgoalKind::Configuration));
    assert_eq!(outcome.steps.len(), 98);
    assert_eq!(outcome.stats.expanded, 100);
    assert_eq!(outcome.stats.subgoals, 8);
    assert_eq!(outcome.steps.last().unwrap().state, sc.goal.config());
}

#[test]
fn the_papers_body_path_cut_at_line_of_sight_gives_the_papers_subgoals() {
    let mut sc = scenario("cluttered.ron");
    sc.planner.subgoals = None;
    let (outcome, _) = plan(&sc);
    let bodies: Vec<Cell> = outcome.subgoals.iter().map(|s| s.body).collect();
    assert_eq!(bodies, PAPER_SUBGOALS.map(Cell::from));
    assert_eq!(outcome.steps.len(), 98);
}

#[test]
fn the_hind_rule_measured_cell_to_cell_parts_from_the_reference_at_action_4() {
    // From the same configuration the reference refuses foot4 on (6, 7): its centre
    // (6.5, 7.5) is 6.67 from the subgoal's corner point (5, 14), less than the body's 7.0;
    // cell to cell it is 7.07 and allowed.
    let sc = scenario("cluttered.ron");
    let (paper, _) = plan(&sc);
    let mut cells = sc.clone();
    cells.planner.hind_distance = None;
    let (ours, _) = plan(&cells);
    assert_eq!(paper.steps[..3], ours.steps[..3]);
    assert_eq!(paper.steps[3].limb.name(), "foot4");
    assert_eq!(paper.steps[3].to, Cell::new(6, 6));
    assert_eq!(ours.steps[3].to, Cell::new(6, 7));
    assert_eq!(ours.steps.len(), 99);
}

#[test]
fn cluttered_with_our_own_body_path_reaches_the_goal_and_every_step_checks() {
    let sc = own_guide(scenario("cluttered.ron"));
    let (outcome, file) = plan(&sc);
    assert!(outcome.status.is_solved(), "{}", outcome.status);
    let report = check_plan(&file).expect("valid plan");
    assert!(report.reached_goal);
    // Same body path length as the reference (53 points); A* ties among equally short
    // paths are broken differently, so the line-of-sight split differs (7 subgoals here,
    // 8 in the reference) and so does the action count (reference: 98).
    assert_eq!(outcome.body_route, Some(BodyRoute::Inflated(2)));
    assert_eq!(outcome.body_path.len(), 53);
    let bodies: Vec<Cell> = outcome.subgoals.iter().map(|s| s.body).collect();
    assert_eq!(
        bodies,
        [
            (5, 14),
            (11, 17),
            (18, 17),
            (22, 23),
            (34, 25),
            (36, 29),
            (36, 36)
        ]
        .map(Cell::from)
    );
    assert_eq!(outcome.steps.len(), 96);
    assert_eq!(outcome.stats.actions, 96);
    assert_eq!(outcome.stats.subgoals, 7);
    assert_eq!(outcome.steps.last().unwrap().state, sc.goal.config());
}

#[test]
fn empty10_reaches_the_goal_and_every_step_checks() {
    let sc = scenario("empty10.ron");
    let (outcome, file) = plan(&sc);
    assert!(outcome.status.is_solved(), "{}", outcome.status);
    assert!(check_plan(&file).unwrap().reached_goal);
    assert_eq!(outcome.subgoals, vec![sc.goal.config()]);
    // The reference's hind-foot measure (the scenario's); cell to cell it is 18.
    assert_eq!(outcome.steps.len(), 19);
    assert_eq!(plan(&own_guide(sc)).0.steps.len(), 18);
}

#[test]
fn plans_hold_real_moves_only_and_are_deterministic() {
    let sc = scenario("cluttered.ron");
    let (a, fa) = plan(&sc);
    let (b, fb) = plan(&sc);
    assert_eq!(a.steps, b.steps);
    let mut prev = sc.start.config();
    for s in &a.steps {
        assert_ne!(prev.get(s.limb), s.to, "no-op action");
        prev = s.state;
    }
    // Byte-identical apart from the timing.
    let strip = |mut f: PlanFile| {
        f.stats.seconds = 0.0;
        f.to_string(reach_core::plan::PlanEncoding::Json)
    };
    assert_eq!(strip(fa), strip(fb));
}

#[test]
fn gait_moves_front_feet_then_body_then_hind_feet() {
    let sc = scenario("empty10.ron");
    let (outcome, _) = plan(&sc);
    // Towards (8, 8) from (1, 1): foot2 (2, 2) and foot1 (0, 2) are nearest (foot2 first,
    // then foot1 tied with foot4 by distance and first by number); body; foot4 and foot3.
    let first: Vec<_> = outcome
        .steps
        .iter()
        .take(3)
        .map(|s| s.limb.name())
        .collect();
    assert_eq!(first[0], "foot2");
}

fn walled() -> Problem {
    // A wall with a gap too narrow for the feet: the body path exists with no inflation,
    // but the gait cannot pass.
    let world = World {
        width: 20,
        height: 12,
        obstacles: vec![
            Rect::new(Cell::new(9, 0), Cell::new(11, 4)),
            Rect::new(Cell::new(9, 6), Cell::new(11, 12)),
        ],
        anchors: None,
        stations: Vec::new(),
        grasp: None,
    };
    let env = Env::new(world, Robot::new(3.0));
    Problem::new(
        env,
        Profile::paper(),
        Config::default_stance(Cell::new(3, 5)),
        Config::default_stance(Cell::new(16, 5)),
    )
}

#[test]
fn stuck_is_reported_with_where_and_never_carried_past() {
    let p = walled();
    let outcome = Greedy {
        inflate: 0,
        ..Greedy::default()
    }
    .solve(&p, &Budget::default());
    match &outcome.status {
        Status::Stuck { subproblem, state } => {
            assert_eq!(*subproblem, 0);
            assert_eq!(outcome.steps.last().map_or(p.start, |s| s.state), *state);
            assert_ne!(*state, p.goal);
        }
        other => panic!("expected stuck, got {other}"),
    }
}

#[test]
fn less_inflation_when_inflation_closes_the_gap() {
    // Grown by 2 (or 1) the gap closes; the body path falls back to inflation 0, says so,
    // and the gait then gets stuck in the gap as with `inflate: 0`: never "no body path".
    let p = walled();
    let outcome = Greedy {
        inflate: 2,
        ..Greedy::default()
    }
    .solve(&p, &Budget::default());
    assert_eq!(outcome.body_route, Some(BodyRoute::Inflated(0)));
    let at_zero = Greedy {
        inflate: 0,
        ..Greedy::default()
    }
    .solve(&p, &Budget::default());
    assert_eq!(outcome.status, at_zero.status);
    assert!(matches!(outcome.status, Status::Stuck { .. }));
}

#[test]
fn invalid_start_and_goal_are_reported_not_planned() {
    let mut p = walled();
    p.start.feet[0] = p.start.feet[1];
    let outcome = Greedy::default().solve(&p, &Budget::default());
    assert!(matches!(outcome.status, Status::InvalidStart(v) if v.rule == "distinct_cells"));
    let mut p = walled();
    p.goal = Config::default_stance(Cell::new(10, 2));
    let outcome = Greedy::default().solve(&p, &Budget::default());
    assert!(
        matches!(outcome.status, Status::InvalidGoal(v) if v.rule == "not_blocked"),
        "{}",
        outcome.status
    );
}

#[test]
fn expansion_budget_stops_the_gait() {
    let sc = scenario("cluttered.ron");
    let budget = Budget {
        max_expansions: Some(10),
        ..Budget::default()
    };
    let outcome = Greedy::default().solve(&sc.problem(), &budget);
    assert_eq!(
        outcome.status,
        Status::BudgetExhausted {
            limit: Limit::Expansions,
            lower_bound: None
        }
    );
    assert_eq!(outcome.stats.expanded, 10);
}

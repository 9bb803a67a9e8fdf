//! `greedy-recover`: where the paper's greedy gets stuck, recovery fires and the plan
//! reaches the goal; every plan (partial ones included) passes the checker.

use reach_core::motion::MotionModel;
use reach_core::plan::check_plan;
use reach_core::plan::PlanFile;
use reach_core::planner::{
    Budget, GreedyRecover, Outcome, Planner, Status, DEFAULT_RECOVERY_EXPANSIONS,
};
use reach_core::scenario::Scenario;
use reach_core::{Cell, Robot, Stance};

use crate::support;

fn solve(sc: &Scenario, name: &str, budget: Budget) -> (Outcome, PlanFile) {
    let (outcome, plan) = support::solve(sc, name, &budget);
    check_plan(&plan).unwrap_or_else(|v| panic!("{name} on {}: {v}", sc.name));
    (outcome, plan)
}

#[test]
fn recovery_fires_where_greedy_is_stuck_and_reaches_the_goal() {
    // Under `strict` the paper's gait sticks in its first subproblem (docs/strict.md).
    let sc = support::scenario("empty10-strict.ron");
    let (g, _) = solve(&sc, "greedy", Budget::default());
    assert!(
        matches!(g.status, Status::Stuck { subproblem: 0, .. }),
        "{}",
        g.status
    );
    let (r, plan) = solve(&sc, "greedy-recover", Budget::default());
    assert!(r.status.is_solved(), "{}", r.status);
    assert!(plan.reached_goal);
    // Pinned (deterministic): 11 recoveries, 50 actions, 320 expansions (10, 46 and 175
    // before the strict back end of the one move generator changed the order of moves).
    assert_eq!(
        (r.stats.recoveries, r.steps.len(), r.stats.expanded),
        (11, 50, 320)
    );
    // The plan starts with the greedy's moves up to where it got stuck.
    assert_eq!(r.steps[..g.steps.len()], g.steps[..]);
}

#[test]
fn without_getting_stuck_it_is_the_gait() {
    // On the paper's empty10 nothing sticks: no recovery, greedy's 19 actions.
    let sc = support::scenario("empty10.ron");
    let (r, _) = solve(&sc, "greedy-recover", Budget::default());
    assert!(r.status.is_solved());
    assert_eq!((r.stats.recoveries, r.steps.len()), (0, 19));
}

#[test]
fn budgets_are_respected_and_partial_plans_check() {
    let sc = support::scenario("empty10-strict.ron");
    let (r, _) = solve(
        &sc,
        "greedy-recover",
        Budget {
            max_expansions: Some(40),
            ..Budget::default()
        },
    );
    assert!(
        matches!(r.status, Status::BudgetExhausted { .. }),
        "{}",
        r.status
    );
    assert!(r.stats.expanded <= 40, "{}", r.stats.expanded);
}

#[test]
fn a_recovery_past_its_first_cap_resumes_where_it_stopped() {
    // cluttered-strict's recoveries need more than the first cap (2,000) four times. Grown
    // caps resume the stopped search, so the plan and every count equal those of a first
    // cap large enough for all of them; restarting from scratch (before) cost 13,375
    // expansions against 9,375.
    let sc = support::scenario("cluttered-strict.ron");
    let problem = sc.problem();
    let run = |first: u64| {
        let gr = GreedyRecover {
            inflate: sc.planner.inflate,
            recovery_expansions: first,
            ..GreedyRecover::default()
        };
        gr.solve(&problem, &Budget::default())
    };
    let (grown, large) = (run(DEFAULT_RECOVERY_EXPANSIONS), run(128_000));
    assert!(grown.status.is_solved(), "{}", grown.status);
    assert_eq!(grown.steps, large.steps);
    assert_eq!(
        (grown.stats.expanded, grown.stats.recoveries),
        (large.stats.expanded, large.stats.recoveries)
    );
    assert_eq!((grown.steps.len(), grown.stats.expanded), (202, 9_375));
}

#[test]
fn under_a_mars_load_the_last_feet_are_found_by_a_star() {
    // Where rand-16001's gait stalled (issue 17 item 6): the body on the goal's cell, the top
    // feet a row above their goal cells. Under 38.6 N with 30 N booms a top foot can lift
    // only once the lower feet pull up. Breadth-first searches, restarted with growing caps,
    // took 139,848 expansions for a 6-action plan; A* toward the goal past the first cap
    // finds 5 actions in 2,140 (2,000 of them the first breadth-first search).
    let mut sc = support::scenario("empty10-strict.ron");
    sc.world = support::world(33, 33, &[]);
    sc.robot = Robot {
        max_reach: 5.0,
        motion: MotionModel {
            load: Some([0.0, -38.6]),
            ..MotionModel::default()
        },
    };
    let feet = [(20, 9), (22, 9), (20, 6), (22, 6)].map(|(x, y)| Cell::new(x, y));
    sc.start = Stance {
        body: Cell::new(21, 7),
        feet: Some(feet),
    };
    sc.goal = Stance {
        body: Cell::new(21, 7),
        feet: None,
    };
    let (r, plan) = solve(&sc, "greedy-recover", Budget::default());
    assert!(r.status.is_solved(), "{}", r.status);
    assert!(plan.reached_goal);
    // 2,137 expansions with whole expansions; partial expansion (A*) expands 3 again.
    assert_eq!((r.steps.len(), r.stats.expanded), (5, 2_140));
}

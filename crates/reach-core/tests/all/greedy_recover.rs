//! `greedy-recover`: where the paper's greedy gets stuck, recovery fires and the plan
//! reaches the goal; every plan (partial ones included) passes the checker.

use reach_core::plan::check_plan;
use reach_core::plan::PlanFile;
use reach_core::planner::{Budget, Outcome, Status};
use reach_core::scenario::Scenario;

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

//! The strict profile end to end: greedy plans under it pass the checker, and the checker
//! catches a violation of each new rule.

use crate::support::{scenario, solve_with};
use reach_core::plan::check_plan;
use reach_core::plan::{PlanFile, PLAN_FORMAT};
use reach_core::planner::{planner_by_name, Budget, Stats, Step};
use reach_core::{Cell, Config, Limb, ProfileName, Rect, Robot, World};

fn greedy_plan(name: &str) -> (PlanFile, reach_core::planner::Outcome) {
    let sc = scenario(name);
    let (outcome, plan) = solve_with(&sc, &sc.planner, &Budget::default());
    (plan, outcome)
}

#[test]
fn greedy_under_strict_obeys_every_rule_but_gets_stuck() {
    // The paper's greedy with the strict rules: every action it takes is legal (the
    // checker replays states and motions), but on both scenarios it gets stuck early:
    // the hind-foot rule and tension physics leave no greedy move. Stuck recovery is the
    // job of `greedy-recover`.
    for (name, actions, subproblem) in
        [("empty10-strict.ron", 5, 0), ("cluttered-strict.ron", 6, 0)]
    {
        let (plan, outcome) = greedy_plan(name);
        assert_eq!(plan.constraints, ProfileName::Strict);
        let report = check_plan(&plan).unwrap_or_else(|v| panic!("{name}: {v}"));
        assert!(!report.reached_goal, "{name}");
        assert_eq!(report.steps, actions, "{name}");
        match outcome.status {
            reach_core::planner::Status::Stuck { subproblem: k, .. } => {
                assert_eq!(k, subproblem, "{name}")
            }
            other => panic!("{name}: {other}"),
        }
    }
}

#[test]
fn paper_scenarios_are_unchanged() {
    // (With the paper scenarios' reference hind rule and, on cluttered, the paper's
    // subgoals: docs/model.md.)
    for (name, actions) in [("empty10.ron", 19), ("cluttered.ron", 98)] {
        let (plan, _) = greedy_plan(name);
        let report = check_plan(&plan).unwrap_or_else(|v| panic!("{name}: {v}"));
        assert!(report.reached_goal);
        assert_eq!(report.steps, actions, "{name}");
    }
}

/// A plan file of the given moves from `start`, claiming to end on its last state.
fn plan(
    world: World,
    reach: f64,
    profile: ProfileName,
    start: Config,
    moves: &[(Limb, Cell)],
) -> PlanFile {
    let mut cur = start;
    let steps: Vec<Step> = moves
        .iter()
        .map(|&(limb, to)| {
            cur = cur.with(limb, to);
            Step::new(limb, to, cur)
        })
        .collect();
    PlanFile {
        format: PLAN_FORMAT.into(),
        scenario: "hand-made".into(),
        world,
        robot: Robot::new(reach),
        constraints: profile,
        planner: "hand".into(),
        start,
        goal: cur,
        body_path: Vec::new(),
        body_route: None,
        subgoals: Vec::new(),
        subgoal_kinds: Vec::new(),
        steps,
        reached_goal: true,
        status: String::new(),
        lower_bound: None,
        message: String::new(),
        stats: Stats::default(),
        render: None,
        objective: None,
        cost_s: None,
        lower_bound_s: None,
        success: None,
    }
}

type Corners = ((i32, i32), (i32, i32));

fn world(size: i32, obstacles: &[Corners]) -> World {
    let mut w = World::empty(size, size);
    w.obstacles = obstacles
        .iter()
        .map(|&(a, b)| Rect::new(Cell::from(a), Cell::from(b)))
        .collect();
    w
}

fn c(x: i32, y: i32) -> Cell {
    Cell::new(x, y)
}

/// Checks the plan under both profiles: legal under `paper`, refused under `strict` at
/// step `step` by `rule`.
fn refused_only_by_strict(mut p: PlanFile, step: usize, rule: &str) -> String {
    p.constraints = ProfileName::Paper;
    check_plan(&p).unwrap_or_else(|v| panic!("paper refuses: {v}"));
    p.constraints = ProfileName::Strict;
    let v = check_plan(&p).expect_err("strict refuses");
    assert_eq!((v.step, v.rule.as_str()), (step, rule), "{v}");
    v.to_string()
}

#[test]
fn checker_catches_a_leg_through_an_obstacle() {
    let start = Config::default_stance(c(10, 10));
    let p = plan(
        world(20, &[((12, 12), (13, 13))]),
        6.0,
        ProfileName::Strict,
        start,
        &[(Limb::Foot2, c(14, 14))],
    );
    let msg = refused_only_by_strict(p, 1, "legs_clear_of_obstacles");
    assert_eq!(msg, "step 1 (foot2): rule `legs_clear_of_obstacles`: the leg of foot2 passes through obstacle #0");
}

#[test]
fn checker_catches_a_configuration_without_tension() {
    // Into the Figure 5a situation: foot2 moves last, leaving all legs in a half-plane.
    let start = Config::new([c(5, 10), c(7, 7), c(10, 5), c(10, 8)], c(6, 6));
    let p = plan(world(12, &[]), 5.0, ProfileName::Strict, start, &[]);
    // The start itself is illegal under strict: check it as step 0 ...
    let v = {
        let mut q = p.clone();
        q.constraints = ProfileName::Strict;
        check_plan(&q).expect_err("no tension")
    };
    assert_eq!((v.step, v.rule.as_str()), (0, "tension_equilibrium"));
    // ... and as the result of a move from a legal configuration.
    let legal = Config::new([c(3, 9), c(9, 9), c(3, 3), c(10, 8)], c(6, 6));
    let p = plan(
        world(12, &[]),
        5.0,
        ProfileName::Strict,
        legal,
        &[(Limb::Foot1, c(5, 10)), (Limb::Foot3, c(10, 5))],
    );
    let msg = refused_only_by_strict(p, 2, "tension_equilibrium");
    assert!(msg.contains("no positive leg tensions"), "{msg}");
}

#[test]
fn checker_catches_a_foot_lifted_without_support() {
    // All feet in the body's row; foot1 is the only leg pulling down-left, so lifting it
    // breaks the support rule even though the end configuration is legal.
    let start = Config::new([c(3, 6), c(9, 6), c(4, 6), c(7, 6)], c(6, 6));
    let p = plan(
        world(12, &[]),
        5.0,
        ProfileName::Strict,
        start,
        &[(Limb::Foot1, c(2, 6))],
    );
    let mut q = p.clone();
    q.constraints = ProfileName::Strict;
    let v = check_plan(&q).expect_err("no support");
    assert_eq!(
        (v.step, v.rule.as_str(), v.limb),
        (1, "support", Some(Limb::Foot1))
    );
}

#[test]
fn checker_catches_a_body_move_through_an_obstacle() {
    let start = Config::new([c(3, 7), c(7, 8), c(4, 5), c(7, 5)], c(5, 6));
    let p = plan(
        world(14, &[((6, 6), (7, 7))]),
        3.0,
        ProfileName::Strict,
        start,
        &[(Limb::Body, c(6, 7))],
    );
    let msg = refused_only_by_strict(p, 1, "body_translation");
    assert!(
        msg.ends_with("at 0.000 of the move: the body passes through obstacle #0"),
        "{msg}"
    );
}

#[test]
fn checker_catches_a_foot_off_the_anchors_under_both_profiles() {
    let start = Config::default_stance(c(5, 5));
    let mut w = world(10, &[]);
    w.anchors = Some(vec![c(4, 6), c(6, 6), c(4, 4), c(6, 4), c(7, 7)]);
    let ok = plan(
        w.clone(),
        5.0,
        ProfileName::Paper,
        start,
        &[(Limb::Foot2, c(7, 7))],
    );
    check_plan(&ok).expect("onto an anchor");
    for profile in ProfileName::ALL {
        let p = plan(w.clone(), 5.0, profile, start, &[(Limb::Foot2, c(6, 7))]);
        let v = check_plan(&p).expect_err("off the anchors");
        assert_eq!((v.step, v.rule.as_str()), (1, "on_anchors"), "{profile}");
        assert_eq!(
            v.to_string(),
            "step 1 (foot2): rule `on_anchors`: foot2 at (6, 7) is not on an anchor point"
        );
    }
}

#[test]
fn plans_carry_anchors_in_json() {
    let mut w = world(10, &[]);
    w.anchors = Some(vec![c(4, 6), c(6, 6), c(4, 4), c(6, 4)]);
    let p = plan(
        w,
        5.0,
        ProfileName::Strict,
        Config::default_stance(c(5, 5)),
        &[],
    );
    let json = p.to_string(reach_core::plan::PlanEncoding::Json);
    let value: serde_json::Value = serde_json::from_str(&json).expect("json");
    assert_eq!(
        value["world"]["anchors"],
        serde_json::json!([[4, 6], [6, 6], [4, 4], [6, 4]])
    );
    assert_eq!(value["constraints"], "strict");
    let back = PlanFile::parse(&json, reach_core::plan::PlanEncoding::Json, "t").expect("parses");
    assert_eq!(back, p);
}

#[test]
fn greedy_on_random_strict_maps_stays_legal() {
    // 20 generated maps under strict, with and without anchors: greedy's plans (all partial:
    // it gets stuck on every one) replay cleanly.
    use reach_bench::generate::{generate, GenSettings};
    for density in [None, Some(0.3)] {
        let settings = GenSettings {
            constraints: ProfileName::Strict,
            anchor_density: density,
            ..GenSettings::default()
        };
        let mut solved = 0;
        for seed in 0..10 {
            let mut sc = generate(&settings, seed).expect("generates");
            // The paper's greedy gait (generated scenarios name auto).
            sc.planner.name = "greedy".into();
            let planner = planner_by_name(&sc.planner).expect("planner");
            let outcome = planner.solve(&sc.problem(), &Budget::default());
            let plan = PlanFile::from_outcome(&sc, planner.name(), &outcome);
            let report = check_plan(&plan).unwrap_or_else(|v| panic!("seed {seed}: {v}"));
            solved += usize::from(report.reached_goal);
            assert_eq!(outcome.status.code(), "stuck", "seed {seed}");
        }
        assert_eq!(solved, 0, "{density:?}");
    }
}

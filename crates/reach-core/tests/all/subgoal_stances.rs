//! Greedy's subgoal stances: `default` is the paper's planner, `body_only` and `tailored`
//! relax what intermediate subgoals demand of the feet; every plan passes the checker.

use crate::support::{own_guide, scenario, solve_with};
use reach_bench::generate::{generate, GenSettings};
use reach_core::plan::check_plan;
use reach_core::plan::PlanFile;
use reach_core::planner::{Budget, Outcome, PlannerSettings, SubgoalStance};
use reach_core::scenario::Scenario;

fn solve(sc: &Scenario, stance: SubgoalStance) -> (Outcome, PlanFile) {
    let settings = PlannerSettings {
        stance: Some(stance),
        ..sc.planner.clone()
    };
    solve_with(sc, &settings, &Budget::default())
}

#[test]
fn default_stance_is_the_papers_planner() {
    let sc = own_guide(scenario("cluttered.ron"));
    assert_eq!(sc.planner.stance, None);
    let (o, plan) = solve(&sc, SubgoalStance::Default);
    assert_eq!(o.steps.len(), 96);
    // Every intermediate subgoal is the default stance around its body.
    let n = o.subgoals.len();
    for g in &o.subgoals[..n - 1] {
        assert_eq!(*g, reach_core::Config::default_stance(g.body));
    }
    assert!(check_plan(&plan).expect("valid").reached_goal);
}

#[test]
fn relaxed_stances_on_the_papers_scenarios() {
    // Measured on our own body path: cluttered 96 actions with the default stance, 91
    // body-only, 95 tailored; empty10 (one subgoal, the goal) 18 with every stance.
    for (name, stance, actions) in [
        ("cluttered.ron", SubgoalStance::BodyOnly, 91),
        ("cluttered.ron", SubgoalStance::Tailored, 95),
        ("empty10.ron", SubgoalStance::BodyOnly, 18),
        ("empty10.ron", SubgoalStance::Tailored, 18),
    ] {
        let sc = own_guide(scenario(name));
        let (o, plan) = solve(&sc, stance);
        assert!(o.status.is_solved(), "{name} {stance:?}: {}", o.status);
        assert_eq!(o.steps.len(), actions, "{name} {stance:?}");
        let report = check_plan(&plan).unwrap_or_else(|v| panic!("{name} {stance:?}: {v}"));
        assert!(report.reached_goal);
        // The final goal keeps its full configuration.
        assert_eq!(o.steps.last().expect("moves").state, sc.goal.config());
    }
}

#[test]
fn tailored_subgoals_stretch_the_front_feet_legally() {
    let sc = own_guide(scenario("cluttered.ron"));
    let (o, _) = solve(&sc, SubgoalStance::Tailored);
    let p = sc.problem();
    let n = o.subgoals.len();
    let mut stretched = 0;
    for k in 0..n - 1 {
        let g = o.subgoals[k];
        assert!(p.profile.is_legal(&p.env, &g), "subgoal {k}: {g}");
        if g != reach_core::Config::default_stance(g.body) {
            stretched += 1;
        }
    }
    assert!(stretched >= 1, "some subgoal is tailored");
    assert_eq!(o.subgoals[n - 1], sc.goal.config());
}

#[test]
fn stance_is_read_from_scenarios_and_left_out_when_default() {
    let text = include_str!("../../../../scenarios/cluttered.ron")
        .replace("inflate: 2,", "inflate: 2, stance: tailored,");
    let sc = Scenario::from_ron(&text, "t.ron").expect("parses");
    assert_eq!(sc.planner.stance, Some(SubgoalStance::Tailored));
    let bad = text.replace("stance: tailored", "stance: sideways");
    assert!(Scenario::from_ron(&bad, "t.ron").is_err());
    let ron = ron::to_string(&PlannerSettings::default()).expect("serialises");
    assert!(!ron.contains("stance"), "{ron}");
}

#[test]
fn stances_on_the_papers_guide() {
    // The scenario as written (the paper's body path and subgoals, the reference's hind
    // rule), measured: 98 actions with the default stance, 105 body-only; tailored gets
    // stuck in subproblem 7 after 81 actions. Every plan, partial or not, checks.
    let sc = scenario("cluttered.ron");
    for (stance, actions, solved) in [
        (SubgoalStance::Default, 98, true),
        (SubgoalStance::BodyOnly, 105, true),
        (SubgoalStance::Tailored, 81, false),
    ] {
        let (o, plan) = solve(&sc, stance);
        assert_eq!(
            (o.steps.len(), o.status.is_solved()),
            (actions, solved),
            "{stance:?}"
        );
        assert_eq!(check_plan(&plan).expect("valid").reached_goal, solved);
    }
}

#[test]
fn sparse_anchors_favour_relaxed_stances() {
    // With anchors the default-stance subgoals usually stand off the anchors, so the
    // paper's greedy cannot reach them. Over the first 40 maps at density 0.3 (measured;
    // pinned): default solves 14, body_only 27, tailored 29; every plan passes the checker.
    let s = GenSettings {
        anchor_density: Some(0.3),
        ..GenSettings::default()
    };
    let mut solved = [0; 3];
    for seed in 0..40 {
        let mut sc = generate(&s, seed).expect("generates");
        // The greedy gait's stances (generated scenarios name auto).
        sc.planner.name = "greedy".into();
        for (i, stance) in [
            SubgoalStance::Default,
            SubgoalStance::BodyOnly,
            SubgoalStance::Tailored,
        ]
        .into_iter()
        .enumerate()
        {
            let (o, plan) = solve(&sc, stance);
            let report = check_plan(&plan).unwrap_or_else(|v| panic!("seed {seed}: {v}"));
            assert_eq!(report.reached_goal, o.status.is_solved());
            solved[i] += usize::from(report.reached_goal);
        }
    }
    assert_eq!(solved, [14, 27, 29]);
}

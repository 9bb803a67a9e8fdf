//! The independent plan checker: accepts good plans, and names the step, part and rule of
//! the first fault in tampered ones.

use reach_core::plan::check_plan;
use reach_core::plan::{PlanEncoding, PlanFile};
use reach_core::planner::{planner_by_name, Step};
use reach_core::{Cell, Limb};

use crate::support;

fn plan() -> PlanFile {
    let sc = support::scenario("empty10.ron");
    let planner = planner_by_name(&sc.planner).unwrap();
    let outcome = planner.solve(&sc.problem(), &sc.planner.budget);
    PlanFile::from_outcome(&sc, planner.name(), &outcome)
}

#[test]
fn a_plan_file_made_from_a_problem_is_the_scenario_one_without_render_options() {
    // An embedder with a problem and no scenario gets the same file, bar the drawing.
    let sc = support::scenario("cluttered.ron");
    let planner = planner_by_name(&sc.planner).unwrap();
    let outcome = planner.solve(&sc.problem(), &sc.planner.budget);
    let from_problem = PlanFile::new(&sc.name, &sc.problem(), planner.name(), &outcome);
    assert_eq!(from_problem.render, None);
    assert!(check_plan(&from_problem).expect("checks").reached_goal);
    let mut from_scenario = PlanFile::from_outcome(&sc, planner.name(), &outcome);
    assert!(from_scenario.render.is_some());
    from_scenario.render = None;
    assert_eq!(from_problem, from_scenario);
}

#[test]
fn good_plan_passes() {
    let p = plan();
    let r = check_plan(&p).unwrap();
    assert_eq!((r.steps, r.configurations, r.reached_goal), (19, 20, true));
}

#[test]
fn illegal_configuration_is_named_by_step_part_and_rule() {
    let mut p = plan();
    // Move foot1 of step 3 onto the body's cell, consistently (state and to).
    let prev = p.steps[1].state;
    let body = prev.body;
    p.steps[2] = Step::new(Limb::Foot1, body, prev.with(Limb::Foot1, body));
    p.steps.truncate(3);
    p.reached_goal = false;
    let v = check_plan(&p).unwrap_err();
    assert_eq!(
        (v.step, v.limb, v.rule.as_str()),
        (3, Some(Limb::Foot1), "distinct_cells")
    );
    assert!(
        v.to_string()
            .starts_with("step 3 (foot1): rule `distinct_cells`: foot1 and body share cell"),
        "{v}"
    );
}

#[test]
fn inconsistent_state_is_caught() {
    let mut p = plan();
    p.steps[4].state.feet[3] = Cell::new(0, 0);
    let v = check_plan(&p).unwrap_err();
    assert_eq!((v.step, v.rule.as_str()), (5, "plan"));
    assert!(v.message.contains("is not the result of moving"), "{v}");
}

#[test]
fn no_op_step_is_caught() {
    let mut p = plan();
    let s = p.steps[0];
    let prev = p.start;
    p.steps.insert(0, Step::new(Limb::Body, prev.body, prev));
    let _ = s;
    let v = check_plan(&p).unwrap_err();
    assert_eq!((v.step, v.limb), (1, Some(Limb::Body)));
    assert!(v.message.contains("no-op"), "{v}");
}

#[test]
fn false_reached_goal_claim_is_caught() {
    let mut p = plan();
    p.steps.pop();
    let v = check_plan(&p).unwrap_err();
    assert!(v.message.contains("reached_goal = true"), "{v}");
    p.reached_goal = false;
    assert!(!check_plan(&p).unwrap().reached_goal);
}

#[test]
fn illegal_start_is_step_zero() {
    let mut p = plan();
    p.start.feet[2] = Cell::new(-1, 0);
    let v = check_plan(&p).unwrap_err();
    assert_eq!(
        (v.step, v.limb, v.rule.as_str()),
        (0, Some(Limb::Foot3), "in_grid")
    );
    assert!(
        v.to_string().starts_with("start (foot3): rule `in_grid`"),
        "{v}"
    );
}

#[test]
fn plans_round_trip_through_json_and_ron() {
    let p = plan();
    for enc in [PlanEncoding::Json, PlanEncoding::Ron] {
        let text = p.to_string(enc);
        let back = PlanFile::parse(&text, enc, "mem").unwrap();
        assert_eq!(back, p);
    }
    // RON -> JSON -> RON is the same plan.
    let ron = p.to_string(PlanEncoding::Ron);
    let via = PlanFile::parse(&ron, PlanEncoding::Ron, "a")
        .unwrap()
        .to_string(PlanEncoding::Json);
    let again = PlanFile::parse(&via, PlanEncoding::Json, "b")
        .unwrap()
        .to_string(PlanEncoding::Ron);
    assert_eq!(ron, again);
}

#[test]
fn json_plan_has_the_documented_keys() {
    let p = plan();
    let v: serde_json::Value = serde_json::from_str(&p.to_string(PlanEncoding::Json)).unwrap();
    for key in [
        "format",
        "scenario",
        "world",
        "robot",
        "constraints",
        "planner",
        "start",
        "goal",
        "body_path",
        "subgoals",
        "steps",
        "reached_goal",
        "stats",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    assert_eq!(v["format"], "reachbot-plan/1");
    assert_eq!(v["constraints"], "paper");
    assert_eq!(v["world"]["anchors"], serde_json::Value::Null);
    assert_eq!(v["world"]["obstacles"], serde_json::json!([]));
    assert_eq!(v["start"]["feet"][0], serde_json::json!([0, 2]));
    assert_eq!(v["start"]["body"], serde_json::json!([1, 1]));
    assert!(["foot1", "foot2", "foot3", "foot4", "body"]
        .contains(&v["steps"][0]["limb"].as_str().unwrap()));
    assert_eq!(v["stats"]["actions"], 19);
    assert!(v["stats"]["seconds"].is_number());
    // Unknown keys from other tools are ignored, documented ones keep their meaning.
    let mut extra = v.clone();
    extra["added_by_another_tool"] = serde_json::json!({"x": 1});
    assert_eq!(
        PlanFile::parse(&extra.to_string(), PlanEncoding::Json, "x").unwrap(),
        p
    );
}

//! Bad scenarios get one clear error each, naming the file (and line:column for syntax).

use reach_core::scenario::{Scenario, ScenarioError};

const GOOD: &str = r#"Scenario(
    name: "t",
    world: (width: 10, height: 10, obstacles: [(min: (4, 4), max: (6, 6))]),
    robot: (max_reach: 5.0),
    start: (body: (1, 1)),
    goal: (body: (8, 8)),
)"#;

fn err(text: &str) -> String {
    Scenario::from_ron(text, "s.ron").unwrap_err().to_string()
}

#[test]
fn good_scenario_loads_with_defaults() {
    let s = Scenario::from_ron(GOOD, "s.ron").unwrap();
    assert_eq!(s.planner.name, "auto");
    assert_eq!(s.planner.inflate, 2);
    assert_eq!(s.constraints.as_str(), "paper");
}

#[test]
fn explicit_feet_are_used() {
    let t = GOOD.replace(
        "start: (body: (1, 1))",
        "start: (body: (2, 2), feet: [(1, 3), (3, 3), (1, 1), (3, 1)])",
    );
    let s = Scenario::from_ron(&t, "s.ron").unwrap();
    assert_eq!(s.start.config().feet[0], reach_core::Cell::new(1, 3));
}

#[test]
fn syntax_error_names_line_and_column() {
    let t = GOOD.replace("max_reach: 5.0),", "max_reach: 5.0,");
    assert_eq!(
        err(&t),
        "s.ron:5:10: Unexpected field named `start`in `Robot`, expected one of `max_reach`, \
         `boom_min`, `boom_max`, `extend_speed`, `extend_accel`, `swivel_rate`, \
         `swivel_accel`, `body_speed`, `body_accel`, `grasp_s`, `release_s`, `tension_min`, \
         `tension_min_stepping`, `tension_max`, `load`, `mass`, `gravity` instead"
    );
}

#[test]
fn unknown_field_is_refused() {
    let t = GOOD.replace("max_reach: 5.0", "max_reach: 5.0, speed: 2");
    let e = err(&t);
    assert!(e.starts_with("s.ron:4:"), "{e}");
    assert!(e.contains("Unexpected field named `speed`"), "{e}");
}

#[test]
fn wrong_type_is_refused() {
    let t = GOOD.replace("width: 10", "width: \"ten\"");
    assert!(err(&t).contains("Expected integer"), "{}", err(&t));
}

#[test]
fn obstacle_outside_the_grid() {
    let t = GOOD.replace("max: (6, 6)", "max: (6, 11)");
    assert_eq!(
        err(&t),
        "s.ron: obstacle #0 (4, 4)..(6, 11) lies outside the 10x10 grid"
    );
}

#[test]
fn empty_obstacle() {
    let t = GOOD.replace("max: (6, 6)", "max: (4, 6)");
    assert_eq!(
        err(&t),
        "s.ron: obstacle #0 (4, 4)..(4, 6) is empty: `min` must be below and left of `max`"
    );
}

#[test]
fn non_positive_reach() {
    for r in ["0.0", "-1.0"] {
        let t = GOOD.replace("max_reach: 5.0", &format!("max_reach: {r}"));
        assert!(
            err(&t).starts_with("s.ron: `robot.max_reach` is "),
            "{}",
            err(&t)
        );
    }
}

#[test]
fn grid_over_the_cap() {
    let t = GOOD.replace("width: 10", "width: 5000");
    assert_eq!(
        err(&t),
        "s.ron: `world.width` is 5000; it must be between 1 and 1024"
    );
    let t = GOOD.replace("height: 10", "height: 0");
    assert_eq!(
        err(&t),
        "s.ron: `world.height` is 0; it must be between 1 and 1024"
    );
}

#[test]
fn illegal_start_names_the_rule() {
    let t = GOOD.replace("start: (body: (1, 1))", "start: (body: (0, 0))");
    assert_eq!(err(&t), "s.ron: the start configuration is illegal: rule `in_grid`: foot1 at (-1, 1) is outside the grid");
}

#[test]
fn illegal_goal_names_the_rule() {
    let t = GOOD.replace("goal: (body: (8, 8))", "goal: (body: (5, 4))");
    let e = Scenario::from_ron(&t, "s.ron").unwrap_err();
    assert!(matches!(e, ScenarioError::IllegalGoal { .. }));
    assert_eq!(e.to_string(), "s.ron: the goal configuration is illegal: rule `not_blocked`: foot1 at (4, 5) stands on obstacle #0");
    let t = GOOD.replace(
        "goal: (body: (8, 8))",
        "goal: (body: (8, 8), feet: [(7, 9), (7, 9), (7, 7), (9, 7)])",
    );
    assert_eq!(err(&t), "s.ron: the goal configuration is illegal: rule `distinct_cells`: foot1 and foot2 share cell (7, 9)");
}

#[test]
fn unknown_planner_and_profile() {
    let t = GOOD.replace(
        "goal: (body: (8, 8)),",
        "goal: (body: (8, 8)), planner: (name: \"magic\"),",
    );
    assert!(
        err(&t).starts_with("s.ron: unknown planner `magic` (known: auto, greedy"),
        "{}",
        err(&t)
    );
    let t = GOOD.replace(
        "goal: (body: (8, 8)),",
        "goal: (body: (8, 8)), constraints: lax,",
    );
    assert_eq!(
        err(&t),
        "s.ron:6:43: Unexpected variant named `lax`in enum `ProfileName`, expected either `paper` or `strict` instead"
    );
}

#[test]
fn wrong_number_of_feet() {
    let t = GOOD.replace(
        "start: (body: (1, 1))",
        "start: (body: (2, 2), feet: [(1, 3), (3, 3)])",
    );
    assert!(
        err(&t).ends_with("expected 4 foot cells, found 2"),
        "{}",
        err(&t)
    );
}

#[test]
fn missing_file() {
    let e = Scenario::load(std::path::Path::new("/nonexistent/x.ron")).unwrap_err();
    assert_eq!(
        e.to_string(),
        "/nonexistent/x.ron: cannot read: No such file or directory (os error 2)"
    );
}

//! `--objective time` end to end: the summary line and the plan file state the execution
//! time, the file reads back and checks, and `--objective actions` writes what no flag does.

use crate::support::{reach_in, text};

const SMALL: &str = r#"Scenario(
    name: "small",
    world: (width: 5, height: 5),
    robot: (max_reach: 2.0),
    start: (body: (1, 1)),
    goal: (body: (2, 2)),
    planner: (name: "astar", inflate: 0),
)
"#;

#[test]
fn time_objective_states_the_execution_time() {
    let d = tempfile::tempdir().unwrap();
    std::fs::write(d.path().join("s.ron"), SMALL).unwrap();
    let o = reach_in(
        d.path(),
        &["plan", "s.ron", "--objective", "time", "-o", "t.json"],
    );
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let line = text(&o.stdout);
    assert!(
        line.starts_with("small: astar optimal: reached the goal (optimal): "),
        "{line}"
    );
    let plan: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.path().join("t.json")).unwrap()).unwrap();
    assert_eq!(plan["objective"], "time");
    let t = plan["cost_s"].as_f64().unwrap();
    assert!(t > 0.0);
    assert!(line.contains(&format!("execution time {t:.6} s")), "{line}");
    let c = reach_in(d.path(), &["check", "t.json"]);
    assert_eq!(c.status.code(), Some(0), "{}", text(&c.stdout));

    // Actions, named or not, write neither key and the same file.
    for (args, out) in [
        (&["--objective", "actions"][..], "a.json"),
        (&[][..], "b.json"),
    ] {
        let mut all = vec!["plan", "s.ron", "--no-timing", "-o", out];
        all.extend_from_slice(args);
        assert_eq!(reach_in(d.path(), &all).status.code(), Some(0));
    }
    let a = std::fs::read_to_string(d.path().join("a.json")).unwrap();
    assert_eq!(a, std::fs::read_to_string(d.path().join("b.json")).unwrap());
    assert!(!a.contains("objective") && !a.contains("cost_s"));
}

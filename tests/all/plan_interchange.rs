//! Plan files as an interchange format: foreign or hand-written plans (steps without states,
//! keys this tool does not know, at any level) are read and checked; scenario files stay
//! strict, since a typo in hand-written input must not fall back to a default.

use crate::support::{reach_in as reach, text};
use serde_json::{json, Value};
use std::path::Path;

/// Plans a paper scenario into `dir/NAME` (`.json` or `.ron` by the name).
fn planned(dir: &Path, scenario: &str, name: &str) -> std::path::PathBuf {
    let src = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenarios")
        .join(scenario);
    let out = dir.join(name);
    let o = reach(
        dir,
        &[
            "plan",
            src.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
            "--no-timing",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    out
}

fn check(dir: &Path, file: &str) -> (Option<i32>, String) {
    let o = reach(dir, &["check", file]);
    (o.status.code(), text(&o.stdout) + &text(&o.stderr))
}

/// A 10x10 world with one obstacle blocking cells (4..=5, 4..=5), and a plan written by
/// hand: limbs and targets only, no states, no planner statistics.
fn hand_written(steps: Value) -> Value {
    json!({
        "format": "reachbot-plan/1",
        "scenario": "by-hand",
        "world": {"width": 10, "height": 10, "obstacles": [{"min": [4, 4], "max": [6, 6]}]},
        "robot": {"max_reach": 5.0},
        "constraints": "paper",
        "planner": "a pencil",
        "start": {"feet": [[1, 3], [3, 3], [1, 1], [3, 1]], "body": [2, 2]},
        "goal": {"feet": [[1, 3], [3, 3], [1, 1], [3, 1]], "body": [2, 2]},
        "steps": steps,
        "reached_goal": false,
    })
}

#[test]
fn steps_without_states_are_replayed_from_the_start() {
    let d = tempfile::tempdir().unwrap();
    let p = planned(d.path(), "cluttered.ron", "c.json");
    let mut v: Value = serde_json::from_str(&std::fs::read_to_string(&p).unwrap()).unwrap();
    for s in v["steps"].as_array_mut().unwrap() {
        s.as_object_mut().unwrap().remove("state");
    }
    std::fs::write(&p, v.to_string()).unwrap();
    let (code, out) = check(d.path(), "c.json");
    assert_eq!(code, Some(0), "{out}");
    assert_eq!(
        out,
        "c.json: valid: 98 actions, 99 configurations legal under `paper`, reaches the goal\n"
    );
}

#[test]
fn a_hand_written_step_into_an_obstacle_is_an_invalid_plan() {
    let d = tempfile::tempdir().unwrap();
    let plan = hand_written(json!([
        {"limb": "foot3", "to": [1, 2]},
        {"limb": "foot2", "to": [4, 4]},
    ]));
    std::fs::write(d.path().join("p.json"), plan.to_string()).unwrap();
    let (code, out) = check(d.path(), "p.json");
    assert_eq!(code, Some(1), "{out}");
    assert!(
        out.starts_with("p.json: invalid: step 2 (foot2): rule `not_blocked`: "),
        "{out}"
    );
}

/// Adds a key this tool does not know to every object of a JSON value.
fn add_unknown_keys(v: &mut Value) {
    match v {
        Value::Object(m) => {
            m.values_mut().for_each(add_unknown_keys);
            m.insert("x_extension".into(), json!({"any": ["thing", 1]}));
        }
        Value::Array(a) => a.iter_mut().for_each(add_unknown_keys),
        _ => {}
    }
}

#[test]
fn json_plan_readers_ignore_unknown_keys_at_every_level() {
    let d = tempfile::tempdir().unwrap();
    let p = planned(d.path(), "cluttered.ron", "c.json");
    let mut v: Value = serde_json::from_str(&std::fs::read_to_string(&p).unwrap()).unwrap();
    add_unknown_keys(&mut v);
    // Every kind of object: world, obstacle, robot, configurations, steps, stats, render.
    for (path, at) in [
        ("world", &v["world"]),
        ("obstacle", &v["world"]["obstacles"][0]),
        ("robot", &v["robot"]),
        ("start", &v["start"]),
        ("subgoal", &v["subgoals"][0]),
        ("step", &v["steps"][0]),
        ("state", &v["steps"][0]["state"]),
        ("stats", &v["stats"]),
        ("render", &v["render"]),
    ] {
        assert!(at.get("x_extension").is_some(), "{path}");
    }
    std::fs::write(&p, v.to_string()).unwrap();
    let (code, out) = check(d.path(), "c.json");
    assert_eq!(code, Some(0), "{out}");
    // The renderer reads the same plan.
    let o = reach(d.path(), &["render", "c.json", "--svg", "c.svg"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
}

#[test]
fn ron_plan_readers_ignore_unknown_keys_at_every_level() {
    let d = tempfile::tempdir().unwrap();
    let p = planned(d.path(), "cluttered.ron", "c.ron");
    let body = std::fs::read_to_string(&p).unwrap();
    let lines: Vec<&str> = body.lines().collect();
    let mut edited = String::new();
    let mut added = 0;
    for (i, line) in lines.iter().enumerate() {
        // Structs inline on one line: configurations and obstacles.
        let line = line
            .replace("(feet:", "(x_extension: (any: [1]), feet:")
            .replace("(min:", "(x_extension: [], min:");
        edited.push_str(&line);
        edited.push('\n');
        // A struct opened on its own line (the file, world, robot, stats, render, steps...).
        let next_is_key = lines.get(i + 1).is_some_and(|n| {
            let n = n.trim_start();
            n.split_once(": ")
                .is_some_and(|(k, _)| k.chars().all(|c| c.is_ascii_lowercase() || c == '_'))
        });
        if line.ends_with('(') && next_is_key {
            edited.push_str("x_extension: \"text\",\n");
            added += 1;
        }
    }
    assert!(added >= 8, "{added} structs edited");
    assert!(
        edited.contains("obstacles: [\n            (x_extension"),
        "{edited}"
    );
    std::fs::write(&p, edited).unwrap();
    let (code, out) = check(d.path(), "c.ron");
    assert_eq!(code, Some(0), "{out}");
}

#[test]
fn scenario_files_reject_unknown_fields_at_every_level() {
    let d = tempfile::tempdir().unwrap();
    let good = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/cluttered.ron"),
    )
    .unwrap();
    let good = good.replacen(
        "        inflate: 2,\n",
        "        inflate: 2,\n        budget: (max_seconds: 60.0),\n",
        1,
    );
    std::fs::write(d.path().join("s.ron"), &good).unwrap();
    assert_eq!(reach(d.path(), &["plan", "s.ron"]).status.code(), Some(0));
    for (level, from, to) in [
        ("scenario", "name: ", "colour: 1, name: "),
        ("world", "width: 40,", "width: 40, depth: 3,"),
        ("obstacle", "(min: (24, 28)", "(shape: 1, min: (24, 28)"),
        ("robot", "(max_reach: 5.0)", "(max_reach: 5.0, speed: 2)"),
        (
            "start",
            "start: (body: (4, 4))",
            "start: (body: (4, 4), head: (1, 1))",
        ),
        ("planner", "inflate: 2,", "inflate: 2, depth: 3,"),
        (
            "budget",
            "(max_seconds: 60.0)",
            "(max_seconds: 60.0, max_tea: 1)",
        ),
        ("render", "tick_step: 2,", "tick_step: 2, font: 3,"),
    ] {
        assert!(good.contains(from), "{level}");
        std::fs::write(d.path().join("s.ron"), good.replacen(from, to, 1)).unwrap();
        let o = reach(d.path(), &["plan", "s.ron"]);
        assert_eq!(o.status.code(), Some(2), "{level}");
        assert!(
            text(&o.stderr).contains("Unexpected field named"),
            "{level}: {}",
            text(&o.stderr)
        );
    }
}

#[test]
fn an_old_solved_status_reads_as_feasible() {
    let d = tempfile::tempdir().unwrap();
    let p = planned(d.path(), "empty10.ron", "e.json");
    let mut v: Value = serde_json::from_str(&std::fs::read_to_string(&p).unwrap()).unwrap();
    assert_eq!(v["status"], "feasible");
    v["status"] = "solved".into();
    let plan =
        reach_core::PlanFile::parse(&v.to_string(), reach_core::PlanEncoding::Json, "e.json")
            .unwrap();
    assert_eq!(plan.status, "feasible");
}

//! End-to-end tests of the `reach` binary: exit codes, messages, output files.

use crate::support::{reach, text};
use std::path::{Path, PathBuf};
use std::process::Command;

fn tmp() -> tempfile::TempDir {
    tempfile::tempdir().unwrap()
}

fn write(dir: &Path, name: &str, body: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, body).unwrap();
    p
}

#[test]
fn plan_then_check_cluttered() {
    let d = tmp();
    let out = d.path().join("c.json");
    let o = reach(&[
        "plan",
        "scenarios/cluttered.ron",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let line = text(&o.stdout);
    assert!(
        line.starts_with("cluttered: greedy feasible: reached the goal: 98 actions, 8 subgoals,"),
        "{line}"
    );
    let c = reach(&["check", out.to_str().unwrap()]);
    assert_eq!(c.status.code(), Some(0));
    assert!(text(&c.stdout)
        .ends_with("valid: 98 actions, 99 configurations legal under `paper`, reaches the goal\n"));
}

#[test]
fn plan_writes_ron_by_extension() {
    let d = tmp();
    let out = d.path().join("e.ron");
    let o = reach(&["plan", "scenarios/empty10.ron", "-o", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0));
    let body = std::fs::read_to_string(&out).unwrap();
    assert!(body.contains("format: \"reachbot-plan/1\""), "{body}");
    assert_eq!(
        reach(&["check", out.to_str().unwrap()]).status.code(),
        Some(0)
    );
}

#[test]
fn invalid_plan_exits_1_with_the_first_violation() {
    let d = tmp();
    let out = d.path().join("e.json");
    reach(&["plan", "scenarios/empty10.ron", "-o", out.to_str().unwrap()]);
    let mut v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    // Put foot1 of the start outside the grid.
    v["start"]["feet"][0] = serde_json::json!([-1, 2]);
    std::fs::write(&out, v.to_string()).unwrap();
    let c = reach(&["check", out.to_str().unwrap()]);
    assert_eq!(c.status.code(), Some(1));
    assert!(
        text(&c.stdout).contains(
            "invalid: start (foot1): rule `in_grid`: foot1 at (-1, 2) is outside the grid"
        ),
        "{}",
        text(&c.stdout)
    );
}

#[test]
fn stuck_plan_exits_1_and_says_where() {
    let d = tmp();
    let s = write(
        d.path(),
        "wall.ron",
        r#"Scenario(name: "wall", world: (width: 20, height: 12, obstacles: [(min: (9, 0), max: (11, 4)), (min: (9, 6), max: (11, 12))]),
           robot: (max_reach: 3.0), start: (body: (3, 5)), goal: (body: (16, 5)), planner: (name: "greedy", inflate: 0))"#,
    );
    let o = reach(&["plan", s.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        text(&o.stdout).contains("greedy stuck: stuck in subproblem 1 at feet"),
        "{}",
        text(&o.stdout)
    );
}

#[test]
fn a_start_and_goal_in_the_inflated_border_are_planned_and_the_summary_says_how() {
    // The mirror image of empty10 with the default inflate 2: no body path at 2 or 1.
    let d = tmp();
    let s = write(
        d.path(),
        "mirror.ron",
        r#"Scenario(name: "mirror", world: (width: 10, height: 10, obstacles: []),
           robot: (max_reach: 5.0), start: (body: (8, 1)), goal: (body: (1, 8)))"#,
    );
    let out = d.path().join("p.json");
    for planner in ["greedy", "greedy-recover", "hybrid"] {
        let o = reach(&[
            "plan",
            s.to_str().unwrap(),
            "--planner",
            planner,
            "-o",
            out.to_str().unwrap(),
        ]);
        assert_eq!(o.status.code(), Some(0), "{planner}: {}", text(&o.stdout));
        let line = text(&o.stdout);
        assert!(
            line.trim_end()
                .ends_with("; body path at inflate 0 (none at inflate 2)"),
            "{line}"
        );
        let plan = std::fs::read_to_string(&out).unwrap();
        assert!(plan.contains(r#""body_route": "inflate 0""#), "{plan}");
    }
}

#[test]
fn budget_exhausted_exits_3() {
    let o = reach(&["plan", "scenarios/cluttered.ron", "--max-expansions", "5"]);
    assert_eq!(o.status.code(), Some(3));
    assert!(text(&o.stdout).contains(" budget_exhausted: budget exhausted (max_expansions)"));
}

#[test]
fn a_world_too_large_for_the_exact_planners_exits_2_and_greedy_plans_it() {
    // 200 x 200 cells and a reach of 23 do not fit the exact searches' 61-bit packing.
    let d = tmp();
    let s = write(
        d.path(),
        "wide.ron",
        r#"Scenario(name: "wide", world: (width: 200, height: 200), robot: (max_reach: 23.0), start: (body: (40, 100)), goal: (body: (160, 100)))"#,
    );
    let out = d.path().join("p.json");
    let (s, out) = (s.to_str().unwrap(), out.to_str().unwrap());
    let o = reach(&["plan", s, "--planner", "astar", "-o", out]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o.stderr));
    assert!(
        text(&o.stdout).starts_with(
            "wide: astar too_large: a 200x200 grid with a reach of 23 cells is too large for \
             the exact searches: its configurations do not fit their 61-bit packing (greedy \
             has no such limit): 0 actions, 0 subgoals, 0 expanded, "
        ),
        "{}",
        text(&o.stdout)
    );
    let plan: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out).unwrap()).unwrap();
    assert_eq!(plan["status"], "too_large");
    assert_eq!(reach(&["check", out]).status.code(), Some(0));
    let o = reach(&["plan", s]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stdout));
}

#[test]
fn bad_scenario_exits_2_names_file_and_writes_nothing() {
    let d = tmp();
    let s = write(
        d.path(),
        "bad.ron",
        "Scenario(name: \"x\", world: (width: 10, height: 10), robot: (max_reach: 5.0,\n",
    );
    let out = d.path().join("p.json");
    std::fs::write(&out, "previous good file").unwrap();
    let o = reach(&["plan", s.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let err = text(&o.stderr);
    assert!(
        err.starts_with(&format!("reach: error: {}:2:1: ", s.display())),
        "{err}"
    );
    assert_eq!(err.lines().count(), 1, "one paragraph, no backtrace: {err}");
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "previous good file");
}

#[test]
fn illegal_start_exits_2_naming_the_rule() {
    let d = tmp();
    let s = write(
        d.path(),
        "s.ron",
        r#"Scenario(name: "s", world: (width: 10, height: 10), robot: (max_reach: 5.0), start: (body: (9, 1)), goal: (body: (5, 5)))"#,
    );
    let o = reach(&["plan", s.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(
        text(&o.stderr),
        format!("reach: error: {}: the start configuration is illegal: rule `in_grid`: foot2 at (10, 2) is outside the grid\n", s.display())
    );
}

#[test]
fn missing_file_and_bad_flags_exit_2() {
    let o = reach(&["plan", "no/such.ron"]);
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(
        text(&o.stderr),
        "reach: error: no/such.ron: cannot read: No such file or directory (os error 2)\n"
    );
    let o = reach(&["plan", "scenarios/empty10.ron", "--planner", "magic"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).contains("unknown planner `magic`"));
    let o = reach(&["plan", "scenarios/empty10.ron", "--constraints", "lax"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).contains("--constraints: unknown constraint profile `lax`"));
    let o = reach(&["plan", "scenarios/empty10.ron", "-o", "plan.txt"]);
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(
        text(&o.stderr),
        "reach: error: plan.txt: plan files end in .json or .ron\n"
    );
    let o = reach(&["frobnicate"]);
    assert_eq!(o.status.code(), Some(2));
    let o = reach(&["check", "Cargo.toml"]);
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(
        text(&o.stderr),
        "reach: error: Cargo.toml: plan files end in .json or .ron\n"
    );
}

#[test]
fn corrupt_plan_exits_2() {
    let d = tmp();
    let p = write(
        d.path(),
        "p.json",
        "{\"format\": \"reachbot-plan/1\", \"steps\": [",
    );
    let o = reach(&["check", p.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        text(&o.stderr).starts_with(&format!(
            "reach: error: {}:1:40: EOF while parsing a list",
            p.display()
        )),
        "{}",
        text(&o.stderr)
    );
}

#[test]
fn no_timing_makes_plan_files_byte_identical() {
    let d = tmp();
    let (a, b) = (d.path().join("a.json"), d.path().join("b.json"));
    for out in [&a, &b] {
        let o = reach(&[
            "plan",
            "scenarios/cluttered.ron",
            "--no-timing",
            "-o",
            out.to_str().unwrap(),
        ]);
        assert_eq!(o.status.code(), Some(0));
    }
    let (a, b) = (std::fs::read(a).unwrap(), std::fs::read(b).unwrap());
    assert_eq!(a, b);
    assert!(String::from_utf8(a).unwrap().contains("\"seconds\": 0.0"));
}

#[test]
fn disk_full_keeps_the_previous_file_and_exits_5() {
    // A 16 KiB tmpfs, where mounting is allowed (root on Linux); else a path under a file.
    let d = tmp();
    let mnt = d.path().join("tiny");
    std::fs::create_dir(&mnt).unwrap();
    let mounted = Command::new("mount")
        .args([
            "-t",
            "tmpfs",
            "-o",
            "size=16k",
            "tmpfs",
            mnt.to_str().unwrap(),
        ])
        .status()
        .is_ok_and(|s| s.success());
    let target = if mounted {
        mnt.join("plan.json")
    } else {
        write(d.path(), "file", "x").join("plan.json")
    };
    if mounted {
        std::fs::write(&target, "previous good file").unwrap();
    }
    let o = reach(&[
        "plan",
        "scenarios/cluttered.ron",
        "-o",
        target.to_str().unwrap(),
    ]);
    let err = text(&o.stderr);
    if mounted {
        let kept = std::fs::read_to_string(&target).unwrap();
        let left: Vec<_> = std::fs::read_dir(&mnt)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        let _ = Command::new("umount").arg(&mnt).status();
        assert_eq!(kept, "previous good file");
        assert_eq!(left.len(), 1, "temporary file left behind: {left:?}");
        assert!(err.contains("No space left on device"), "{err}");
    } else {
        assert!(err.contains("Not a directory"), "{err}");
    }
    // A full disk is the machine's failure (exit 5); a path under a file is bad input (2).
    let code = if mounted { 5 } else { 2 };
    assert_eq!(o.status.code(), Some(code), "{err}");
    assert!(
        o.stdout.is_empty(),
        "no summary for a plan that was not written"
    );
}

/// The status words of the plan file, the summary line and `reach bench`'s CSV are one
/// vocabulary.
#[test]
fn status_codes_agree_in_plan_files_summary_lines_and_bench_csv() {
    const VOCABULARY: [&str; 9] = [
        "optimal",
        "bounded",
        "feasible",
        "stuck",
        "infeasible",
        "budget_exhausted",
        "invalid_start",
        "invalid_goal",
        "no_body_path",
    ];
    let d = tmp();
    let suite = d.path().join("suite");
    std::fs::create_dir(&suite).unwrap();
    std::fs::copy("scenarios/empty10.ron", suite.join("empty10.ron")).unwrap();
    write(
        &suite,
        "wall.ron",
        r#"Scenario(name: "wall", world: (width: 20, height: 12, obstacles: [(min: (9, 0), max: (11, 4)), (min: (9, 6), max: (11, 12))]),
           robot: (max_reach: 3.0), start: (body: (3, 5)), goal: (body: (16, 5)), planner: (name: "greedy", inflate: 0))"#,
    );
    let planners = ["greedy", "astar", "wastar"];
    let o = reach(&[
        "bench",
        suite.to_str().unwrap(),
        "--planners",
        &planners.join(","),
        "--max-expansions",
        "3000",
        "--out",
        d.path().join("b").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let csv = std::fs::read_to_string(d.path().join("b/bench.csv")).unwrap();
    let mut seen = std::collections::BTreeSet::new();
    for row in csv.lines().skip(1) {
        let cols: Vec<&str> = row.split(',').collect();
        let (scenario, planner, status) = (cols[0], cols[1], cols[2]);
        let plan = d.path().join(format!("{scenario}-{planner}.json"));
        let p = reach(&[
            "plan",
            suite.join(format!("{scenario}.ron")).to_str().unwrap(),
            "--planner",
            planner,
            "--max-expansions",
            "3000",
            "-o",
            plan.to_str().unwrap(),
        ]);
        let line = text(&p.stdout);
        let head = format!("{scenario}: {planner} {status}: ");
        assert!(line.starts_with(&head), "{head} | {line}");
        let v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&plan).unwrap()).unwrap();
        assert_eq!(v["status"], status, "{row}");
        assert!(VOCABULARY.contains(&status), "{row}");
        seen.insert(status.to_string());
    }
    // Several words, the feasible one among them.
    assert!(seen.contains("feasible") && seen.len() >= 3, "{seen:?}");
}

/// Stdout closed by its reader (`reach ... | head -1`) is a write error (exit 2), not a bug.
#[test]
fn a_closed_stdout_is_a_write_error_not_a_bug() {
    let (reader, writer) = std::io::pipe().unwrap();
    drop(reader);
    let o = Command::new(env!("CARGO_BIN_EXE_reach"))
        .args(["plan", "scenarios/empty10.ron"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdout(writer)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert_eq!(
        err,
        "reach: error: stdout was closed before the output was written\n"
    );
}

/// A user's binary (`cargo install --path .`, `cargo build --release`) never obeys
/// `REACH_DEBUG_FAULT`: the feature that lets it (crates/reach-cli/fault.rs) is no default
/// one. CI checks the released binary ignores the variable, too (.ci/run).
#[test]
fn fault_injection_is_not_a_default_feature() {
    let manifest =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/Cargo.toml")).unwrap();
    let features = manifest
        .split("\n[features]\n")
        .nth(1)
        .expect("Cargo.toml has [features]");
    let features = features.split("\n[").next().unwrap();
    assert!(features.contains("\nfault-injection = []"), "{features}");
    assert!(
        !features
            .lines()
            .any(|l| l.trim_start().starts_with("default")),
        "{features}"
    );
}

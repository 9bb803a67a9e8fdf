//! `auto` through the binary: Ctrl-C (SIGINT) ends the search and writes the best plan so
//! far, `auto` is the planner when neither the scenario nor a flag names one, `reach gen`
//! names it, and the summary line states the lower bound.

use crate::support::{reach, root, scenario, text};
use std::path::Path;
use std::process::{Child, Command, ExitStatus};
use std::time::{Duration, Instant};

fn tmp() -> tempfile::TempDir {
    tempfile::tempdir().expect("temp dir")
}

/// Waits for `child` at most `limit`; kills it and fails past that.
fn wait_at_most(child: &mut Child, limit: Duration) -> ExitStatus {
    let t = Instant::now();
    loop {
        if let Some(s) = child.try_wait().expect("try_wait") {
            return s;
        }
        if t.elapsed() > limit {
            let _ = child.kill();
            panic!("the planner did not stop within {limit:?} of SIGINT");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// Starts `reach plan` on cluttered with a long budget, sends SIGINT after `after`, and
/// returns the exit status, how long it took to stop, the output and the plan file.
fn interrupt(planner: &str, out: &Path, after: Duration) -> (ExitStatus, Duration, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_reach"))
        .args([
            "plan",
            &scenario("cluttered"),
            "--planner",
            planner,
            "--max-seconds",
            "120",
            "-o",
            out.to_str().unwrap(),
        ])
        .current_dir(root())
        .stdout(std::process::Stdio::piped())
        .spawn()
        .expect("reach runs");
    std::thread::sleep(after);
    let sent = Instant::now();
    // SAFETY: kill(2) on the pid of a child this test spawned and has not reaped.
    let r = unsafe { libc::kill(child.id() as libc::pid_t, libc::SIGINT) };
    assert_eq!(r, 0, "kill: {}", std::io::Error::last_os_error());
    let status = wait_at_most(&mut child, Duration::from_secs(30));
    let stopped = sent.elapsed();
    let mut stdout = String::new();
    use std::io::Read;
    child
        .stdout
        .take()
        .unwrap()
        .read_to_string(&mut stdout)
        .unwrap();
    (status, stopped, stdout)
}

#[test]
fn sigint_ends_auto_and_writes_its_best_plan() {
    let d = tmp();
    let out = d.path().join("cluttered.json");
    // Cluttered's proof takes auto far longer than 120 s would allow at 2 s: it is running.
    let (status, stopped, stdout) = interrupt("auto", &out, Duration::from_secs(2));
    assert_eq!(status.code(), Some(0), "exit code; stdout: {stdout}");
    assert!(stopped < Duration::from_secs(30));
    assert!(
        stdout.contains("interrupted (cancelled) before a proof of optimality"),
        "{stdout}"
    );
    let plan: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out).expect("plan written")).unwrap();
    assert_eq!(plan["reached_goal"], true);
    assert!(["bounded", "feasible"].contains(&plan["status"].as_str().unwrap()));
    assert!(plan["message"].as_str().unwrap().contains("interrupted"));
    let lb = plan["lower_bound"].as_u64().expect("a lower bound");
    let n = plan["steps"].as_array().unwrap().len() as u64;
    assert!(
        lb <= 45 && lb < n,
        "bound {lb}, plan {n}: cluttered's optimum is 45"
    );
    let check = reach(&["check", out.to_str().unwrap()]);
    assert_eq!(check.status.code(), Some(0), "{}", text(&check.stdout));
}

#[test]
fn sigint_ends_astar_with_the_budget_code() {
    let d = tmp();
    let out = d.path().join("cluttered.json");
    // An earlier plan under that name: an interrupted run without a plan leaves it as it was.
    let earlier = b"an earlier run's plan";
    std::fs::write(&out, earlier).unwrap();
    let (status, _, stdout) = interrupt("astar", &out, Duration::from_millis(1500));
    assert_eq!(status.code(), Some(3), "exit code; stdout: {stdout}");
    assert!(
        stdout.contains("budget_exhausted: budget exhausted (cancelled)"),
        "{stdout}"
    );
    assert_eq!(std::fs::read(&out).unwrap(), earlier, "nothing is written");
    let names: Vec<_> = std::fs::read_dir(d.path()).unwrap().collect();
    assert_eq!(names.len(), 1, "no staging left: {names:?}");
}

#[test]
fn auto_is_the_planner_when_none_is_named_and_states_its_bound() {
    let d = tmp();
    let s = d.path().join("plain.ron");
    std::fs::write(
        &s,
        r#"Scenario(name: "plain", world: (width: 12, height: 12), robot: (max_reach: 3.0), start: (body: (3, 3)), goal: (body: (8, 8)))"#,
    )
    .unwrap();
    let out = d.path().join("p.json");
    let o = reach(&["plan", s.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let line = text(&o.stdout);
    assert!(
        line.starts_with("plain: auto optimal: reached the goal (optimal): "),
        "{line}"
    );
    let plan: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    let n = plan["steps"].as_array().unwrap().len();
    assert!(
        line.contains(&format!(": {n} actions, optimal, ")),
        "{line}"
    );
    assert_eq!(plan["lower_bound"].as_u64(), Some(n as u64));
    assert_eq!(plan["planner"], "auto");
}

#[test]
fn a_bounded_plan_states_its_gap() {
    // Three expansions: the first plan stands, with the tables' bound below it.
    let o = reach(&[
        "plan",
        &scenario("cluttered"),
        "--planner",
        "auto",
        "--max-expansions",
        "3",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let line = text(&o.stdout);
    assert!(line.starts_with("cluttered: auto bounded: "), "{line}");
    assert!(
        line.contains(" actions, optimum >= ") && line.contains("%), 0 subgoals"),
        "{line}"
    );
}

#[test]
fn gen_scenarios_name_auto() {
    let d = tmp();
    let o = reach(&[
        "gen",
        "--seed",
        "7",
        "--count",
        "1",
        "--out",
        d.path().to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let f = std::fs::read_to_string(d.path().join("rand-7.ron")).unwrap();
    assert!(f.contains("name: \"auto\""), "{f}");
    assert!(f.contains("--planner auto"), "{f}");
}

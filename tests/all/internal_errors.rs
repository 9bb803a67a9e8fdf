//! A bug (a panic, or a plan the independent checker rejects) exits 4 in every command, with
//! one paragraph asking for a report and never a backtrace. The faults are injected with
//! `REACH_DEBUG_FAULT` (see `crates/reach-cli/fault.rs`), which only a binary built with the
//! `fault-injection` feature obeys (the README's test command turns it on); without it these
//! tests are reported ignored, and under CI=true they fail.

use std::path::Path;
use std::process::{Command, Output};

fn reach_with_fault(fault: &str, dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_reach"))
        .args(args)
        .current_dir(dir)
        .env("REACH_DEBUG_FAULT", fault)
        // A user's backtrace setting must not bring the backtrace back.
        .env("RUST_BACKTRACE", "full")
        .output()
        .expect("reach runs")
}

fn scenario(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenarios")
        .join(name)
        .display()
        .to_string()
}

/// Exit 4 and stderr one paragraph: an internal error with a request to report it.
fn assert_reported_bug(o: &Output, what: &str) {
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(4), "{what}: {err}");
    assert!(
        err.starts_with("reach: internal error: ") && err.ends_with('\n'),
        "{what}: {err}"
    );
    assert_eq!(err.lines().count(), 1, "{what}: not one paragraph: {err}");
    assert!(err.contains("please report it"), "{what}: {err}");
    for noise in [
        "stack backtrace",
        "RUST_BACKTRACE",
        "panicked at",
        "rust_begin_unwind",
    ] {
        assert!(!err.contains(noise), "{what}: {noise}: {err}");
    }
}

#[test]
#[cfg_attr(
    not(feature = "fault-injection"),
    ignore = "needs --features fault-injection"
)]
fn a_panic_exits_4_with_one_paragraph_and_no_backtrace() {
    let d = tempfile::tempdir().unwrap();
    let sc = scenario("empty10.ron");
    for args in [
        &["plan", sc.as_str()][..],
        &["check", "nothing.json"],
        &["gen", "--seed", "1", "--out", "maps"],
    ] {
        let o = reach_with_fault("panic", d.path(), args);
        assert_reported_bug(&o, &args.join(" "));
    }
}

#[test]
#[cfg_attr(
    not(feature = "fault-injection"),
    ignore = "needs --features fault-injection"
)]
fn a_panic_in_a_bench_worker_exits_4_once() {
    let d = tempfile::tempdir().unwrap();
    let o = reach_with_fault(
        "worker-panic",
        d.path(),
        &[
            "bench",
            "--gen",
            "0,4",
            "--planners",
            "greedy",
            "--jobs",
            "2",
        ],
    );
    assert_reported_bug(&o, "bench");
}

#[test]
#[cfg_attr(
    not(feature = "fault-injection"),
    ignore = "needs --features fault-injection"
)]
fn a_plan_the_checker_rejects_exits_4_in_plan_run_render_and_bench() {
    let d = tempfile::tempdir().unwrap();
    let sc = scenario("empty10.ron");
    for args in [
        &["plan", sc.as_str()][..],
        &["run", sc.as_str(), "--out", "o"],
        &["render", sc.as_str(), "-o", "a.gif"],
    ] {
        let o = reach_with_fault("reject-plan", d.path(), args);
        assert_reported_bug(&o, &args.join(" "));
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(
            err.contains("planner `greedy` produced a plan the checker rejects"),
            "{err}"
        );
    }
    let o = reach_with_fault(
        "reject-plan",
        d.path(),
        &[
            "bench",
            "--gen",
            "0,2",
            "--planners",
            "greedy",
            "--out",
            "b",
        ],
    );
    assert_reported_bug(&o, "bench");
    let csv = std::fs::read_to_string(d.path().join("b/bench.csv")).unwrap();
    assert!(csv.lines().nth(1).unwrap().contains(",FAILED,"), "{csv}");
}

/// CI runs the tests above: its test command (the README's) must turn the feature on, so
/// under CI=true a build without it fails here.
#[cfg(not(feature = "fault-injection"))]
#[test]
fn ci_builds_the_binary_with_fault_injection() {
    assert!(
        std::env::var_os("CI").is_none_or(|v| v != "true"),
        "CI=true: the internal-error tests need `--features fault-injection`"
    );
}

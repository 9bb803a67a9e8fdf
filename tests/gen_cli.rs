//! `reach gen` end to end: generate, plan every map under the strict profile, check every
//! plan.

use std::process::{Command, Output};

fn reach(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_reach"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("reach runs")
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

#[test]
fn gen_plan_check() {
    let d = tempfile::tempdir().expect("tempdir");
    let dir = d.path().join("maps");
    let dir_s = dir.to_str().expect("utf8");
    let o = reach(&[
        "gen",
        "--seed",
        "100",
        "--count",
        "4",
        "--out",
        dir_s,
        "--constraints",
        "strict",
        "--anchor-density",
        "0.5",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    assert_eq!(
        text(&o.stdout),
        format!("wrote 4 scenarios (seeds 100..=103) to {dir_s}\n")
    );
    for seed in 100..104 {
        let scenario = dir.join(format!("rand-{seed}.ron"));
        let plan = dir.join(format!("rand-{seed}.json"));
        let o = reach(&[
            "plan",
            scenario.to_str().expect("utf8"),
            "-o",
            plan.to_str().expect("utf8"),
        ]);
        // Greedy under strict usually gets stuck (exit 1), but it writes the partial plan.
        assert!(
            matches!(o.status.code(), Some(0 | 1)),
            "{}",
            text(&o.stderr)
        );
        let o = reach(&["check", plan.to_str().expect("utf8")]);
        assert_eq!(o.status.code(), Some(0), "{}", text(&o.stdout));
        assert!(text(&o.stdout).contains("legal under `strict`"));
    }
}

#[test]
fn gen_refuses_bad_flags_with_exit_2() {
    let d = tempfile::tempdir().expect("tempdir");
    let o = reach(&[
        "gen",
        "--seed",
        "1",
        "--out",
        d.path().to_str().expect("utf8"),
        "--min-size",
        "0",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(
        text(&o.stderr),
        "reach: error: obstacle sides 0..8 must satisfy 1 <= min <= max <= size (40)\n"
    );
}

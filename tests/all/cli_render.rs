//! End-to-end tests of `reach run`, `reach render` and `reach diff`.

use crate::support::{reach_in as reach, scenario, text};
use std::process::Command;

#[test]
fn run_writes_gif_frames_and_plan_and_a_summary() {
    let d = tempfile::tempdir().unwrap();
    // A stale frame of a longer, older animation must go.
    std::fs::create_dir_all(d.path().join("out/empty10/frames")).unwrap();
    std::fs::write(d.path().join("out/empty10/frames/0999.png"), b"old").unwrap();
    let o = reach(d.path(), &["run", &scenario("empty10")]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let line = text(&o.stdout);
    assert!(
        line.starts_with("empty10: 20 frames, out/empty10.gif "),
        "{line}"
    );
    assert!(line.trim_end().ends_with(" s"), "{line}");
    assert!(text(&o.stderr).is_empty(), "no progress bar off a terminal");
    let out = d.path().join("out");
    let gif = std::fs::read(out.join("empty10.gif")).unwrap();
    assert!(gif.starts_with(b"GIF89a") && gif.ends_with(b";"));
    assert!(out.join("empty10.plan.json").is_file());
    let frames = std::fs::read_dir(out.join("empty10/frames"))
        .unwrap()
        .count();
    assert_eq!(frames, 20);
    assert!(out.join("empty10/frames/0019.png").is_file());
}

#[test]
fn render_a_plan_file_to_gif_frames_and_svg() {
    let d = tempfile::tempdir().unwrap();
    let plan = d.path().join("p.json");
    let o = reach(
        d.path(),
        &["plan", &scenario("empty10"), "-o", plan.to_str().unwrap()],
    );
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let o = reach(
        d.path(),
        &[
            "render",
            "p.json",
            "-o",
            "a.gif",
            "--frames",
            "f",
            "--svg",
            "a.svg",
            "--frame-ms",
            "50",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    assert!(d.path().join("a.gif").is_file());
    assert!(d.path().join("f/0000.png").is_file());
    let svg = std::fs::read_to_string(d.path().join("a.svg")).unwrap();
    assert!(svg.contains("State Grid Representation"));
    // The same plan drawn twice gives the same frames: diff says so, with exit 0.
    let o = reach(d.path(), &["render", "p.json", "--frames", "g"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let o = reach(d.path(), &["diff", "f", "g"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stdout));
    assert!(text(&o.stdout).contains("20 frames compared, 20 same, 0 not"));
}

#[test]
fn diff_exit_codes_tell_changed_from_missing() {
    let d = tempfile::tempdir().unwrap();
    let o = reach(d.path(), &["render", &scenario("empty10"), "--frames", "a"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    std::fs::create_dir(d.path().join("b")).unwrap();
    for f in ["0000.png", "0001.png"] {
        std::fs::copy(d.path().join("a").join(f), d.path().join("b").join(f)).unwrap();
    }
    // 0001 replaced by another frame: differs; the rest missing.
    std::fs::copy(d.path().join("a/0005.png"), d.path().join("b/0001.png")).unwrap();
    let o = reach(d.path(), &["diff", "a", "b", "--out", "d"]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o.stdout));
    assert!(text(&o.stdout).contains("0002.png         missing from the actual folder"));
    for f in std::fs::read_dir(d.path().join("a")).unwrap() {
        let f = f.unwrap().file_name();
        if f != "0000.png" && f != "0001.png" {
            std::fs::remove_file(d.path().join("a").join(f)).unwrap();
        }
    }
    let o = reach(d.path(), &["diff", "a", "b", "--out", "d"]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o.stdout));
    assert!(text(&o.stdout).contains("0001.png"));
    assert!(d.path().join("d/0001.png").is_file());
    let o = reach(d.path(), &["diff", "a", "b", "--tolerance", "255"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stdout));
}

#[test]
fn render_refuses_an_unknown_input_kind() {
    let d = tempfile::tempdir().unwrap();
    std::fs::write(d.path().join("x.txt"), "hello").unwrap();
    let o = reach(d.path(), &["render", "x.txt"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).contains("x.txt: expected a plan (.json, .ron) or a scenario (.ron)"));
}

#[test]
fn a_run_killed_mid_render_leaves_the_previous_outputs_whole() {
    let d = tempfile::tempdir().unwrap();
    let o = reach(d.path(), &["run", &scenario("cluttered")]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let out = d.path().join("out");
    let gif = std::fs::read(out.join("cluttered.gif")).unwrap();
    // Kill later runs at a few moments (SIGKILL): wherever it lands, every output path
    // holds a whole file, the old one or the new one.
    for ms in [20, 80, 160, 320] {
        let mut child = Command::new(env!("CARGO_BIN_EXE_reach"))
            .args(["run", &scenario("cluttered")])
            .current_dir(d.path())
            .stdout(std::process::Stdio::null())
            .spawn()
            .unwrap();
        std::thread::sleep(std::time::Duration::from_millis(ms));
        let _ = child.kill();
        let _ = child.wait();
        assert_eq!(std::fs::read(out.join("cluttered.gif")).unwrap(), gif);
        let o = reach(
            d.path(),
            &["diff", "out/cluttered/frames", "out/cluttered/frames"],
        );
        assert_eq!(
            o.status.code(),
            Some(0),
            "after {ms} ms: {}",
            text(&o.stdout)
        );
        assert!(
            text(&o.stdout).contains("99 frames compared, 99 same"),
            "after {ms} ms: {}",
            text(&o.stdout)
        );
    }
}

/// `reach render` reads a `.ron` input once and tells a plan from a scenario by parsing it:
/// a RON plan file is drawn as a plan, and a scenario naming a map finds it beside itself
/// (not in the current folder), as `reach plan` does.
#[test]
fn render_tells_a_ron_plan_from_a_scenario_and_finds_a_scenarios_map() {
    let d = tempfile::tempdir().unwrap();
    let plan = d.path().join("p.ron");
    let o = reach(
        d.path(),
        &[
            "plan",
            &scenario("empty10"),
            "--planner",
            "greedy",
            "-o",
            plan.to_str().unwrap(),
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let o = reach(d.path(), &["render", "p.ron", "--svg", "p.svg"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    assert_eq!(text(&o.stdout), "empty10: overview figure p.svg\n");
    // Run from the temporary folder: the map lab.yaml lies beside the scenario only.
    let o = reach(
        d.path(),
        &[
            "render",
            &scenario("lab"),
            "--svg",
            "lab.svg",
            "--planner",
            "greedy",
            "--max-expansions",
            "2000",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    assert!(d.path().join("lab.svg").is_file());
}

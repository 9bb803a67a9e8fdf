//! `reach bench --vary`: a design study through the built binary. The suite runs once per
//! value (the cross product for several fields), bench.csv gains a column per field and
//! `success`, the summary a study table, and study.png is written; the same run twice gives
//! the same bytes; shards and `bench merge` carry the columns; bad fields and values are
//! refused with nothing written. Expansion budgets only, so the rows are deterministic.

use crate::support::{reach_in, scenario_path, text};
use std::path::Path;

/// The strict empty 10x10 world in a folder of its own, the suite of these tests.
fn suite_dir(dir: &Path) -> String {
    std::fs::create_dir_all(dir.join("maps")).unwrap();
    std::fs::copy(
        scenario_path("empty10-strict"),
        dir.join("maps/empty10-strict.ron"),
    )
    .unwrap();
    "maps".into()
}

fn bench(dir: &Path, extra: &[&str]) {
    let maps = suite_dir(dir);
    let mut args = vec![
        "bench",
        &maps,
        "--planners",
        "greedy-recover",
        "--max-expansions",
        "50000",
        "--no-timing",
        "--jobs",
        "2",
    ];
    args.extend_from_slice(extra);
    let o = reach_in(dir, &args);
    assert_eq!(o.status.code(), Some(0), "{args:?}: {}", text(&o.stderr));
}

fn read(dir: &Path, file: &str) -> String {
    std::fs::read_to_string(dir.join(file)).unwrap_or_else(|e| panic!("{file}: {e}"))
}

#[test]
fn a_two_value_study_gives_a_row_per_value_a_column_per_field_and_a_chart() {
    let d = tempfile::tempdir().unwrap();
    let vary = [
        "--vary",
        "robot.mass=2,20,500",
        "--vary",
        "robot.gravity=(0.0, -1.0)",
    ];
    bench(d.path(), &[&vary[..], &["--out", "a"]].concat());
    let csv = read(d.path(), "a/bench.csv");
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(
        lines[0],
        "robot.mass,robot.gravity,scenario,planner,status,actions,expanded,recoveries,checked,lower_bound,success,seconds"
    );
    assert_eq!(lines.len(), 4, "{csv}");
    assert!(lines[1].starts_with("2,\"(0.0, -1.0)\",empty10-strict,greedy-recover,feasible,"));
    assert!(lines[2].starts_with("20,\"(0.0, -1.0)\",empty10-strict,greedy-recover,feasible,"));
    // 500 kg at 1 m/s^2: no stance holds the start, which the planner and the checker say.
    assert_eq!(
        lines[3],
        "500,\"(0.0, -1.0)\",empty10-strict,greedy-recover,invalid_start,0,0,0,ok,,,0.000000"
    );
    // The heavier robot is likelier to lose a grasp: success falls, and is the plan file's.
    let success = |l: &str| -> f64 { l.split(',').rev().nth(1).unwrap().parse().unwrap() };
    assert!(success(lines[1]) > success(lines[2]), "{csv}");
    assert!(success(lines[1]) > 0.0 && success(lines[1]) <= 1.0);
    let summary = read(d.path(), "a/summary.md");
    assert!(
        summary.contains("Design study: robot.mass = 2, 20, 500; robot.gravity = (0.0, -1.0)."),
        "{summary}"
    );
    assert!(summary.contains(
        "greedy-recover, robot.gravity = (0.0, -1.0): the largest robot.mass at which every map was solved: `20`; at which at least half were: `20`."
    ), "{summary}");
    let png = std::fs::read(d.path().join("a/study.png")).unwrap();
    assert!(png.starts_with(b"\x89PNG"));
    // The same study again: the same bytes, chart included (the summary but its wall time).
    bench(d.path(), &[&vary[..], &["--out", "b"]].concat());
    for f in ["bench.csv", "study.png", "bench.png"] {
        assert!(
            std::fs::read(d.path().join("a").join(f)).unwrap()
                == std::fs::read(d.path().join("b").join(f)).unwrap(),
            "{f} differs"
        );
    }
    let timeless = |s: String| -> String {
        s.lines()
            .filter(|l| !l.starts_with("Wall time"))
            .collect::<Vec<_>>()
            .join("\n")
    };
    assert_eq!(timeless(summary), timeless(read(d.path(), "b/summary.md")));
    // A run without --vary into that folder: its set has no study, so no chart stays.
    bench(d.path(), &["--out", "b"]);
    assert!(!d.path().join("b/study.png").exists());
    assert!(!read(d.path(), "b/bench.csv").starts_with("robot.mass"));
}

#[test]
fn a_study_without_load_has_an_empty_success_and_shards_merge_to_the_whole() {
    let d = tempfile::tempdir().unwrap();
    // Two maps: the strict world twice, under two names.
    suite_dir(d.path());
    let text_of = std::fs::read_to_string(d.path().join("maps/empty10-strict.ron")).unwrap();
    std::fs::write(
        d.path().join("maps/other.ron"),
        text_of.replace("name: \"empty10-strict\"", "name: \"other\""),
    )
    .unwrap();
    let vary = ["--vary", "robot.max_reach=4.5,5"];
    bench(d.path(), &[&vary[..], &["--out", "whole"]].concat());
    let whole = read(d.path(), "whole/bench.csv");
    assert_eq!(whole.lines().count(), 1 + 2 * 2, "{whole}");
    // No mass, load or grasps: no success probability.
    assert!(
        whole.lines().skip(1).all(|l| l.ends_with(",,0.000000")),
        "{whole}"
    );
    for s in ["1/2", "2/2"] {
        bench(
            d.path(),
            &[&vary[..], &["--shard", s, "--out", "shards"]].concat(),
        );
    }
    let cat = read(d.path(), "shards/bench.shard-1-of-2.csv")
        + &read(d.path(), "shards/bench.shard-2-of-2.csv");
    assert_eq!(cat, whole);
    assert!(d.path().join("shards/study.shard-1-of-2.png").is_file());
    let o = reach_in(d.path(), &["bench", "merge", "shards", "--out", "merged"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    assert_eq!(read(d.path(), "merged/bench.csv"), whole);
    assert_eq!(
        std::fs::read(d.path().join("merged/study.png")).unwrap(),
        std::fs::read(d.path().join("whole/study.png")).unwrap()
    );
    // A shard of another study is refused, naming the difference.
    bench(
        d.path(),
        &[
            "--vary",
            "robot.max_reach=4.5",
            "--shard",
            "2/2",
            "--out",
            "other",
        ],
    );
    let o = reach_in(
        d.path(),
        &["bench", "merge", "shards", "other", "--out", "m2"],
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(
        text(&o.stderr).contains("varied fields `robot.max_reach=4.5,5` vs `robot.max_reach=4.5`"),
        "{}",
        text(&o.stderr)
    );
}

#[test]
fn bad_fields_and_values_are_refused_and_nothing_is_written() {
    let d = tempfile::tempdir().unwrap();
    let maps = suite_dir(d.path());
    let cases: &[(&str, &str)] = &[
        (
            "robot.masss=5",
            "reach: error: --vary `robot.masss=5`: `robot` has no field `masss`; its fields are `max_reach`, `boom_min`, `boom_max`, `extend_speed`, `extend_accel`, `swivel_rate`, `swivel_accel`, `body_speed`, `body_accel`, `grasp_s`, `release_s`, `tension_min`, `tension_min_stepping`, `tension_max`, `load`, `mass`, `gravity`\n",
        ),
        (
            "robot.mass=5,-1",
            "reach: error: --vary `robot.mass=-1`: empty10-strict: `robot.mass` is -1; it must be from 0 to 1e6 kg\n",
        ),
        (
            "robot.gravity=(0.0,-1.0),(0.0,-3.71",
            "reach: error: --vary `robot.gravity=(0.0,-1.0),(0.0,-3.71`: a bracket is not closed (`)` missing)\n",
        ),
        (
            "planner.name=astar",
            "reach: error: --vary `planner.name=astar`: `planner.name` is not a field of the scenario's `robot` or `world`: give a dotted path such as robot.mass, robot.gravity or world.grasp.mean\n",
        ),
    ];
    for (vary, want) in cases {
        let o = reach_in(
            d.path(),
            &[
                "bench",
                &maps,
                "--planners",
                "greedy",
                "--vary",
                vary,
                "--out",
                "o",
            ],
        );
        assert_eq!(o.status.code(), Some(2), "{vary}");
        assert_eq!(text(&o.stderr), *want, "{vary}");
        assert!(o.stdout.is_empty(), "{vary}");
        assert!(
            !d.path().join("o").exists(),
            "{vary}: something was written"
        );
    }
}

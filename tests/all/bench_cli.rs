//! `reach bench`: the CSV does not depend on --jobs, shards concatenate to the whole suite,
//! and bad input gets exact errors with exit 2. Small suites and expansion budgets only, so
//! the rows are deterministic and the test stays fast in debug builds.

use crate::support::{reach_in, text};
use std::path::Path;

const SUITE: &[&str] = &[
    "bench",
    "--gen",
    "0,6",
    "--planners",
    "greedy,greedy-recover",
    "--max-expansions",
    "50000",
];

fn run_suite(dir: &Path, out: &str, extra: &[&str]) -> String {
    let mut args: Vec<&str> = SUITE.to_vec();
    args.extend_from_slice(&["--out", out]);
    args.extend_from_slice(extra);
    let o = reach_in(dir, &args);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    std::fs::read_to_string(dir.join(out).join(csv_name(extra))).expect("csv written")
}

fn csv_name(extra: &[&str]) -> String {
    match extra.iter().position(|a| *a == "--shard") {
        Some(i) => {
            let (a, b) = extra[i + 1].split_once('/').unwrap();
            format!("bench.shard-{a}-of-{b}.csv")
        }
        None => "bench.csv".into(),
    }
}

/// The CSV without its last column (seconds).
fn without_seconds(csv: &str) -> String {
    csv.lines()
        .map(|l| l.rsplit_once(',').expect("columns").0)
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn csv_is_the_same_for_any_number_of_jobs_and_shards_concatenate() {
    let d = tempfile::tempdir().unwrap();
    let one = run_suite(d.path(), "j1", &["--jobs", "1"]);
    let two = run_suite(d.path(), "j2", &["--jobs", "2"]);
    assert_eq!(without_seconds(&one), without_seconds(&two));
    assert_eq!(one.lines().count(), 1 + 6 * 2);
    assert!(one.starts_with(
        "scenario,planner,status,actions,expanded,recoveries,checked,lower_bound,seconds\n"
    ));
    assert!(one.lines().skip(1).all(|l| l.contains(",ok,")), "{one}");
    assert!(d.path().join("j1/bench.png").is_file());
    assert!(std::fs::read_to_string(d.path().join("j1/summary.md"))
        .unwrap()
        .contains("12 of 12 plans (partial ones included) pass `reach check`."));
    let mut cat = String::new();
    for s in ["1/3", "2/3", "3/3"] {
        cat.push_str(&run_suite(
            d.path(),
            "shards",
            &["--jobs", "2", "--shard", s],
        ));
    }
    assert_eq!(without_seconds(&cat), without_seconds(&one));
}

#[test]
fn bad_bench_input_gets_exact_errors() {
    let d = tempfile::tempdir().unwrap();
    std::fs::create_dir(d.path().join("empty")).unwrap();
    let cases: &[(&[&str], &str)] = &[
        (
            &["bench", "--gen", "0,2", "--shard", "0/2"],
            "reach: error: --shard `0/2` must be I/N with 1 <= I <= N (for example 1/4), slurm (the shard of this Slurm job-array task), or slurm/N@B (of a study of N shards whose array index B is shard 1)\n",
        ),
        (
            &["bench", "--gen", "0,2", "--shard", "3/2"],
            "reach: error: --shard `3/2` must be I/N with 1 <= I <= N (for example 1/4), slurm (the shard of this Slurm job-array task), or slurm/N@B (of a study of N shards whose array index B is shard 1)\n",
        ),
        (
            &["bench", "--gen", "0,2", "--planners", "greedy,nope"],
            "reach: error: --planners: unknown planner `nope` (known: auto, greedy, greedy-recover, bfs-tree, bfs, iddfs, astar, wastar, hybrid)\n",
        ),
        (
            &["bench", "--gen", "0,2", "--planners", "greedy,greedy"],
            "reach: error: --planners: `greedy` is named twice\n",
        ),
        (
            &["bench", "--gen", "0,2", "--planners", "greedy-recover:sideways"],
            "reach: error: --planners: unknown stance `sideways` in `greedy-recover:sideways` (known: default, body_only, tailored)\n",
        ),
        (
            &["bench", "--gen", "5"],
            "reach: error: --gen `5` must be SEED,COUNT with COUNT from 1 to 100000\n",
        ),
        (
            &["bench", "--gen", "0,0"],
            "reach: error: --gen `0,0` must be SEED,COUNT with COUNT from 1 to 100000\n",
        ),
        (
            &["bench", "empty"],
            "reach: error: empty: no .ron scenario files\n",
        ),
        (
            &["bench"],
            "reach: error: give a folder of scenarios or --gen SEED,COUNT\n",
        ),
        (
            &["bench", "--gen", "0,2", "--jobs", "0"],
            "reach: error: --jobs must be at least 1\n",
        ),
        (
            &["bench", "--gen", "0,2", "--max-seconds", "0"],
            "reach: error: --max-seconds 0 must be a positive number\n",
        ),
        (
            &["bench", "--gen", "0,2", "--constraints", "loose"],
            "reach: error: --constraints: unknown constraint profile `loose` (known: paper, strict)\n",
        ),
        (
            &["bench", "--gen", "0,1", "--shard", "1/2"],
            "reach: error: shard 1/2 of 1 scenarios: no scenarios to run\n",
        ),
    ];
    for (args, want) in cases {
        let o = reach_in(d.path(), args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        assert_eq!(text(&o.stderr), *want, "{args:?}");
        assert!(o.stdout.is_empty(), "{args:?}");
    }
}

//! `reach bench --shard slurm` and `reach bench merge`: shards taken from a Slurm job
//! array's variables (set on the child process here), and merged back into the files of a
//! single run of the whole suite. Small suites with expansion budgets, so the rows are
//! deterministic.

use crate::support::text;
use std::path::Path;
use std::process::{Command, Output};

const SUITE: &[&str] = &[
    "bench",
    "--gen",
    "0,8",
    "--planners",
    "greedy,greedy-recover",
    "--max-expansions",
    "50000",
    "--jobs",
    "2",
];

/// An environment variable: name, value.
type Var = (&'static str, &'static str);

/// Runs `reach` in `dir` with `env` and none of the caller's SLURM_* variables.
fn reach_env(dir: &Path, args: &[&str], env: &[(&str, &str)]) -> Output {
    let mut c = Command::new(env!("CARGO_BIN_EXE_reach"));
    for (k, _) in std::env::vars() {
        if k.starts_with("SLURM_") {
            c.env_remove(k);
        }
    }
    c.args(args)
        .envs(env.iter().copied())
        .current_dir(dir)
        .output()
        .expect("reach runs")
}

/// Runs the suite (plus `extra`) into `out`; must exit 0.
fn bench(dir: &Path, out: &str, extra: &[&str], env: &[(&str, &str)]) {
    let mut args: Vec<&str> = SUITE.to_vec();
    args.extend_from_slice(extra);
    args.extend_from_slice(&["--out", out]);
    let o = reach_env(dir, &args, env);
    assert_eq!(o.status.code(), Some(0), "{args:?}: {}", text(&o.stderr));
}

/// Runs `reach bench merge` with `args`; its exit code and stderr.
fn merge(dir: &Path, args: &[&str]) -> (Option<i32>, String) {
    let mut all = vec!["bench", "merge"];
    all.extend_from_slice(args);
    let o = reach_env(dir, &all, &[]);
    (o.status.code(), text(&o.stderr))
}

fn read(dir: &Path, file: &str) -> Vec<u8> {
    std::fs::read(dir.join(file)).unwrap_or_else(|e| panic!("{file}: {e}"))
}

fn read_text(dir: &Path, file: &str) -> String {
    String::from_utf8(read(dir, file)).unwrap()
}

/// The CSV without its last column (seconds).
fn without_seconds(csv: &str) -> String {
    csv.lines()
        .map(|l| l.rsplit_once(',').expect("columns").0)
        .collect::<Vec<_>>()
        .join("\n")
}

/// The summary without its last line (the wall time, which differs from run to run).
fn without_wall_line(md: &str) -> &str {
    let body = md.strip_suffix('\n').unwrap();
    let (head, last) = body.rsplit_once('\n').unwrap();
    assert!(last.starts_with("Wall time "), "{last}");
    head
}

/// The variables of task `id` of `--array=MIN-MAX` (job 41).
fn slurm_task(
    id: &'static str,
    min: &'static str,
    max: &'static str,
) -> Vec<(&'static str, &'static str)> {
    vec![
        ("SLURM_ARRAY_JOB_ID", "41"),
        ("SLURM_ARRAY_TASK_ID", id),
        ("SLURM_ARRAY_TASK_COUNT", "4"),
        ("SLURM_ARRAY_TASK_MIN", min),
        ("SLURM_ARRAY_TASK_MAX", max),
        ("SLURM_ARRAY_TASK_STEP", "1"),
    ]
}

#[test]
fn a_merge_of_four_shards_is_the_single_run_byte_for_byte() {
    let d = tempfile::tempdir().unwrap();
    let p = d.path();
    bench(p, "single", &["--no-timing"], &[]);
    for i in 1..=4 {
        let s = format!("{i}/4");
        bench(p, &format!("s{i}"), &["--no-timing", "--shard", &s], &[]);
    }
    // Folders in any order.
    let (code, err) = merge(p, &["s3", "s1", "s4", "s2", "--out", "merged"]);
    assert_eq!(code, Some(0), "{err}");
    let single = p.join("single");
    let merged = p.join("merged");
    assert_eq!(read(&merged, "bench.csv"), read(&single, "bench.csv"));
    assert_eq!(read(&merged, "bench.png"), read(&single, "bench.png"));
    let (a, b) = (
        read_text(&merged, "summary.md"),
        read_text(&single, "summary.md"),
    );
    assert_eq!(without_wall_line(&a), without_wall_line(&b));
    assert!(a.contains(" in all over 4 shards (the longest "), "{a}");
    assert!(
        a.contains("16 of 16 plans (partial ones included) pass `reach check`."),
        "{a}"
    );
    // The shards' CSVs still concatenate to the whole.
    let cat: Vec<u8> = (1..=4)
        .flat_map(|i| {
            read(
                &p.join(format!("s{i}")),
                &format!("bench.shard-{i}-of-4.csv"),
            )
        })
        .collect();
    assert_eq!(cat, read(&single, "bench.csv"));
}

#[test]
fn a_timed_merge_equals_the_single_run_but_for_the_seconds() {
    let d = tempfile::tempdir().unwrap();
    let p = d.path();
    bench(p, "single", &[], &[]);
    for i in 1..=4 {
        bench(p, "shards", &["--shard", &format!("{i}/4")], &[]);
    }
    let (code, err) = merge(p, &["shards", "--out", "merged"]);
    assert_eq!(code, Some(0), "{err}");
    let csv = read_text(&p.join("merged"), "bench.csv");
    assert_eq!(
        without_seconds(&csv),
        without_seconds(&read_text(&p.join("single"), "bench.csv"))
    );
    assert_eq!(csv.lines().count(), 1 + 8 * 2);
}

#[test]
fn missing_duplicate_and_foreign_shards_are_named() {
    let d = tempfile::tempdir().unwrap();
    let p = d.path();
    for i in 1..=4 {
        bench(p, "a", &["--no-timing", "--shard", &format!("{i}/4")], &[]);
    }
    bench(p, "b", &["--no-timing", "--shard", "2/4"], &[]);
    let mut other: Vec<&str> = SUITE.to_vec();
    other[4] = "greedy";
    other.extend_from_slice(&["--no-timing", "--shard", "3/4", "--out", "c"]);
    assert_eq!(reach_env(p, &other, &[]).status.code(), Some(0));

    let cases: &[(&[&str], &str)] = &[
        (
            &["a", "b", "--out", "m"],
            "reach: error: shard 2 of 4 is there twice: a/bench.shard-2-of-4.ron and b/bench.shard-2-of-4.ron\n",
        ),
        (
            &["a", "c", "--out", "m"],
            "reach: error: c/bench.shard-3-of-4.ron is not of the same suite as a/bench.shard-1-of-4.ron: planners `greedy,greedy-recover` vs `greedy`\n",
        ),
        (
            &["b", "--out", "m"],
            "reach: error: shards 1, 3-4 of 4 are missing from b\n",
        ),
        (
            &["nothere", "--out", "m"],
            "reach: error: nothere: cannot read the folder: No such file or directory (os error 2)\n",
        ),
    ];
    for (args, want) in cases {
        assert_eq!(merge(p, args), (Some(2), want.to_string()), "{args:?}");
    }
    std::fs::remove_file(p.join("a/bench.shard-3-of-4.ron")).unwrap();
    assert_eq!(
        merge(p, &["a", "--out", "m"]),
        (
            Some(2),
            "reach: error: shard 3 of 4 is missing from a\n".to_string()
        )
    );
    // A shard's CSV must be the CSV of its manifest's rows.
    let csv = p.join("a/bench.shard-4-of-4.csv");
    let mut bytes = std::fs::read(&csv).unwrap();
    bytes.truncate(bytes.len() - 5);
    std::fs::write(&csv, bytes).unwrap();
    assert_eq!(
        merge(p, &["a", "b", "--out", "m"]),
        (
            Some(2),
            "reach: error: a/bench.shard-4-of-4.csv: not the CSV of the rows in bench.shard-4-of-4.ron (edited, truncated or written by another run)\n"
                .to_string()
        )
    );
    assert!(!p.join("m").exists(), "a refused merge writes nothing");
}

#[test]
fn slurm_shards_come_from_the_array_variables() {
    let d = tempfile::tempdir().unwrap();
    let p = d.path();
    bench(p, "fixed", &["--no-timing", "--shard", "2/4"], &[]);
    // --array=1-4, task 2; and --array=0-3, task 1: both shard 2 of 4.
    bench(
        p,
        "one-based",
        &["--no-timing", "--shard", "slurm"],
        &slurm_task("2", "1", "4"),
    );
    bench(
        p,
        "zero-based",
        &["--no-timing", "--shard", "slurm"],
        &slurm_task("1", "0", "3"),
    );
    let want = read(&p.join("fixed"), "bench.shard-2-of-4.csv");
    for dir in ["one-based", "zero-based"] {
        assert_eq!(read(&p.join(dir), "bench.shard-2-of-4.csv"), want, "{dir}");
    }
    // A merge of array shards names the array indices to resubmit.
    for id in ["0", "3"] {
        bench(
            p,
            "zero-based",
            &["--no-timing", "--shard", "slurm"],
            &slurm_task(id, "0", "3"),
        );
    }
    assert_eq!(
        merge(p, &["zero-based", "--out", "m"]),
        (
            Some(2),
            "reach: error: shard 3 of 4 is missing from zero-based (Slurm array index 2 to resubmit)\n"
                .to_string()
        )
    );
}

#[test]
fn a_rerun_array_says_the_study_shape() {
    let d = tempfile::tempdir().unwrap();
    let p = d.path();
    bench(p, "fixed", &["--no-timing", "--shard", "3/4"], &[]);
    // sbatch --array=3 (a rerun of task 3 of --array=1-4): alone, the array is 1 task.
    let rerun = [
        ("SLURM_ARRAY_TASK_ID", "3"),
        ("SLURM_ARRAY_TASK_COUNT", "1"),
        ("SLURM_ARRAY_TASK_MIN", "3"),
        ("SLURM_ARRAY_TASK_MAX", "3"),
        ("SLURM_ARRAY_TASK_STEP", "1"),
    ];
    bench(p, "rerun", &["--no-timing", "--shard", "slurm/4@1"], &rerun);
    assert_eq!(
        read(&p.join("rerun"), "bench.shard-3-of-4.csv"),
        read(&p.join("fixed"), "bench.shard-3-of-4.csv")
    );
}

#[test]
fn arrays_that_are_no_study_are_refused() {
    let d = tempfile::tempdir().unwrap();
    let stepped = [
        ("SLURM_ARRAY_TASK_ID", "4"),
        ("SLURM_ARRAY_TASK_COUNT", "5"),
        ("SLURM_ARRAY_TASK_MIN", "0"),
        ("SLURM_ARRAY_TASK_MAX", "8"),
        ("SLURM_ARRAY_TASK_STEP", "2"),
    ];
    let gaps = [
        ("SLURM_ARRAY_TASK_ID", "17"),
        ("SLURM_ARRAY_TASK_COUNT", "2"),
        ("SLURM_ARRAY_TASK_MIN", "17"),
        ("SLURM_ARRAY_TASK_MAX", "63"),
    ];
    let outside = [("SLURM_ARRAY_TASK_ID", "5")];
    let not_a_number = [
        ("SLURM_ARRAY_TASK_ID", "2"),
        ("SLURM_ARRAY_TASK_COUNT", "4"),
        ("SLURM_ARRAY_TASK_MIN", "one"),
    ];
    let cases: &[(&str, &[Var], &str)] = &[
        (
            "slurm",
            &stepped,
            "reach: error: --shard slurm: the job array steps by 2 (SLURM_ARRAY_TASK_STEP=2, as from --array=0-9:2), so its indices are not a study's shards: submit consecutive indices (--array=1-N), or give the study's shape as slurm/N@B\n",
        ),
        (
            "slurm",
            &gaps,
            "reach: error: --shard slurm: the job array's 2 tasks do not fill its indices 17..63 (SLURM_ARRAY_TASK_COUNT=2, SLURM_ARRAY_TASK_MIN=17, SLURM_ARRAY_TASK_MAX=63), as in a rerun of some tasks (--array=17,63): give the study's shape as slurm/N@B\n",
        ),
        (
            "slurm",
            &[],
            "reach: error: --shard slurm: SLURM_ARRAY_TASK_ID is not set: this is not a task of a Slurm job array (submit with sbatch --array=1-N)\n",
        ),
        (
            "slurm",
            &not_a_number,
            "reach: error: --shard slurm: SLURM_ARRAY_TASK_MIN is `one`, not a whole number\n",
        ),
        (
            "slurm/4@1",
            &outside,
            "reach: error: --shard slurm/4@1: array index 5 (SLURM_ARRAY_TASK_ID) is not one of the study's shards: indices 1..4 are shards 1..4\n",
        ),
        (
            "slurm/4",
            &outside,
            "reach: error: --shard `slurm/4` must be I/N with 1 <= I <= N (for example 1/4), slurm (the shard of this Slurm job-array task), or slurm/N@B (of a study of N shards whose array index B is shard 1)\n",
        ),
    ];
    for (shard, env, want) in cases {
        let o = reach_env(d.path(), &["bench", "--gen", "0,8", "--shard", shard], env);
        assert_eq!(o.status.code(), Some(2), "{shard} {env:?}");
        assert_eq!(text(&o.stderr), *want, "{shard} {env:?}");
        assert!(o.stdout.is_empty());
    }
    assert!(!d.path().join("bench-out").exists());
}

//! Budgets as a user sees them, measured from outside the process: the `reach` binary's
//! peak resident memory (from `wait4`, the kernel's own account of the child) stays within
//! `--max-memory-mb` plus a small constant, and a search that runs out of budget while
//! holding only its seed plan says so and exits 3.

use std::path::Path;
use std::process::{Command, Stdio};

/// What the process may hold beyond `--max-memory-mb`: the binary, the world, allocator
/// slack, and the few megabytes a solve allocates between two checks of its ledger
/// (`docs/search.md`, "Budgets and defaults").
const MEMORY_SLACK_MIB: u64 = 32;

struct Run {
    code: Option<i32>,
    stdout: String,
    stderr: String,
    /// Peak resident set, KiB.
    peak_kib: u64,
}

/// Runs `reach` with `args` and waits for it with `wait4`, which reports the peak resident
/// set of that child alone.
fn reach_measured(args: &[&str]) -> Run {
    let dir = tempfile::tempdir().unwrap();
    let (out, err) = (dir.path().join("out"), dir.path().join("err"));
    let child = Command::new(env!("CARGO_BIN_EXE_reach"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdin(Stdio::null())
        .stdout(std::fs::File::create(&out).unwrap())
        .stderr(std::fs::File::create(&err).unwrap())
        .spawn()
        .expect("reach runs");
    let pid = child.id() as libc::pid_t;
    let mut status = 0;
    // SAFETY: an all-zero `rusage` is a valid value of that plain C struct, and both
    // pointers are to live locals for the duration of the call.
    let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
    let got = unsafe { libc::wait4(pid, &mut status, 0, &mut usage) };
    assert_eq!(got, pid, "wait4: {}", std::io::Error::last_os_error());
    std::mem::forget(child); // reaped above
    let code = libc::WIFEXITED(status).then(|| libc::WEXITSTATUS(status));
    Run {
        code,
        stdout: std::fs::read_to_string(&out).unwrap(),
        stderr: std::fs::read_to_string(&err).unwrap(),
        peak_kib: usage.ru_maxrss as u64,
    }
}

fn reach(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_reach"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("reach runs")
}

/// Writes `reach gen` scenarios into `dir` and returns the path of the one for `seed`.
fn generated(dir: &Path, seed: u32, extra: &[&str]) -> String {
    let seed = seed.to_string();
    let mut args = vec!["gen", "--seed", &seed, "--out", dir.to_str().unwrap()];
    args.extend_from_slice(extra);
    let o = reach(&args);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    dir.join(format!("rand-{seed}.ron"))
        .to_str()
        .unwrap()
        .to_string()
}

fn assert_within(run: &Run, budget_mib: u64, what: &str) {
    let limit_kib = (budget_mib + MEMORY_SLACK_MIB) * 1024;
    assert!(
        run.peak_kib <= limit_kib,
        "{what}: peak {} KiB over {budget_mib} MiB + {MEMORY_SLACK_MIB} MiB ({limit_kib} KiB); \
         exit {:?}, {}{}",
        run.peak_kib,
        run.code,
        run.stdout,
        run.stderr
    );
    assert_eq!(run.code, Some(3), "{what}: {}{}", run.stdout, run.stderr);
}

/// Weighted A* on a 133x133 world: its two pattern tables and the Dijkstra that fills them
/// fit a 256 MiB budget. The Dijkstra's queues once went uncounted (435 MiB peak at 256 MiB
/// before the scratch space was counted), and later kept every settled level's queue (391
/// MiB peak, at 512 MiB); with each level's queue freed once settled the peak is 118 MiB.
#[test]
fn wastar_tables_and_their_scratch_stay_within_the_memory_budget() {
    let dir = tempfile::tempdir().unwrap();
    let sc = generated(
        dir.path(),
        9401,
        &[
            "--size",
            "133",
            "--obstacles",
            "8",
            "--min-size",
            "6",
            "--max-size",
            "20",
        ],
    );
    let run = reach_measured(&["plan", &sc, "--planner", "wastar", "--max-memory-mb", "256"]);
    assert!(
        run.peak_kib <= (256 + MEMORY_SLACK_MIB) * 1024,
        "peak {} KiB",
        run.peak_kib
    );
    assert!(
        run.stdout.contains("wastar bounded: reached the goal"),
        "{}{}",
        run.stdout,
        run.stderr
    );
}

/// `hybrid` with reach 8 (no pattern tables above 256 offsets: the per-part bound) fills its
/// segment searches up to the budget; hash tables growing (old and new held at once while
/// rehashing) took it 21% over 1 GiB before (at reach 7, which has tables now: there it
/// finds its plan within the budget). At 256 MiB the same overshoot (54 MiB) is still above
/// the slack, and filling the budget takes a quarter of the work.
#[test]
fn hybrid_segment_searches_stay_within_the_memory_budget() {
    let dir = tempfile::tempdir().unwrap();
    let sc = generated(dir.path(), 9201, &["--max-reach", "8"]);
    let run = reach_measured(&["plan", &sc, "--planner", "hybrid", "--max-memory-mb", "256"]);
    assert_within(&run, 256, "hybrid, reach 8");
    assert!(
        run.stdout.contains("budget exhausted (max_memory_mb)"),
        "{}",
        run.stdout
    );
}

/// A search stopped by its budget while it holds only the greedy seed: exit 3, the plan
/// kept (it reaches the goal and passes the checker), the message says it is the seed and
/// what bound holds. With 8 MiB the pattern tables do not fit (the per-part bound is used)
/// and the search soon fills the rest; one expansion stops it at once.
#[test]
fn wastar_out_of_budget_returns_its_seed_as_budget_exhausted() {
    for (flag, value, limit) in [
        ("--max-memory-mb", "8", "max_memory_mb"),
        ("--max-expansions", "1", "max_expansions"),
    ] {
        let dir = tempfile::tempdir().unwrap();
        let plan = dir.path().join("seed.json");
        let o = reach(&[
            "plan",
            "scenarios/cluttered.ron",
            "--planner",
            "wastar",
            flag,
            value,
            "-o",
            plan.to_str().unwrap(),
        ]);
        let stdout = String::from_utf8_lossy(&o.stdout);
        assert_eq!(o.status.code(), Some(3), "{stdout}");
        let said = format!(
            "cluttered: wastar budget_exhausted: budget exhausted ({limit}) before the search improved on its \
             seed: the plan is the greedy seed, at most "
        );
        assert!(stdout.starts_with(&said), "{stdout}");
        assert!(stdout.contains(" x optimal: 98 actions"), "{stdout}");
        let v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&plan).unwrap()).unwrap();
        assert_eq!(v["status"], "budget_exhausted");
        assert_eq!(v["reached_goal"], true);
        assert_eq!(v["steps"].as_array().map(Vec::len), Some(98));
        assert!(v["message"].as_str().unwrap().contains("greedy seed"));
        let c = reach(&["check", plan.to_str().unwrap()]);
        assert_eq!(
            c.status.code(),
            Some(0),
            "{}",
            String::from_utf8_lossy(&c.stdout)
        );
    }
}

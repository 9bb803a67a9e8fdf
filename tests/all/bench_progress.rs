//! `reach bench` shows its progress on a terminal (and only there), and its default output
//! folder is ignored by git.

use std::path::Path;
use std::process::Command;

const ARGS: &[&str] = &[
    "bench",
    "--gen",
    "0,3",
    "--planners",
    "greedy,greedy-recover",
    "--max-expansions",
    "20000",
];

/// `reach bench` under `script`, which gives it a pseudo-terminal: the bar is drawn there.
#[cfg(target_os = "linux")]
#[test]
fn bench_draws_a_progress_bar_on_a_terminal() {
    if Command::new("script").arg("--version").output().is_err() {
        panic!("`script` (util-linux) is needed to give the command a terminal");
    }
    let d = tempfile::tempdir().unwrap();
    let command = std::iter::once(env!("CARGO_BIN_EXE_reach"))
        .chain(ARGS.iter().copied())
        .chain(["--out", "b"])
        .collect::<Vec<_>>()
        .join(" ");
    let o = Command::new("script")
        .args(["-q", "-e", "-c", &command, "/dev/null"])
        .current_dir(d.path())
        .env("TERM", "xterm")
        .output()
        .unwrap();
    let tty = String::from_utf8_lossy(&o.stdout);
    assert_eq!(o.status.code(), Some(0), "{tty}");
    assert!(
        tty.contains("/6 runs"),
        "no progress bar on the terminal: {tty:?}"
    );
    assert!(
        tty.contains("3 scenarios, 3 solved by some planner."),
        "{tty:?}"
    );
}

#[test]
fn bench_writes_nothing_to_stderr_when_it_is_not_a_terminal() {
    let d = tempfile::tempdir().unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_reach"))
        .args(ARGS)
        .args(["--out", "b"])
        .current_dir(d.path())
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(0));
    assert_eq!(String::from_utf8_lossy(&o.stderr), "");
}

#[test]
fn the_default_bench_folder_is_ignored_by_git() {
    let help = Command::new(env!("CARGO_BIN_EXE_reach"))
        .args(["bench", "--help"])
        .output()
        .unwrap();
    let help = String::from_utf8_lossy(&help.stdout);
    let default = help
        .split("[default: ")
        .find_map(|s| s.strip_prefix("bench-out]").map(|_| "bench-out"))
        .expect("bench-out is the default --out");
    let ignore =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join(".gitignore")).unwrap();
    assert!(
        ignore.lines().any(|l| l == format!("/{default}/")),
        "/{default}/ not in .gitignore"
    );
}

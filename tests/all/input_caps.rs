//! Every file a command reads is capped by what is actually read, not by the size the file
//! reports: devices and pipes report 0 bytes. Each child runs under a hang guard (killed
//! after a generous time, failing the test) and a 2 GiB address-space limit, so a reader
//! that trusts the reported size fails here instead of hanging or eating the machine.

#![cfg(unix)]

use std::io::Write;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// Long enough for a slow, loaded machine to read 64 MiB; a reader with no cap never ends.
const HANG_GUARD: Duration = Duration::from_secs(120);

/// Runs `reach ARGS` in `dir` under the hang guard and the memory limit; returns the exit
/// code and stderr.
fn reach_guarded(dir: &Path, args: &[&str]) -> (Option<i32>, String) {
    let mut child = Command::new("sh")
        .arg("-c")
        .arg("ulimit -v 2097152 && exec \"$0\" \"$@\"")
        .arg(env!("CARGO_BIN_EXE_reach"))
        .args(args)
        .current_dir(dir)
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("reach starts");
    let started = Instant::now();
    loop {
        if let Some(status) = child.try_wait().expect("wait") {
            let mut err = String::new();
            use std::io::Read;
            child.stderr.take().unwrap().read_to_string(&mut err).ok();
            return (status.code(), err);
        }
        if started.elapsed() > HANG_GUARD {
            child.kill().ok();
            child.wait().ok();
            panic!(
                "`reach {}` did not return within {HANG_GUARD:?}",
                args.join(" ")
            );
        }
        std::thread::sleep(Duration::from_millis(50));
    }
}

fn link_to_dev_zero(dir: &Path, name: &str) {
    std::os::unix::fs::symlink("/dev/zero", dir.join(name)).unwrap();
}

/// Makes a FIFO `name` in `dir` and a detached writer that sends `body` into it, then (when
/// `endless`) zeros until the reader hangs up. Never joined: if the reader never opens the
/// FIFO, the writer stays blocked until the test process exits.
fn fifo_with_writer(dir: &Path, name: &str, body: Vec<u8>, endless: bool) {
    let path = dir.join(name);
    let ok = Command::new("mkfifo")
        .arg(&path)
        .status()
        .unwrap()
        .success();
    assert!(ok, "mkfifo");
    std::thread::spawn(move || {
        let Ok(mut f) = std::fs::OpenOptions::new().write(true).open(&path) else {
            return;
        };
        if f.write_all(&body).is_err() || !endless {
            return;
        }
        let zeros = vec![0u8; 1 << 20];
        while f.write_all(&zeros).is_ok() {}
    });
}

#[test]
fn scenario_from_dev_zero_is_refused_after_the_cap() {
    let (code, err) = reach_guarded(Path::new("/"), &["plan", "/dev/zero"]);
    assert_eq!(code, Some(2), "{err}");
    assert_eq!(
        err.trim_end(),
        "reach: error: /dev/zero: cannot read: more than the limit of 67108864 bytes"
    );
}

#[test]
fn every_command_caps_a_device_behind_a_file_name() {
    let d = tempfile::tempdir().unwrap();
    for name in ["z.json", "z.ron"] {
        link_to_dev_zero(d.path(), name);
    }
    for args in [
        &["check", "z.json"][..],
        &["check", "z.ron"],
        &["render", "z.json", "-o", "a.gif"],
        &["render", "z.ron", "-o", "a.gif"],
        &["run", "z.ron", "--out", "o"],
        &["plan", "z.ron"],
    ] {
        let (code, err) = reach_guarded(d.path(), args);
        assert_eq!(code, Some(2), "{args:?}: {err}");
        assert!(
            err.contains("more than the limit of 67108864 bytes"),
            "{args:?}: {err}"
        );
    }
}

#[test]
fn endless_fifo_is_refused_after_the_cap() {
    let d = tempfile::tempdir().unwrap();
    fifo_with_writer(d.path(), "p.json", Vec::new(), true);
    let (code, err) = reach_guarded(d.path(), &["check", "p.json"]);
    assert_eq!(code, Some(2), "{err}");
    assert_eq!(
        err.trim_end(),
        "reach: error: p.json: more than the limit of 67108864 bytes"
    );
}

#[test]
fn a_scenario_from_a_pipe_is_read_once() {
    let scenario = std::fs::read(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenarios/empty10.ron"
    ))
    .unwrap();
    let d = tempfile::tempdir().unwrap();
    fifo_with_writer(d.path(), "s.ron", scenario.clone(), false);
    let (code, err) = reach_guarded(d.path(), &["plan", "s.ron", "-o", "p.json"]);
    assert_eq!(code, Some(0), "{err}");
    // `render` tells a plan from a scenario by its contents, so it must not read it twice.
    fifo_with_writer(d.path(), "r.ron", scenario, false);
    let (code, err) = reach_guarded(d.path(), &["render", "r.ron", "-o", "a.gif"]);
    assert_eq!(code, Some(0), "{err}");
    assert!(d.path().join("a.gif").is_file());
}

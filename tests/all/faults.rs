//! Fault injection through the built binary: every writing command killed (SIGKILL) or
//! interrupted (SIGINT) at seeded random points while it replaces an earlier output set, two
//! writers of one set at once, a full disk, a read-only folder. After each, the outputs
//! under their final names must be one run's whole set (byte for byte the set of a complete
//! run), or nothing when there was none, and the exit code the documented one
//! (`docs/errors.md`, `reach --help`): no kill may leave a mixed or partial set. Staging,
//! lock files and a set's folder (names starting with `.`) are not outputs, and a link
//! that leads nowhere is an absent output (what a reader opening it finds); stale staging
//! must be gone after the next run.
//!
//! Cost: about 70 runs of `reach` on a 10x10 world (each well under a second), a few
//! seconds in all; the full-disk and read-only cases need root (to mount a tmpfs) and are
//! skipped, saying why, without it. `KILLS=100 REACH_BIN=$PWD/target/release/reach cargo test --test all faults:: -- --ignored
//! hundred_kills --nocapture` runs the target measurement on the paper's cluttered world.

use crate::support::{root, scenario, text};
use std::collections::BTreeMap;
use std::os::unix::process::ExitStatusExt;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitStatus, Stdio};
use std::time::{Duration, Instant};

/// The visible files under `dir` (relative path -> bytes), names starting with `.` skipped
/// (lock files, staging); folders appear through their files, empty ones as `path/`.
fn visible(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    visible_as(dir, without_wall_time)
}

/// [`visible`], with each file's bytes through `read`.
fn visible_as(dir: &Path, read: fn(Vec<u8>) -> Vec<u8>) -> BTreeMap<String, Vec<u8>> {
    fn walk(
        base: &Path,
        dir: &Path,
        out: &mut BTreeMap<String, Vec<u8>>,
        read: fn(Vec<u8>) -> Vec<u8>,
    ) {
        let Ok(rd) = std::fs::read_dir(dir) else {
            return;
        };
        let mut any = false;
        for e in rd.flatten() {
            let p = e.path();
            if e.file_name().to_string_lossy().starts_with('.') || !p.exists() {
                continue;
            }
            any = true;
            if p.is_dir() {
                walk(base, &p, out, read);
            } else {
                let rel = p.strip_prefix(base).unwrap().display().to_string();
                out.insert(rel, read(std::fs::read(&p).unwrap_or_default()));
            }
        }
        if !any && dir != base {
            let rel = dir.strip_prefix(base).unwrap().display().to_string();
            out.insert(format!("{rel}/"), Vec::new());
        }
    }
    let mut out = BTreeMap::new();
    walk(dir, dir, &mut out, read);
    out
}

/// `reach bench`'s one figure that differs from run to run even with --no-timing, the wall
/// time (summary and manifest), blanked.
fn without_wall_time(bytes: Vec<u8>) -> Vec<u8> {
    let Ok(t) = String::from_utf8(bytes.clone()) else {
        return bytes;
    };
    if !t.contains("Wall time") && !t.contains("wall_seconds") {
        return bytes;
    }
    t.lines()
        .map(|l| {
            if l.contains("Wall time") || l.contains("wall_seconds") {
                "(wall time)"
            } else {
                l
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
        .into_bytes()
}

/// Hidden entries (staging, journals, lock files) under `dir`, but for each set's one link
/// `.KEY.set` and the set folder it names: those stay, they hold the outputs.
fn leftovers(dir: &Path) -> Vec<String> {
    let mut found = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        let mut kept = Vec::new();
        for e in std::fs::read_dir(&d).into_iter().flatten().flatten() {
            let name = e.file_name().to_string_lossy().into_owned();
            if name.starts_with('.') && name.ends_with(".set") {
                if let Ok(t) = std::fs::read_link(e.path()) {
                    kept.push(name);
                    kept.push(t.display().to_string());
                    continue;
                }
            }
            if name.starts_with('.') {
                found.push(e.path());
            } else if e.path().is_dir() && !e.path().is_symlink() {
                stack.push(e.path());
            }
        }
        found.retain(|p| {
            p.parent() != Some(d.as_path())
                || !kept.contains(&p.file_name().unwrap().to_string_lossy().into_owned())
        });
    }
    found.iter().map(|p| p.display().to_string()).collect()
}

fn copy_tree(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap().flatten() {
        let (src, dst) = (e.path(), to.join(e.file_name()));
        // A copy keeps the links of an output set as links (as `cp -R` does).
        if let Ok(t) = std::fs::read_link(&src) {
            std::os::unix::fs::symlink(t, &dst).unwrap();
        } else if src.is_dir() {
            copy_tree(&src, &dst);
        } else {
            std::fs::copy(&src, &dst).unwrap();
        }
    }
}

/// Whether `rel` (`out/d0/cluttered.gif`: folder, set subfolder, name) is staged in a set
/// folder (`out/.KEY.set-RANDOM/d0/cluttered.gif`) that is not the set's current one.
fn staged_in_new_set(dir: &Path, rel: &str) -> bool {
    let mut parts = rel.splitn(2, '/');
    let (Some(folder), Some(inner)) = (parts.next(), parts.next()) else {
        return false;
    };
    let out = dir.join(folder);
    let current: Vec<PathBuf> = std::fs::read_dir(&out)
        .into_iter()
        .flatten()
        .flatten()
        .filter_map(|e| std::fs::read_link(e.path()).ok())
        .collect();
    std::fs::read_dir(&out)
        .into_iter()
        .flatten()
        .flatten()
        .any(|e| {
            let name = e.file_name().to_string_lossy().into_owned();
            name.contains(".set-")
                && !current.iter().any(|c| c.as_os_str() == e.file_name())
                && e.path().join(inner).exists()
        })
}

/// A small seeded generator (xorshift), so that the kill points repeat from run to run.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }

    /// A duration uniformly in `[0, max]`.
    fn upto(&mut self, max: Duration) -> Duration {
        max.mul_f64((self.next() % 10_000) as f64 / 10_000.0)
    }
}

/// One writing command: two versions of its arguments giving different output sets, run in
/// a folder that holds its inputs.
struct Job {
    name: &'static str,
    a: Vec<String>,
    b: Vec<String>,
    /// The exit codes of a complete run (`trajectory` exits 1 for a plan that breaks its
    /// physical model, and writes the file all the same).
    ok: &'static [i32],
    /// Files the command reads, copied into each folder it runs in.
    inputs: Vec<(String, Vec<u8>)>,
    /// Kill at the commit rather than anywhere: soon after this output (folder, set
    /// subfolder, name) is staged.
    aim: Option<&'static str>,
}

/// The binary under test: the built one, or `REACH_BIN` (a release build, for the target).
fn reach_cmd(dir: &Path, args: &[String]) -> Command {
    let bin = std::env::var("REACH_BIN").unwrap_or_else(|_| env!("CARGO_BIN_EXE_reach").into());
    let mut c = Command::new(bin);
    c.args(args)
        .current_dir(dir)
        .stdout(Stdio::null())
        .stderr(Stdio::piped());
    c
}

/// Runs to completion; the exit status, stderr and the wall time.
fn run_to_end(dir: &Path, args: &[String]) -> (ExitStatus, String, Duration) {
    let t = Instant::now();
    let o = reach_cmd(dir, args).output().unwrap();
    (o.status, text(&o.stderr), t.elapsed())
}

fn lay_out(dir: &Path, inputs: &[(String, Vec<u8>)]) {
    std::fs::create_dir_all(dir).unwrap();
    for (name, bytes) in inputs {
        let p = dir.join(name);
        std::fs::create_dir_all(p.parent().unwrap()).unwrap();
        std::fs::write(p, bytes).unwrap();
    }
}

/// The two complete sets of a job (outputs only, inputs removed) and their run times.
struct Refs {
    a: BTreeMap<String, Vec<u8>>,
    b: BTreeMap<String, Vec<u8>>,
    b_time: Duration,
    /// A folder holding the inputs and set A.
    with_a: PathBuf,
}

fn outputs_only(
    mut files: BTreeMap<String, Vec<u8>>,
    inputs: &[(String, Vec<u8>)],
) -> BTreeMap<String, Vec<u8>> {
    for (n, _) in inputs {
        files.remove(n);
    }
    files
}

fn refs(job: &Job, work: &Path) -> Refs {
    let (ra, rb) = (
        work.join(format!("{}-ref-a", job.name)),
        work.join(format!("{}-ref-b", job.name)),
    );
    lay_out(&ra, &job.inputs);
    lay_out(&rb, &job.inputs);
    let ok = |s: ExitStatus| s.code().is_some_and(|c| job.ok.contains(&c));
    let (s, e, _) = run_to_end(&ra, &job.a);
    assert!(ok(s), "{}: {s:?} {e}", job.name);
    let (s, e, b_time) = run_to_end(&rb, &job.b);
    assert!(ok(s), "{}: {s:?} {e}", job.name);
    let a = outputs_only(visible(&ra), &job.inputs);
    let b = outputs_only(visible(&rb), &job.inputs);
    assert!(
        !a.is_empty() && a != b,
        "{}: the two runs must differ",
        job.name
    );
    Refs {
        a,
        b,
        b_time,
        with_a: ra,
    }
}

/// Which whole set the folder holds: `Ok("a")`, `Ok("b")`, `Ok("none")`, or what is wrong.
fn which(dir: &Path, job: &Job, refs: &Refs) -> Result<&'static str, String> {
    let now = outputs_only(visible(dir), &job.inputs);
    if now == refs.a {
        return Ok("a");
    }
    if now == refs.b {
        return Ok("b");
    }
    if now.is_empty() {
        return Ok("none");
    }
    let from =
        |r: &BTreeMap<String, Vec<u8>>| now.iter().filter(|(k, v)| r.get(*k) == Some(v)).count();
    Err(format!(
        "{} files, {} of set a, {} of set b (a has {}, b {}); journal or staging: {:?}",
        now.len(),
        from(&refs.a),
        from(&refs.b),
        refs.a.len(),
        refs.b.len(),
        leftovers(dir)
    ))
}

/// Counts of a series of interrupted runs.
#[derive(Debug, Default)]
struct Tally {
    old: usize,
    new: usize,
    /// Mixed or partial sets, and wrong exit codes.
    broken: Vec<String>,
}

/// Replaces set A by B, `kills` times, sending `signal` at a seeded random point; then
/// checks the set and the exit code. The last trial is followed by a complete run, which
/// must remove every stale staging folder.
fn interrupt(job: &Job, work: &Path, signal: i32, kills: usize, seed: u64) -> Tally {
    let refs = refs(job, work);
    let mut rng = Rng(seed);
    let mut tally = Tally::default();
    for k in 0..kills {
        let dir = work.join(format!("{}-{signal}-{k}", job.name));
        copy_tree(&refs.with_a, &dir);
        let mut child = reach_cmd(&dir, &job.b).spawn().unwrap();
        match job.aim {
            // Aimed at the commit: once the last output is staged, within 20 ms.
            Some(last) => {
                while child.try_wait().unwrap().is_none() && !staged_in_new_set(&dir, last) {
                    std::thread::sleep(Duration::from_micros(500));
                }
                std::thread::sleep(rng.upto(Duration::from_millis(20)));
            }
            None => std::thread::sleep(rng.upto(refs.b_time.mul_f64(1.2))),
        }
        // SAFETY: kill(2) on our own child's pid; no memory is touched.
        unsafe { libc::kill(child.id() as libc::pid_t, signal) };
        let status = child.wait().unwrap();
        let code_ok = match status.code() {
            // Finished before the signal, or (SIGINT) stopped by its handler: 130; a SIGINT
            // during the solve cancels it and the run goes on (0 with a plan, 3 without).
            Some(c) if job.ok.contains(&c) => true,
            Some(c) => signal == libc::SIGINT && (c == 130 || c == 3),
            None => status.signal() == Some(signal),
        };
        let recover = k + 1 == kills;
        match which(&dir, job, &refs) {
            Ok("a") => tally.old += 1,
            Ok("b") => tally.new += 1,
            Ok(w) => tally.broken.push(format!("trial {k}: set {w}")),
            Err(e) => tally.broken.push(format!("trial {k}: {e}")),
        }
        if !code_ok {
            tally.broken.push(format!("trial {k}: exit {status:?}"));
        }
        // The next run removes stale staging and locks.
        if recover {
            let (s, e, _) = run_to_end(&dir, &job.b);
            assert!(s.code().is_some_and(|c| job.ok.contains(&c)), "{e}");
            assert_eq!(which(&dir, job, &refs), Ok("b"));
            assert_eq!(
                leftovers(&dir),
                Vec::<String>::new(),
                "stale staging or locks stay"
            );
        }
        if tally.broken.is_empty() {
            let _ = std::fs::remove_dir_all(&dir);
        }
    }
    tally
}

fn strings(a: &[&str]) -> Vec<String> {
    a.iter().map(|s| s.to_string()).collect()
}

fn empty10() -> Vec<u8> {
    std::fs::read(root().join("scenarios/empty10.ron")).unwrap()
}

/// empty10 with another goal: another plan of the same name.
fn empty10_b() -> Vec<u8> {
    let t = String::from_utf8(empty10()).unwrap();
    assert!(t.contains("goal: (body: (8, 8))"));
    t.replace("goal: (body: (8, 8))", "goal: (body: (8, 5))")
        .into_bytes()
}

fn plan_of(scenario: &[u8]) -> Vec<u8> {
    let d = tempfile::tempdir().unwrap();
    std::fs::write(d.path().join("s.ron"), scenario).unwrap();
    let (s, e, _) = run_to_end(
        d.path(),
        &strings(&["plan", "s.ron", "-o", "p.json", "--no-timing"]),
    );
    assert_eq!(s.code(), Some(0), "{e}");
    std::fs::read(d.path().join("p.json")).unwrap()
}

fn jobs() -> Vec<Job> {
    let scenarios = vec![
        ("a.ron".to_string(), empty10()),
        ("b.ron".to_string(), empty10_b()),
    ];
    let plans = vec![
        ("a.json".to_string(), plan_of(&empty10())),
        ("b.json".to_string(), plan_of(&empty10_b())),
    ];
    let run = |s: &str, smooth: bool| {
        let mut v = strings(&["run", s, "--out", "out", "--no-timing"]);
        if smooth {
            v.push("--smooth".into());
        }
        v
    };
    let render = |p: &str| {
        strings(&[
            "render", p, "-o", "r/x.gif", "--frames", "f", "--svg", "x.svg",
        ])
    };
    let traj = |p: &str, o: &str| strings(&["trajectory", p, "-o", o]);
    let bench = |planners: &str| {
        strings(&[
            "bench",
            "s",
            "--planners",
            planners,
            "--no-timing",
            "--jobs",
            "1",
            "--out",
            "bo",
        ])
    };
    let mut suite = Vec::new();
    for (n, b) in &scenarios {
        suite.push((format!("s/{n}"), b.clone()));
    }
    vec![
        Job {
            name: "run",
            a: run("a.ron", false),
            b: run("b.ron", false),
            ok: &[0],
            inputs: scenarios.clone(),
            aim: None,
        },
        // A smooth run replacing a stepwise one: the timeline joins the set.
        Job {
            name: "run-smooth",
            a: run("a.ron", false),
            b: run("b.ron", true),
            ok: &[0],
            inputs: scenarios.clone(),
            aim: None,
        },
        Job {
            name: "render",
            a: render("a.json"),
            b: render("b.json"),
            ok: &[0],
            inputs: plans.clone(),
            aim: None,
        },
        Job {
            name: "trajectory-json",
            a: traj("a.json", "t.json"),
            b: traj("b.json", "t.json"),
            ok: &[0, 1],
            inputs: plans.clone(),
            aim: None,
        },
        Job {
            name: "trajectory-csv",
            a: traj("a.json", "t.csv"),
            b: traj("b.json", "t.csv"),
            ok: &[0, 1],
            inputs: plans.clone(),
            aim: None,
        },
        Job {
            name: "plan",
            a: strings(&["plan", "a.ron", "-o", "p.json", "--no-timing"]),
            b: strings(&["plan", "b.ron", "-o", "p.json", "--no-timing"]),
            ok: &[0],
            inputs: scenarios.clone(),
            aim: None,
        },
        Job {
            name: "bench",
            a: bench("greedy"),
            b: bench("greedy,greedy-recover"),
            ok: &[0],
            inputs: suite,
            aim: None,
        },
        Job {
            name: "gen",
            a: gen("20"),
            b: gen("24"),
            ok: &[0],
            inputs: Vec::new(),
            aim: None,
        },
        Job {
            name: "library",
            a: strings(&["library", "build", "a.ron", "-o", "s.lib"]),
            b: strings(&["library", "build", "b.ron", "-o", "s.lib"]),
            ok: &[0],
            inputs: stations(),
            aim: None,
        },
        Job {
            name: "diff",
            a: strings(&["diff", "fa", "fb", "--out", "d"]),
            b: strings(&["diff", "fb", "fa", "--out", "d"]),
            // Frames missing from one folder: exit 2.
            ok: &[2],
            inputs: frames_of(&plans),
            aim: None,
        },
    ]
}

fn gen(size: &str) -> Vec<String> {
    strings(&[
        "gen", "--seed", "3", "--count", "3", "--size", size, "--out", "g",
    ])
}

/// Two worlds of two stations each (from the station scenario): two libraries.
fn stations() -> Vec<(String, Vec<u8>)> {
    let t = std::fs::read_to_string(root().join("scenarios/station.ron")).unwrap();
    let keep = |drop: [&str; 2]| {
        let kept: Vec<&str> = t
            .lines()
            .filter(|l| !drop.iter().any(|d| l.contains(&format!("(name: \"{d}\""))))
            .collect();
        kept.join("\n").into_bytes()
    };
    vec![
        ("a.ron".into(), keep(["galley", "node"])),
        ("b.ron".into(), keep(["airlock", "node"])),
    ]
}

/// The frames of the two plans, in `fa/` and `fb/`.
fn frames_of(plans: &[(String, Vec<u8>)]) -> Vec<(String, Vec<u8>)> {
    let d = tempfile::tempdir().unwrap();
    let mut files = Vec::new();
    for ((name, bytes), dir) in plans.iter().zip(["fa", "fb"]) {
        std::fs::write(d.path().join(name), bytes).unwrap();
        let (s, e, _) = run_to_end(d.path(), &strings(&["render", name, "--frames", dir]));
        assert_eq!(s.code(), Some(0), "{e}");
        for (rel, bytes) in visible_as(&d.path().join(dir), |b| b) {
            files.push((format!("{dir}/{rel}"), bytes));
        }
    }
    files
}

fn scratch(name: &str) -> tempfile::TempDir {
    tempfile::Builder::new()
        .prefix(&format!("reach-faults-{name}-"))
        .tempdir()
        .unwrap()
}

#[test]
fn killed_or_interrupted_writers_leave_one_whole_set() {
    let work = scratch("kill");
    let mut report = Vec::new();
    for (i, job) in jobs().iter().enumerate() {
        for (signal, kills) in [(libc::SIGKILL, 3), (libc::SIGINT, 2)] {
            let t = interrupt(
                job,
                work.path(),
                signal,
                kills,
                0x9e37_79b9 + i as u64 * 7 + signal as u64,
            );
            println!(
                "{} signal {signal}: {} old, {} new, broken {:?}",
                job.name, t.old, t.new, t.broken
            );
            report.extend(
                t.broken
                    .iter()
                    .map(|b| format!("{} signal {signal}: {b}", job.name)),
            );
        }
    }
    assert!(report.is_empty(), "{report:#?}");
}

#[test]
fn bench_merge_killed_leaves_one_whole_set() {
    let work = scratch("merge");
    let suite: Vec<(String, Vec<u8>)> = vec![
        ("s/a.ron".into(), empty10()),
        ("s/b.ron".into(), empty10_b()),
    ];
    lay_out(work.path(), &suite);
    for (planners, out) in [("greedy", "sa"), ("greedy,greedy-recover", "sb")] {
        for i in 1..=2 {
            let shard = format!("{i}/2");
            let args = strings(&[
                "bench",
                "s",
                "--planners",
                planners,
                "--no-timing",
                "--jobs",
                "1",
                "--shard",
                &shard,
                "--out",
                out,
            ]);
            let (s, e, _) = run_to_end(work.path(), &args);
            assert_eq!(s.code(), Some(0), "{e}");
        }
    }
    let mut inputs = Vec::new();
    for out in ["sa", "sb"] {
        for (rel, bytes) in visible_as(&work.path().join(out), |b| b) {
            inputs.push((format!("{out}/{rel}"), bytes));
        }
    }
    let job = Job {
        name: "merge",
        a: strings(&["bench", "merge", "sa", "--out", "m"]),
        b: strings(&["bench", "merge", "sb", "--out", "m"]),
        ok: &[0],
        inputs: inputs.clone(),
        aim: None,
    };
    let t = interrupt(&job, work.path(), libc::SIGKILL, 5, 77);
    println!("merge: {} old, {} new", t.old, t.new);
    assert!(t.broken.is_empty(), "{:#?}", t.broken);
}

#[test]
fn two_writers_at_once_leave_one_whole_set() {
    let work = scratch("two");
    for job in jobs()
        .iter()
        .filter(|j| ["run", "render", "bench"].contains(&j.name))
    {
        let refs = refs(job, work.path());
        for trial in 0..3 {
            let dir = work.path().join(format!("{}-two-{trial}", job.name));
            lay_out(&dir, &job.inputs);
            let a = reach_cmd(&dir, &job.a).spawn().unwrap();
            let b = reach_cmd(&dir, &job.b).spawn().unwrap();
            let (oa, ob) = (a.wait_with_output().unwrap(), b.wait_with_output().unwrap());
            let codes = (oa.status.code(), ob.status.code());
            let set = which(&dir, job, &refs);
            for o in [&oa, &ob] {
                match o.status.code() {
                    Some(c) if job.ok.contains(&c) => {}
                    Some(5) => {
                        let e = text(&o.stderr);
                        // The holder names itself once it holds the lock; a writer refused
                        // in between reads an empty holder file (a message of its own).
                        assert!(
                            e.contains("another run of reach is writing this output (pid ")
                                || e.contains(
                                    "another run of reach is writing this output (a process that has not said which)"
                                ),
                            "{e}"
                        );
                    }
                    c => panic!("{}: exit {c:?}: {}", job.name, text(&o.stderr)),
                }
            }
            match codes {
                (Some(0), Some(5)) => assert_eq!(set, Ok("a"), "{}", job.name),
                (Some(5), Some(0)) => assert_eq!(set, Ok("b"), "{}", job.name),
                (Some(0), Some(0)) => {
                    assert!(matches!(set, Ok("a") | Ok("b")), "{}: {set:?}", job.name)
                }
                c => panic!("{}: {c:?}", job.name),
            }
            assert_eq!(leftovers(&dir), Vec::<String>::new());
        }
    }
}

/// Mounts a tmpfs of `size` at `dir` (root only); `Err` says why not.
fn mount_tmpfs(dir: &Path, size: &str) -> Result<(), String> {
    std::fs::create_dir_all(dir).unwrap();
    let o = Command::new("mount")
        .args(["-t", "tmpfs", "-o", &format!("size={size}"), "tmpfs"])
        .arg(dir)
        .output()
        .map_err(|e| format!("no mount command: {e}"))?;
    if o.status.success() {
        Ok(())
    } else {
        Err(format!("mount -t tmpfs failed: {}", text(&o.stderr).trim()))
    }
}

fn umount(dir: &Path) {
    let _ = Command::new("umount").arg(dir).status();
}

fn disk_use(files: &BTreeMap<String, Vec<u8>>) -> usize {
    // tmpfs counts whole pages.
    files
        .values()
        .map(|v| v.len().div_ceil(4096) * 4096 + 4096)
        .sum()
}

#[test]
fn a_full_disk_exits_5_and_leaves_the_old_set() {
    let work = scratch("full");
    for job in jobs()
        .iter()
        .filter(|j| ["run", "render", "bench"].contains(&j.name))
    {
        let refs = refs(job, work.path());
        let dir = work.path().join(format!("{}-full", job.name));
        // Room for the inputs and set A, and half of set B.
        let inputs: BTreeMap<String, Vec<u8>> = job.inputs.iter().cloned().collect();
        let size = disk_use(&inputs) + disk_use(&refs.a) + disk_use(&refs.b) / 2;
        if let Err(why) = mount_tmpfs(&dir, &size.to_string()) {
            println!("skipped: a full disk needs a small tmpfs: {why}");
            return;
        }
        copy_tree(&refs.with_a, &dir);
        let (s, e, _) = run_to_end(&dir, &job.b);
        let set = which(&dir, job, &refs);
        let left = leftovers(&dir);
        umount(&dir);
        assert_eq!(s.code(), Some(5), "{}: {e}", job.name);
        assert!(e.contains("No space left on device"), "{e}");
        // The message names the output asked for, not where it was staged.
        assert!(!e.contains(".set-") && !e.contains(".stage-"), "{e}");
        assert_eq!(set, Ok("a"), "{}", job.name);
        assert_eq!(
            left,
            Vec::<String>::new(),
            "{}: a failed run removes its staging",
            job.name
        );
    }
}

#[test]
fn a_read_only_folder_exits_5_and_leaves_the_old_set() {
    let work = scratch("ro");
    for job in jobs()
        .iter()
        .filter(|j| ["run", "trajectory-json", "bench"].contains(&j.name))
    {
        let refs = refs(job, work.path());
        let dir = work.path().join(format!("{}-ro", job.name));
        // As root, permissions do not stop a write: a tmpfs remounted read-only does.
        if let Err(why) = mount_tmpfs(&dir, "16m") {
            println!("skipped: a read-only folder needs a tmpfs: {why}");
            return;
        }
        copy_tree(&refs.with_a, &dir);
        let ro = Command::new("mount")
            .args(["-o", "remount,ro"])
            .arg(&dir)
            .status();
        if !ro.is_ok_and(|s| s.success()) {
            umount(&dir);
            println!("skipped: cannot remount the tmpfs read-only");
            return;
        }
        let (s, e, _) = run_to_end(&dir, &job.b);
        let set = which(&dir, job, &refs);
        umount(&dir);
        assert_eq!(s.code(), Some(5), "{}: {e}", job.name);
        assert!(e.contains("Read-only file system"), "{e}");
        assert_eq!(set, Ok("a"), "{}", job.name);
    }
}

/// The target: 100 SIGKILLs at random points of `reach run scenarios/cluttered.ron`
/// replacing an earlier run's set (greedy, replaced by greedy-recover); prints the count of
/// mixed or partial sets, which must be 0.
#[test]
#[ignore = "the measurement of the target: about 100 runs of the cluttered world"]
fn hundred_kills() {
    let kills = std::env::var("KILLS")
        .ok()
        .and_then(|k| k.parse().ok())
        .unwrap_or(100);
    let work = scratch("hundred");
    let s = std::fs::read(scenario("cluttered")).unwrap();
    let args = |planner: &str| {
        strings(&[
            "run",
            "s.ron",
            "--out",
            "out",
            "--no-timing",
            "--planner",
            planner,
        ])
    };
    let job = Job {
        name: "cluttered",
        a: args("greedy"),
        b: args("greedy-recover"),
        ok: &[0],
        inputs: vec![("s.ron".into(), s)],
        aim: None,
    };
    let mut t = interrupt(&job, work.path(), libc::SIGKILL, kills, 2026);
    // The commit is a few milliseconds of the run: as many kills again, aimed at it.
    let aimed = Job {
        name: "cluttered-aimed",
        aim: Some("out/d0/cluttered.gif"),
        ..job
    };
    let a = interrupt(&aimed, work.path(), libc::SIGKILL, kills, 2027);
    println!(
        "{kills} SIGKILLs within 20 ms of the last output staged: {} left the old set, {} the \
         new, {} mixed or partial",
        a.old,
        a.new,
        a.broken.len()
    );
    t.broken.extend(a.broken);
    println!(
        "{kills} SIGKILLs: {} left the old set, {} the new, {} mixed or partial: {:#?}",
        t.old,
        t.new,
        t.broken.len(),
        t.broken
    );
    assert!(t.broken.is_empty());
}

/// `reach gen --count 100` (100 outputs, a lock file open on each) under open-file limits.
fn gen_with_limits(dir: &Path, soft: u64, hard: u64) -> (ExitStatus, String) {
    let mut c = reach_cmd(
        dir,
        &strings(&[
            "gen", "--seed", "5", "--count", "100", "--size", "20", "--out", "maps/sub",
        ]),
    );
    use std::os::unix::process::CommandExt;
    // SAFETY: setrlimit(2) only, between fork and exec: no allocation, no lock.
    unsafe {
        c.pre_exec(move || {
            let l = libc::rlimit {
                rlim_cur: soft as libc::rlim_t,
                rlim_max: hard as libc::rlim_t,
            };
            if libc::setrlimit(libc::RLIMIT_NOFILE, &l) == 0 {
                Ok(())
            } else {
                Err(std::io::Error::last_os_error())
            }
        });
    }
    let o = c.output().unwrap();
    (o.status, text(&o.stderr))
}

#[test]
fn a_set_of_more_outputs_than_open_files_is_written_or_refused_whole() {
    let work = scratch("nofile");
    // A soft limit below the set's size is raised up to the hard one.
    let (s, e) = gen_with_limits(work.path(), 32, 1024);
    assert_eq!(s.code(), Some(0), "{e}");
    let maps = std::fs::read_dir(work.path().join("maps/sub")).unwrap();
    let names: Vec<String> = maps
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names.iter().filter(|n| n.ends_with(".ron")).count(), 100);
    assert!(!names.iter().any(|n| n.ends_with(".lock")), "{names:?}");
    // A hard limit below it: refused before anything is written, exit 5, no folder made.
    let fresh = scratch("nofile-hard");
    let (s, e) = gen_with_limits(fresh.path(), 32, 64);
    assert_eq!(s.code(), Some(5), "{e}");
    assert!(
        e.contains(
            "maps/sub/rand-5.ron: this command writes 100 outputs at once and holds a lock on \
             each until all are in place, but this process may open only 64 files"
        ),
        "{e}"
    );
    let left: Vec<_> = std::fs::read_dir(fresh.path()).unwrap().flatten().collect();
    assert!(left.is_empty(), "{left:?}");
}

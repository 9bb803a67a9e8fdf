//! End to end through the built binary: `reach trajectory`, `reach check --trajectory`,
//! `reach plan --timed` and the smooth animation of `reach render --smooth`. (Bad flags and
//! their exact messages are in the catalogue, `tests/all/errors.rs` and `docs/errors.md`.)

use crate::support::{reach_in, scenario, text};
use serde_json::Value;
use std::path::Path;

/// Plans `empty10-strict` with `greedy-recover` (50 actions, legal under strict, so within
/// every limit of the default model) into `dir/p.json`.
fn strict_plan(dir: &Path) {
    let o = reach_in(
        dir,
        &[
            "plan",
            &scenario("empty10-strict"),
            "--planner",
            "greedy-recover",
            "--no-timing",
            "-o",
            "p.json",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
}

fn json(path: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn trajectory_files_have_the_documented_shape_and_the_same_bytes_every_time() {
    let d = tempfile::tempdir().unwrap();
    strict_plan(d.path());
    let o = reach_in(d.path(), &["trajectory", "p.json", "-o", "a.json"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    assert_eq!(
        text(&o.stdout),
        "empty10-strict: trajectory: 50 actions, 900.4 s of motion, 9103 samples at 10 Hz, \
         within every limit of the physical model; a.json\n"
    );
    let o = reach_in(d.path(), &["trajectory", "p.json", "-o", "b.json"]);
    assert_eq!(o.status.code(), Some(0));
    let (a, b) = (
        std::fs::read(d.path().join("a.json")).unwrap(),
        std::fs::read(d.path().join("b.json")).unwrap(),
    );
    assert!(a == b, "two runs wrote different bytes");

    let v = json(&d.path().join("a.json"));
    assert_eq!(v["format"], "reachbot-trajectory/1");
    for key in [
        "max_reach",
        "boom_min",
        "boom_max",
        "extend_speed",
        "extend_accel",
        "swivel_rate",
        "swivel_accel",
        "body_speed",
        "body_accel",
        "grasp_s",
        "release_s",
        "tension_min",
        "tension_min_stepping",
        "tension_max",
        "load",
    ] {
        assert!(!v["robot"][key].is_null(), "robot.{key} missing");
    }
    assert_eq!(v["robot"]["tension_max"], 30.0);
    let total = v["total_s"].as_f64().unwrap();
    assert!((total - 900.4).abs() < 0.05, "{total}");
    let samples = v["samples"].as_array().unwrap();
    assert_eq!(samples.len(), 9103);
    assert_eq!(v["violations"].as_array().unwrap().len(), 0);
    let mut last_t = 0.0;
    for s in samples {
        let t = s["t"].as_f64().unwrap();
        assert!(t >= last_t && t <= total, "{t}");
        last_t = t;
        let action = s["action"].as_u64().unwrap();
        assert!((1..=50).contains(&action));
        let phase = s["phase"].as_str().unwrap();
        assert!(
            [
                "release",
                "retract",
                "swivel",
                "extend",
                "grasp",
                "translate"
            ]
            .contains(&phase),
            "{phase}"
        );
        assert_eq!(s["body"].as_array().unwrap().len(), 2);
        let booms = s["booms"].as_array().unwrap();
        assert_eq!(booms.len(), 4);
        for b in booms {
            for key in ["length", "angle", "rate", "tension"] {
                assert!(b[key].is_f64() || b[key].is_u64(), "{key} in {b}");
            }
        }
    }
    assert_eq!(samples.last().unwrap()["t"].as_f64().unwrap(), total);

    // CSV: the same samples, one row each, first column `t`; the same bytes every time.
    for out in ["a.csv", "b.csv"] {
        let o = reach_in(d.path(), &["trajectory", "p.json", "-o", out]);
        assert_eq!(o.status.code(), Some(0));
    }
    let csv = std::fs::read_to_string(d.path().join("a.csv")).unwrap();
    assert!(csv == std::fs::read_to_string(d.path().join("b.csv")).unwrap());
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 9103 + 1);
    assert!(
        lines[0].starts_with("t,action,phase,body_x,body_y,"),
        "{}",
        lines[0]
    );
    assert!(lines[0].contains(",boom4_tension,"), "{}", lines[0]);
    let t: Vec<f64> = lines[1..]
        .iter()
        .map(|l| l.split(',').next().unwrap().parse().unwrap())
        .collect();
    let json_t: Vec<f64> = samples.iter().map(|s| s["t"].as_f64().unwrap()).collect();
    assert_eq!(t, json_t);

    // --rate changes the grid inside each action; the ends are always sampled.
    let o = reach_in(
        d.path(),
        &["trajectory", "p.json", "-o", "c.json", "--rate", "2"],
    );
    assert_eq!(o.status.code(), Some(0));
    let n = json(&d.path().join("c.json"))["samples"]
        .as_array()
        .unwrap()
        .len();
    assert!(n < 9103 / 3 && n > 2 * 50, "{n}");
}

#[test]
fn a_paper_plan_breaking_the_model_exits_1_with_each_violation() {
    let d = tempfile::tempdir().unwrap();
    let o = reach_in(
        d.path(),
        &["plan", &scenario("empty10"), "--no-timing", "-o", "p.json"],
    );
    assert_eq!(o.status.code(), Some(0));
    let o = reach_in(d.path(), &["trajectory", "p.json", "-o", "t.json"]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o.stderr));
    let out = text(&o.stdout);
    let mut lines = out.lines();
    let head = lines.next().unwrap();
    assert!(
        head.starts_with("empty10: trajectory: 19 actions, 316.0 s of motion, ")
            && head.ends_with(" violations of the physical model; t.json"),
        "{head}"
    );
    assert_eq!(
        lines.next().unwrap(),
        "  step 3 (body) at 40.974 s: no pulling tensions of the gripping booms balance the \
         load (limit `equilibrium`)"
    );
    // The file is written all the same, with the violations, and does not verify.
    let v = json(&d.path().join("t.json"));
    let first = &v["violations"][0];
    assert_eq!(
        (first["step"].as_u64(), first["limit"].as_str()),
        (Some(3), Some("equilibrium"))
    );
    let o = reach_in(d.path(), &["check", "--trajectory", "t.json"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        text(&o.stdout).contains("(limit `held`)"),
        "{}",
        text(&o.stdout)
    );
}

/// Plays the trajectory `factor` times faster: every time divided by it, every rate
/// multiplied.
fn sped_up(v: &Value, factor: f64) -> Value {
    let mut v = v.clone();
    let scale = |x: &mut Value, k: f64| *x = (x.as_f64().unwrap() * k).into();
    scale(&mut v["total_s"], 1.0 / factor);
    for s in v["steps"].as_array_mut().unwrap() {
        scale(&mut s["start_s"], 1.0 / factor);
        scale(&mut s["duration_s"], 1.0 / factor);
        for p in s["phases"].as_array_mut().unwrap() {
            scale(&mut p["start_s"], 1.0 / factor);
            scale(&mut p["duration_s"], 1.0 / factor);
        }
    }
    for s in v["samples"].as_array_mut().unwrap() {
        scale(&mut s["t"], 1.0 / factor);
        for k in 0..2 {
            scale(&mut s["body_rate"][k], factor);
        }
        for b in s["booms"].as_array_mut().unwrap() {
            scale(&mut b["rate"], factor);
            scale(&mut b["swivel_rate"], factor);
        }
    }
    v
}

#[test]
fn check_accepts_a_fresh_trajectory_and_rejects_one_replayed_faster() {
    let d = tempfile::tempdir().unwrap();
    strict_plan(d.path());
    let o = reach_in(d.path(), &["trajectory", "p.json", "-o", "t.json"]);
    assert_eq!(o.status.code(), Some(0));
    let o = reach_in(d.path(), &["check", "--trajectory", "t.json"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stdout));
    assert_eq!(
        text(&o.stdout),
        "t.json: valid: 9103 samples of 50 actions (900.4 s) within every limit of its \
         robot, each action ending where it should\n"
    );
    // With its plan: both checked, and the trajectory must be the plan's.
    let o = reach_in(d.path(), &["check", "p.json", "--trajectory", "t.json"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stdout));

    let v = json(&d.path().join("t.json"));
    std::fs::write(d.path().join("fast.json"), sped_up(&v, 1.05).to_string()).unwrap();
    let o = reach_in(d.path(), &["check", "--trajectory", "fast.json"]);
    assert_eq!(o.status.code(), Some(1));
    assert_eq!(
        text(&o.stdout),
        "fast.json: invalid: sample 11, boom 2: length rate changes at -0.275625 cells/s^2 \
         since the previous sample, above 0.25 (limit `extend_accel`)\n"
    );
    // The same file replayed at its own pace passes: the edit itself is faithful.
    std::fs::write(d.path().join("same.json"), sped_up(&v, 1.0).to_string()).unwrap();
    let o = reach_in(d.path(), &["check", "--trajectory", "same.json"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stdout));

    // An action whose motion ends elsewhere than the action: during step 1 (a foot move:
    // the body holds still) the body drifts slowly (well within its limits) to 0.01 cells
    // off its cell by the step's end.
    let mut off = v.clone();
    let samples = off["samples"].as_array_mut().unwrap();
    let k = samples.iter().rposition(|s| s["action"] == 1).unwrap();
    let t_end = samples[k]["t"].as_f64().unwrap();
    for s in &mut samples[..=k] {
        let drift = 0.01 * s["t"].as_f64().unwrap() / t_end;
        let x = s["body"][0].as_f64().unwrap();
        s["body"][0] = (x + drift).into();
    }
    std::fs::write(d.path().join("off.json"), off.to_string()).unwrap();
    let o = reach_in(d.path(), &["check", "--trajectory", "off.json"]);
    assert_eq!(o.status.code(), Some(1));
    assert_eq!(
        text(&o.stdout),
        format!(
            "off.json: invalid: sample {k}: the body is at [1.01, 1] at the end of step 1, not \
             at the body cell (1, 1) (limit `end`)\n"
        )
    );

    // Another plan's trajectory is refused.
    let o = reach_in(
        d.path(),
        &["plan", &scenario("empty10"), "--no-timing", "-o", "q.json"],
    );
    assert_eq!(o.status.code(), Some(0));
    let o = reach_in(d.path(), &["check", "q.json", "--trajectory", "t.json"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        text(&o.stdout).contains("t.json: invalid: the trajectory is not of plan q.json: "),
        "{}",
        text(&o.stdout)
    );
}

#[test]
fn timed_plans_record_each_steps_start_and_duration() {
    let d = tempfile::tempdir().unwrap();
    strict_plan(d.path());
    let sc = scenario("empty10-strict");
    let args = [
        "plan",
        &sc,
        "--planner",
        "greedy-recover",
        "--no-timing",
        "--timed",
        "-o",
    ];
    let o = reach_in(d.path(), &[&args[..], &["timed.json"]].concat());
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let o = reach_in(d.path(), &[&args[..], &["timed.ron"]].concat());
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let o = reach_in(d.path(), &["trajectory", "p.json", "-o", "t.json"]);
    assert_eq!(o.status.code(), Some(0));
    let (plain, timed, traj) = (
        json(&d.path().join("p.json")),
        json(&d.path().join("timed.json")),
        json(&d.path().join("t.json")),
    );
    // Untimed plans have no timing keys; timed ones have them on every step, equal to the
    // trajectory's.
    assert!(plain["steps"]
        .as_array()
        .unwrap()
        .iter()
        .all(|s| s.get("start").is_none() && s.get("duration").is_none()));
    let steps = timed["steps"].as_array().unwrap();
    assert_eq!(steps.len(), 50);
    for (s, t) in steps.iter().zip(traj["steps"].as_array().unwrap()) {
        assert_eq!(s["start"], t["start_s"]);
        assert_eq!(s["duration"], t["duration_s"]);
    }
    // Everything else is the same plan: both check, and time to the same trajectory bytes.
    let mut stripped = timed.clone();
    for s in stripped["steps"].as_array_mut().unwrap() {
        let o = s.as_object_mut().unwrap();
        o.remove("start");
        o.remove("duration");
    }
    assert_eq!(stripped, plain);
    for f in ["timed.json", "timed.ron"] {
        let o = reach_in(d.path(), &["check", f]);
        assert_eq!(o.status.code(), Some(0), "{f}: {}", text(&o.stdout));
        let out = format!("{f}.traj.json");
        let o = reach_in(d.path(), &["trajectory", f, "-o", &out]);
        assert_eq!(o.status.code(), Some(0));
        assert!(
            std::fs::read(d.path().join(&out)).unwrap()
                == std::fs::read(d.path().join("t.json")).unwrap(),
            "{f}"
        );
    }
}

/// The delay (hundredths of a second) of every frame of a GIF, from its graphic control
/// extensions, walking the block structure.
fn gif_delays(bytes: &[u8]) -> Vec<u16> {
    assert_eq!(&bytes[..6], b"GIF89a");
    let table = |flags: u8| {
        if flags & 0x80 != 0 {
            3 << ((flags & 7) + 1)
        } else {
            0
        }
    };
    let mut i = 13 + table(bytes[10]);
    let skip_blocks = |mut i: usize| {
        while bytes[i] != 0 {
            i += bytes[i] as usize + 1;
        }
        i + 1
    };
    let mut delays = Vec::new();
    loop {
        match bytes[i] {
            0x21 => {
                if bytes[i + 1] == 0xF9 {
                    delays.push(u16::from_le_bytes([bytes[i + 4], bytes[i + 5]]));
                }
                i = skip_blocks(i + 2);
            }
            0x2C => {
                i += 10 + table(bytes[i + 9]);
                i = skip_blocks(i + 1);
            }
            0x3B => return delays,
            b => panic!("unexpected GIF block 0x{b:02x} at {i}"),
        }
    }
}

#[test]
fn smooth_animation_has_a_frame_every_speed_over_fps_seconds_and_a_timeline() {
    let d = tempfile::tempdir().unwrap();
    strict_plan(d.path());
    // 900.4 s of motion at 40 s a second, 10 fps: a frame every 4 s of motion, so
    // ceil(900.4 / 4) = 226 intervals and 227 frames (the last shows the end exactly).
    let o = reach_in(
        d.path(),
        &[
            "render", "p.json", "--smooth", "--fps", "10", "--speed", "40", "-o", "a.gif",
            "--frames", "f",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let total: f64 = 900.4;
    let expected = (total / (40.0 / 10.0)).ceil() as usize + 1;
    assert_eq!(expected, 227);
    let out = text(&o.stdout);
    assert!(
        out.starts_with(
            "empty10-strict: 227 frames (smooth: 900.4 s of motion at speed 40 and 10 fps), a.gif "
        ) && out.contains(", frames in f, timeline a.timeline.png, "),
        "{out}"
    );
    let frames = std::fs::read_dir(d.path().join("f")).unwrap().count();
    assert_eq!(frames, expected);
    let delays = gif_delays(&std::fs::read(d.path().join("a.gif")).unwrap());
    assert_eq!(delays.len(), expected);
    // 1 / fps each; the last frame held as the plan's render settings say.
    assert!(
        delays[..expected - 1].iter().all(|&c| c == 10),
        "{delays:?}"
    );
    let png = std::fs::read(d.path().join("a.timeline.png")).unwrap();
    assert_eq!(&png[1..4], b"PNG");

    // The same twice: byte-identical GIF and timeline.
    let o = reach_in(
        d.path(),
        &[
            "render", "p.json", "--smooth", "--fps", "10", "--speed", "40", "-o", "b.gif",
        ],
    );
    assert_eq!(o.status.code(), Some(0));
    assert!(
        std::fs::read(d.path().join("a.gif")).unwrap()
            == std::fs::read(d.path().join("b.gif")).unwrap()
    );
    assert!(png == std::fs::read(d.path().join("b.timeline.png")).unwrap());

    // Defaults: 15 fps, speed 50; `reach run --smooth` writes the same GIF for the plan it
    // makes (its plan is the same plan).
    let o = reach_in(d.path(), &["render", "p.json", "--smooth", "-o", "c.gif"]);
    assert_eq!(o.status.code(), Some(0));
    let n = (total / (50.0 / 15.0)).ceil() as usize + 1;
    assert!(text(&o.stdout).starts_with(&format!("empty10-strict: {n} frames ")));
    let delays = gif_delays(&std::fs::read(d.path().join("c.gif")).unwrap());
    assert_eq!(delays.len(), n);
    assert!(
        delays[..n - 1].iter().all(|&c| c == 7),
        "100 / 15 rounds to 7"
    );
    let o = reach_in(
        d.path(),
        &[
            "run",
            &scenario("empty10-strict"),
            "--planner",
            "greedy-recover",
            "--smooth",
            "--out",
            "run",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    assert!(
        std::fs::read(d.path().join("c.gif")).unwrap()
            == std::fs::read(d.path().join("run/empty10-strict.gif")).unwrap()
    );
    assert!(d.path().join("run/empty10-strict.timeline.png").is_file());
    assert_eq!(
        std::fs::read_dir(d.path().join("run/empty10-strict/frames"))
            .unwrap()
            .count(),
        n
    );
}

//! Golden smooth frames and timeline: `tests/golden/empty10-smooth/` holds a committed
//! plan (`plan.json`), a few frames of its smooth animation at the default options (mid
//! swivel of a foot move, mid extension of another, mid body move, the last frame) and
//! its timeline figure (`timeline.png`), compared pixel by pixel as `golden.rs` does. The
//! trajectory comes from the committed plan under the default motion model, so neither a
//! planner change nor a re-plan can fail this test: only the renderer and the motion
//! model can.
//!
//! To accept a change on purpose (look at the diff images first):
//!
//! ```text
//! REACH_UPDATE_GOLDEN=1 cargo test -p reach-render --test all smooth_golden::
//! ```

use crate::common;

use reach_core::PlanFile;
use reach_core::{Limits, Phase, Trajectory};
use reach_render::diff::compare_dirs;
use reach_render::output::{frame_name, write_png};
use reach_render::smooth::{self, SmoothOptions, SmoothScene};
use reach_render::timeline;
use std::path::Path;

const SET: &str = "empty10-smooth";

fn trajectory(plan: &PlanFile) -> Trajectory {
    let states: Vec<_> = plan.steps.iter().map(|s| s.state).collect();
    Trajectory::new(Limits::defaults(&plan.robot), plan.start, &states).expect("one move a step")
}

/// The frame whose time is inside the `k`-th phase `phase` of the plan's foot moves or body
/// moves and nearest its middle.
fn frame_in(s: &SmoothScene, phase: Phase, k: usize) -> usize {
    let span = s
        .trajectory
        .actions
        .iter()
        .flat_map(|a| a.phases.iter().copied())
        .filter(|p| p.phase == phase)
        .nth(k)
        .expect("the plan has that phase");
    let mid = span.start_s + span.duration_s / 2.0;
    let inside = |t: f64| t > span.start_s && t < span.start_s + span.duration_s;
    (0..s.frame_count())
        .filter(|&j| inside(s.times()[j]))
        .min_by(|&a, &b| {
            let d = |j: usize| (s.times()[j] - mid).abs();
            d(a).total_cmp(&d(b))
        })
        .unwrap_or_else(|| panic!("no frame inside {phase} {k}: lower the speed"))
}

/// The frames kept: mid swivel of the first foot move, mid extension of the third, mid
/// first body move, and the last frame.
fn picks(s: &SmoothScene) -> Vec<usize> {
    let mut v = vec![
        frame_in(s, Phase::Swivel, 0),
        frame_in(s, Phase::Extend, 2),
        frame_in(s, Phase::Translate, 0),
        s.frame_count() - 1,
    ];
    v.sort();
    v.dedup();
    v
}

/// Draws the kept frames and the timeline of the plan into `dir`.
fn draw(plan: &PlanFile, dir: &Path) -> usize {
    let traj = trajectory(plan);
    let s = SmoothScene::new(plan, &traj, SmoothOptions::default()).expect("scene");
    let picks = picks(&s);
    for &j in &picks {
        let f = smooth::render_frame(&s, j).expect("render");
        write_png(&dir.join(frame_name(j)), &f).expect("write frame");
    }
    let title = timeline::title(&plan.scenario, &traj);
    timeline::write(&dir.join("timeline.png"), &traj, &title).expect("write timeline");
    picks.len()
}

#[test]
fn empty10_smooth_frames_and_timeline_match_their_goldens() {
    let golden = common::root().join("tests/golden").join(SET);
    let plan_path = golden.join("plan.json");
    if std::env::var_os("REACH_UPDATE_GOLDEN").is_some_and(|v| v == "1") {
        let mut plan = common::plan("empty10");
        plan.stats.seconds = 0.0;
        std::fs::create_dir_all(&golden).expect("golden dir");
        plan.save(&plan_path).expect("write golden plan");
        for e in std::fs::read_dir(&golden).expect("golden dir").flatten() {
            if e.path().extension().is_some_and(|x| x == "png") {
                std::fs::remove_file(e.path()).expect("remove old golden");
            }
        }
        let n = draw(&plan, &golden);
        eprintln!(
            "regenerated the plan, {n} frames and the timeline in {}",
            golden.display()
        );
        return;
    }
    let plan = PlanFile::load(&plan_path).unwrap_or_else(|e| {
        panic!("{e}: no golden plan; make it and the frames with REACH_UPDATE_GOLDEN=1")
    });
    let out = common::root().join("tests/golden-diff").join(SET);
    let _ = std::fs::remove_dir_all(&out);
    let actual = out.join("actual");
    draw(&plan, &actual);
    let diffs = out.join("diff");
    let report = compare_dirs(&golden, &actual, 0, Some(&diffs)).expect("compare");
    if report.exit_code() != 0 {
        panic!(
            "{SET}: smooth frames or timeline differ from tests/golden/{SET}/.\n{}\
             Drawn now: {}\nDiff images: {}\n\
             If the change is intended: REACH_UPDATE_GOLDEN=1 cargo test -p reach-render --test all smooth_golden::",
            report.table(),
            actual.display(),
            diffs.display(),
        );
    }
    let _ = std::fs::remove_dir_all(&out);
}

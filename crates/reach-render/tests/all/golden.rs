//! Golden frames: a few frames of each golden set (first, three in the middle, last) are
//! kept in `tests/golden/<set>/` with the plan they are drawn from (`plan.json`), and
//! compared pixel by pixel (decoded, not as bytes). The frames are drawn from that
//! committed plan, not from a fresh solve, so a change of planner cannot fail this test:
//! it tests the renderer only. One set also keeps its overview figure as SVG
//! (`overview.svg`), compared byte for byte: SVG is text, so equal drawings are equal bytes.
//!
//! On a difference the frames drawn now and diff images (expected | actual | changed in
//! red), or the SVG drawn now, are written to the git-ignored `tests/golden-diff/<set>/`
//! and named in the failure. To accept a change on purpose, re-plan and regenerate the
//! plans, frames and SVG:
//!
//! ```text
//! REACH_UPDATE_GOLDEN=1 cargo test -p reach-render --test all golden::
//! ```

use crate::common;

use reach_core::PlanFile;
use reach_render::diff::compare_dirs;
use reach_render::frame::render_frame;
use reach_render::output::{frame_name, write_png};
use reach_render::svg::overview_svg;
use reach_render::Scene;
use std::path::Path;

/// A golden set: its folder name, the scenario it is planned from, the planner if not the
/// scenario's own, and whether its overview SVG is kept too.
struct Set {
    name: &'static str,
    scenario: &'static str,
    planner: Option<&'static str>,
    svg: bool,
}

/// The golden SVG's file name in its set's folder.
const SVG_NAME: &str = "overview.svg";

/// Where two texts first differ: the line number and both lines (`None` when equal).
fn first_difference(expected: &str, actual: &str) -> Option<(usize, String, String)> {
    if expected == actual {
        return None;
    }
    let show = |l: Option<&str>| l.map_or("(end of file)".to_string(), str::to_string);
    let (mut e, mut a) = (expected.lines(), actual.lines());
    for n in 1.. {
        match (e.next(), a.next()) {
            (Some(x), Some(y)) if x == y => {}
            (None, None) => break,
            (x, y) => return Some((n, show(x), show(y))),
        }
    }
    // Every line equal, the texts not: they differ in line endings or the final newline.
    Some((0, "(same lines, other line endings)".into(), String::new()))
}

/// Compares the scene's overview SVG with the golden one; on a difference writes the SVG
/// drawn now beside the diff images and says where the two first differ.
fn compare_svg(name: &str, scene: &Scene, golden_dir: &Path, out: &Path) -> Option<String> {
    let golden_path = golden_dir.join(SVG_NAME);
    let expected = std::fs::read_to_string(&golden_path).unwrap_or_else(|e| {
        panic!(
            "{}: {e}: no golden SVG; make it with REACH_UPDATE_GOLDEN=1",
            golden_path.display()
        )
    });
    let actual = overview_svg(scene).expect("svg");
    let (line, want, got) = first_difference(&expected, &actual)?;
    std::fs::create_dir_all(out).expect("diff dir");
    let actual_path = out.join(SVG_NAME);
    std::fs::write(&actual_path, &actual).expect("write actual svg");
    Some(format!(
        "{name}: the overview SVG differs from tests/golden/{name}/{SVG_NAME} \
         ({} bytes expected, {} drawn), first at line {line}:\n  expected: {want}\n  \
         drawn:    {got}\nSVG drawn now: {}\n",
        expected.len(),
        actual.len(),
        actual_path.display(),
    ))
}

/// Frames kept per scenario: first, quarter, half, three quarters, last.
fn selection(count: usize) -> Vec<usize> {
    let mut v = vec![0, count / 4, count / 2, 3 * count / 4, count - 1];
    v.dedup();
    v
}

fn clear_pngs(dir: &Path) {
    if let Ok(entries) = std::fs::read_dir(dir) {
        for e in entries.flatten() {
            if e.path().extension().is_some_and(|x| x == "png") {
                std::fs::remove_file(e.path()).expect("remove old golden");
            }
        }
    }
}

fn golden(set: &Set) {
    let name = set.name;
    let golden_dir = common::root().join("tests/golden").join(name);
    let plan_path = golden_dir.join("plan.json");
    if std::env::var_os("REACH_UPDATE_GOLDEN").is_some_and(|v| v == "1") {
        let mut plan = match set.planner {
            Some(p) => common::plan_with(set.scenario, p),
            None => common::plan(set.scenario),
        };
        // The wall-clock time is the only field that varies between runs.
        plan.stats.seconds = 0.0;
        std::fs::create_dir_all(&golden_dir).expect("golden dir");
        plan.save(&plan_path).expect("write golden plan");
        let scene = Scene::from_plan(&plan);
        let picks = selection(scene.frame_count());
        clear_pngs(&golden_dir);
        for &i in &picks {
            let f = render_frame(&scene, i).expect("render");
            write_png(&golden_dir.join(frame_name(i)), &f).expect("write golden");
        }
        if set.svg {
            let svg = overview_svg(&scene).expect("svg");
            std::fs::write(golden_dir.join(SVG_NAME), svg).expect("write golden svg");
        }
        eprintln!(
            "regenerated the plan and {} golden frames in {}",
            picks.len(),
            golden_dir.display()
        );
        return;
    }
    let plan = PlanFile::load(&plan_path).unwrap_or_else(|e| {
        panic!("{e}: no golden plan; make it and the frames with REACH_UPDATE_GOLDEN=1")
    });
    let scene = Scene::from_plan(&plan);
    let picks = selection(scene.frame_count());
    let out = common::root().join("tests/golden-diff").join(name);
    let _ = std::fs::remove_dir_all(&out);
    let actual = out.join("actual");
    for &i in &picks {
        let f = render_frame(&scene, i).expect("render");
        write_png(&actual.join(frame_name(i)), &f).expect("write actual");
    }
    let diffs = out.join("diff");
    let report = compare_dirs(&golden_dir, &actual, 0, Some(&diffs)).expect("compare");
    let mut failure = String::new();
    if report.exit_code() != 0 {
        failure = format!(
            "{name}: frames differ from tests/golden/{name}/ (the plan has {} frames).\n{}\
             Frames drawn now: {}\nDiff images: {}\n",
            scene.frame_count(),
            report.table(),
            actual.display(),
            diffs.display(),
        );
    }
    if set.svg {
        failure += &compare_svg(name, &scene, &golden_dir, &out).unwrap_or_default();
    }
    if !failure.is_empty() {
        panic!(
            "{failure}If the change is intended: \
             REACH_UPDATE_GOLDEN=1 cargo test -p reach-render --test all golden::"
        );
    }
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn empty10_matches_its_golden_frames() {
    golden(&Set {
        name: "empty10",
        scenario: "empty10",
        planner: None,
        svg: false,
    });
}

/// Also its overview SVG: obstacles, the body path and every subgoal as a ghost.
#[test]
fn cluttered_matches_its_golden_frames_and_svg() {
    golden(&Set {
        name: "cluttered",
        scenario: "cluttered",
        planner: None,
        svg: true,
    });
}

/// A plan with tailored subgoal stances: its intermediate subgoals are body cells, so
/// their ghosts clear when the body gets there, not on an exact match of the feet.
#[test]
fn cluttered_greedy_recover_matches_its_golden_frames() {
    golden(&Set {
        name: "cluttered-greedy-recover",
        scenario: "cluttered",
        planner: Some("greedy-recover"),
        svg: false,
    });
}

//! Golden frames: a few frames of each scenario (first, three in the middle, last) are
//! kept in `tests/golden/<scenario>/` and compared pixel by pixel (decoded, not as bytes).
//!
//! On a difference the frames drawn now and diff images (expected | actual | changed in
//! red) are written to the git-ignored `tests/golden-diff/<scenario>/` and named in the
//! failure. To accept a change on purpose, regenerate the references:
//!
//! ```text
//! REACH_UPDATE_GOLDEN=1 cargo test -p reach-render --test golden
//! ```

mod common;

use reach_render::diff::compare_dirs;
use reach_render::frame::render_frame;
use reach_render::output::{frame_name, write_png};
use std::path::Path;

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

fn golden(name: &str) {
    let scene = common::scene(name);
    let picks = selection(scene.frame_count());
    let golden_dir = common::root().join("tests/golden").join(name);
    if std::env::var_os("REACH_UPDATE_GOLDEN").is_some_and(|v| v == "1") {
        clear_pngs(&golden_dir);
        for &i in &picks {
            let f = render_frame(&scene, i).expect("render");
            write_png(&golden_dir.join(frame_name(i)), &f).expect("write golden");
        }
        eprintln!(
            "regenerated {} golden frames in {}",
            picks.len(),
            golden_dir.display()
        );
        return;
    }
    assert!(
        golden_dir.is_dir(),
        "no golden frames in {}: make them with REACH_UPDATE_GOLDEN=1",
        golden_dir.display()
    );
    let out = common::root().join("tests/golden-diff").join(name);
    let _ = std::fs::remove_dir_all(&out);
    let actual = out.join("actual");
    for &i in &picks {
        let f = render_frame(&scene, i).expect("render");
        write_png(&actual.join(frame_name(i)), &f).expect("write actual");
    }
    let diffs = out.join("diff");
    let report = compare_dirs(&golden_dir, &actual, 0, Some(&diffs)).expect("compare");
    if report.exit_code() != 0 {
        panic!(
            "{name}: frames differ from tests/golden/{name}/ (the plan has {} frames).\n{}\
             Frames drawn now: {}\nDiff images: {}\n\
             If the change is intended: REACH_UPDATE_GOLDEN=1 cargo test -p reach-render --test golden",
            scene.frame_count(),
            report.table(),
            actual.display(),
            diffs.display(),
        );
    }
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn empty10_matches_its_golden_frames() {
    golden("empty10");
}

#[test]
fn cluttered_matches_its_golden_frames() {
    golden("cluttered");
}

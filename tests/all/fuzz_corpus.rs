//! Replays the committed fuzz corpora (`fuzz/corpus/<target>/`) through the same harness
//! bodies the fuzz targets run (`fuzz/harness.rs`), so every input the fuzzers kept, and every
//! crash they found, stays a regression test in the ordinary test suite.

mod harness {
    include!("../../fuzz/harness.rs");
}

use std::path::Path;

fn replay(target: &str, run: fn(&[u8])) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("fuzz/corpus")
        .join(target);
    let mut entries: Vec<_> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .collect();
    entries.sort();
    assert!(!entries.is_empty(), "empty corpus {}", dir.display());
    for path in entries {
        let data = std::fs::read(&path).unwrap();
        let result = std::panic::catch_unwind(|| run(&data));
        assert!(result.is_ok(), "{} panics on {}", target, path.display());
    }
}

#[test]
fn scenario_corpus() {
    replay("scenario", harness::scenario);
}

#[test]
fn plan_check_corpus() {
    replay("plan_check", harness::plan_check);
}

#[test]
fn planners_corpus() {
    replay("planners", harness::planners);
}

#[test]
fn diff_png_corpus() {
    replay("diff_png", harness::diff_png);
}

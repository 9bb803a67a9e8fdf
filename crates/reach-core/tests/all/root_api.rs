//! The workspace's own crates use reach-core through its root only (`reach_core::PlanFile`,
//! not `reach_core::plan::PlanFile`): the root is the API, and what it re-exports is what
//! the binary, the renderer, the benches, the Python module and the fuzz targets need
//! (the renderer's and reach-bench's tests, benches and examples too). reach-core's own
//! tests reach further in, through its `testing` feature.
//!
//! Read from the sources: every `reach_core::` path outside comments whose next segment is
//! a lower-case name (a module) is a non-root import.

use std::path::{Path, PathBuf};

/// The source folders of the crates that depend on reach-core, from the workspace root.
const CRATE_SOURCES: &[&str] = &[
    "crates/reach-cli",
    "crates/reach-render",
    "crates/reach-bench",
    "crates/reach-py/src",
    "fuzz/fuzz_targets",
    "fuzz/harness.rs",
];

fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn rust_files(path: &Path, out: &mut Vec<PathBuf>) {
    if path.is_file() {
        out.push(path.to_path_buf());
        return;
    }
    for e in std::fs::read_dir(path).expect("read dir").flatten() {
        let p = e.path();
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

/// The non-root `reach_core::` paths on one line of code (comments removed).
fn non_root_paths(line: &str) -> Vec<String> {
    let code = line.split("//").next().unwrap_or("");
    code.match_indices("reach_core::")
        .filter_map(|(i, m)| {
            let rest = &code[i + m.len()..];
            let seg: String = rest
                .chars()
                .take_while(|c| c.is_alphanumeric() || *c == '_')
                .collect();
            let module = seg.chars().next().is_some_and(|c| c.is_ascii_lowercase())
                && rest[seg.len()..].starts_with("::");
            module.then(|| format!("reach_core::{seg}::"))
        })
        .collect()
}

#[test]
fn the_detector_tells_root_paths_from_module_paths() {
    assert_eq!(
        non_root_paths("use reach_core::plan::PlanFile;"),
        ["reach_core::plan::"]
    );
    assert!(non_root_paths("use reach_core::{PlanFile, Scenario};").is_empty());
    assert!(non_root_paths("let n = reach_core::read_text(p);").is_empty());
    assert!(non_root_paths("// see reach_core::plan::check").is_empty());
}

#[test]
fn workspace_crates_import_only_the_root() {
    let mut files = Vec::new();
    for dir in CRATE_SOURCES {
        rust_files(&workspace().join(dir), &mut files);
    }
    assert!(files.len() > 20, "the sources were not found: {files:?}");
    let mut broken = Vec::new();
    for f in &files {
        let text = std::fs::read_to_string(f).expect("read source");
        for (n, line) in text.lines().enumerate() {
            for p in non_root_paths(line) {
                broken.push(format!("{}:{}: {p}", f.display(), n + 1));
            }
        }
    }
    assert!(
        broken.is_empty(),
        "import these from the reach-core root (re-export them in lib.rs if missing):\n{}",
        broken.join("\n")
    );
}

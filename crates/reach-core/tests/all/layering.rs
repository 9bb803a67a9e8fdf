//! The dependency rule between reach-core's modules (docs/architecture.md): each module
//! uses only the modules listed for it here, so that the search kernels know nothing of
//! planners, the guide and the exact building blocks nothing of the planners that use
//! them, and the planners nothing of scenario or plan files.
//!
//! Read from the sources: every `crate::` path outside comments, with the names of a
//! `use crate::{A, B}` list mapped to the module that the crate root re-exports them from.
//! Unit tests (from a file's first `#[cfg(test)]` on) may use anything.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Each module and the modules its (non-test) code may use.
const ALLOWED: &[(&str, &[&str])] = &[
    ("model", &[]),
    ("rules", &["model"]),
    ("problem", &["model", "rules", "motion"]),
    ("search", &[]),
    ("guide", &["model", "rules", "problem", "search"]),
    ("exact", &["model", "rules", "problem", "search", "motion"]),
    (
        "planner",
        &[
            "model", "rules", "problem", "search", "guide", "exact", "motion",
        ],
    ),
    (
        "scenario",
        &[
            "model", "rules", "problem", "search", "guide", "exact", "planner", "motion",
        ],
    ),
    (
        "plan",
        &[
            "model", "rules", "problem", "search", "guide", "exact", "planner", "scenario",
            "motion",
        ],
    ),
    ("motion", &["model"]),
    (
        "library",
        &[
            "model", "rules", "problem", "search", "guide", "exact", "planner", "scenario", "plan",
            "motion",
        ],
    ),
    ("rng", &[]),
    (
        "front",
        &[
            "model", "rules", "problem", "search", "guide", "exact", "planner", "scenario", "plan",
            "motion", "library",
        ],
    ),
    (
        "simulate",
        &[
            "model", "rules", "problem", "search", "guide", "exact", "planner", "scenario", "plan",
            "motion", "library", "rng",
        ],
    ),
];

fn src() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("src")
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).expect("read dir").flatten() {
        let p = e.path();
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

fn idents(s: &str) -> impl Iterator<Item = &str> {
    s.split(|c: char| !(c.is_alphanumeric() || c == '_'))
        .filter(|w| !w.is_empty())
}

/// The module each name re-exported at the crate root comes from (`Cell` -> `model`).
fn root_names(lib: &str) -> BTreeMap<String, String> {
    let mut names = BTreeMap::new();
    let mut current: Option<(String, String)> = None;
    for line in lib.lines() {
        let line = line.trim();
        if let Some(rest) = line.strip_prefix("pub use ") {
            let module = idents(rest).next().unwrap_or_default().to_string();
            current = Some((module, String::new()));
        }
        if let Some((module, text)) = current.as_mut() {
            text.push_str(line);
            text.push(' ');
            if line.ends_with(';') {
                let list = text.split_once("::").map_or("", |(_, l)| l);
                for name in idents(list) {
                    names.insert(name.to_string(), module.clone());
                }
                current = None;
            }
        }
    }
    names
}

/// The modules named by `crate::` paths in `code` (a `use crate::{...}` list whole).
fn used_modules(code: &str, modules: &[&str], root: &BTreeMap<String, String>) -> Vec<String> {
    let mut used = Vec::new();
    for (i, _) in code.match_indices("crate::") {
        let rest = &code[i + "crate::".len()..];
        let names: Vec<&str> = if let Some(list) = rest.strip_prefix('{') {
            idents(&list[..list.find('}').unwrap_or(list.len())]).collect()
        } else {
            idents(rest).take(1).collect()
        };
        for name in names {
            if modules.contains(&name) {
                used.push(name.to_string());
            } else if let Some(m) = root.get(name) {
                used.push(m.clone());
            }
        }
    }
    used
}

#[test]
fn no_module_uses_one_it_may_not() {
    let lib = std::fs::read_to_string(src().join("lib.rs")).expect("lib.rs");
    let root = root_names(&lib);
    assert!(
        root.get("Cell").is_some_and(|m| m == "model")
            && root.get("Termination").is_some_and(|m| m == "planner"),
        "the crate root's re-exports were not read: {root:?}"
    );
    let modules: Vec<&str> = ALLOWED.iter().map(|(m, _)| *m).collect();
    let mut files = Vec::new();
    rust_files(&src(), &mut files);
    files.sort();
    let mut broken = Vec::new();
    let mut checked = 0;
    for file in &files {
        let rel = file
            .strip_prefix(src())
            .unwrap()
            .to_string_lossy()
            .replace('\\', "/");
        if rel == "lib.rs" {
            continue;
        }
        let module = rel.split('/').next().unwrap().trim_end_matches(".rs");
        let allowed = ALLOWED
            .iter()
            .find(|(m, _)| *m == module)
            .unwrap_or_else(|| panic!("{rel}: module `{module}` is not in ALLOWED"))
            .1;
        let text = std::fs::read_to_string(file).expect("read source");
        let code: String = text
            .lines()
            .take_while(|l| !l.contains("#[cfg(test)]"))
            .filter(|l| !l.trim_start().starts_with("//"))
            .collect::<Vec<_>>()
            .join("\n");
        checked += 1;
        for used in used_modules(&code, &modules, &root) {
            if used != module && !allowed.contains(&used.as_str()) {
                broken.push(format!("{rel}: `{module}` uses `{used}`"));
            }
        }
    }
    assert!(checked > 50, "only {checked} source files read");
    broken.sort();
    broken.dedup();
    assert!(
        broken.is_empty(),
        "modules use modules they may not (docs/architecture.md):\n{}",
        broken.join("\n")
    );
}

#[test]
fn a_kernel_importing_a_planner_type_is_caught() {
    let lib = std::fs::read_to_string(src().join("lib.rs")).expect("lib.rs");
    let root = root_names(&lib);
    let modules: Vec<&str> = ALLOWED.iter().map(|(m, _)| *m).collect();
    let code = "use crate::planner::Outcome;\nuse crate::{Cell,\n    Status};";
    assert_eq!(
        used_modules(code, &modules, &root),
        ["planner", "model", "planner"]
    );
}

/// Every file or folder that docs/architecture.md's table of modules names (a backticked
/// `name.rs` or `name/` in a module's row) exists in that module (at any depth below it:
/// `shapes.rs` in the row of `exact/` is `exact/patterns/shapes.rs`), so the table cannot
/// outlive a module it describes.
#[test]
fn architecture_names_only_modules_that_exist() {
    let doc = src().join("../../../docs/architecture.md");
    let text = std::fs::read_to_string(&doc).expect("docs/architecture.md");
    let mut files = Vec::new();
    rust_files(&src(), &mut files);
    let rel: Vec<String> = files
        .iter()
        .map(|f| {
            f.strip_prefix(src())
                .unwrap()
                .to_string_lossy()
                .replace('\\', "/")
        })
        .collect();
    let mut missing = Vec::new();
    let mut named = 0;
    for line in text.lines().filter(|l| l.starts_with("| `")) {
        let spans: Vec<&str> = line.split('`').skip(1).step_by(2).collect();
        let Some(module) = spans.first() else {
            continue;
        };
        if !module.ends_with('/') && !module.ends_with(".rs") {
            continue;
        }
        let base = module.trim_end_matches('/');
        for span in &spans {
            let is_path = span.ends_with(".rs") || span.ends_with('/');
            if !is_path || span.contains(' ') || span.starts_with("docs") {
                continue;
            }
            named += 1;
            let name = span.trim_end_matches('/');
            let found = rel.iter().any(|r| {
                let inside = r == base || r.starts_with(&format!("{base}/"));
                let hit = r.ends_with(&format!("/{name}"))
                    || r == name
                    || r.contains(&format!("/{name}/"))
                    || r.starts_with(&format!("{name}/"));
                (inside || span == module) && hit
            });
            if !found {
                missing.push(format!("{module}: `{span}`"));
            }
        }
    }
    assert!(named >= 30, "only {named} paths read from the module table");
    assert!(
        missing.is_empty(),
        "docs/architecture.md names what does not exist:\n{}",
        missing.join("\n")
    );
}

/// A planner builds its move generators within the solve's budget
/// (`MoveGen::budgeted`): `MoveGen::new` builds its tables on a termination of its own,
/// which no time limit stops (`auto`'s windows built one after a 0.2 s budget had run out
/// and ran on to 0.57 s, at reach 7 under strict).
#[test]
fn planners_build_their_generators_within_the_budget() {
    let mut files = Vec::new();
    rust_files(&src().join("planner"), &mut files);
    assert!(files.len() > 10, "{} planner files", files.len());
    let mut found = Vec::new();
    for f in files {
        let text = std::fs::read_to_string(&f).expect("read source");
        // The library code only: a test module may build whatever it likes.
        let code = text.split("#[cfg(test)]").next().unwrap_or("");
        if code.contains("MoveGen::new(") {
            found.push(f.display().to_string());
        }
    }
    assert!(found.is_empty(), "MoveGen::new in {found:?}");
}

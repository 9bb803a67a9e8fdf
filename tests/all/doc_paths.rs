//! The README and docs/*.md name files and library items that exist: every backticked
//! repository path (`crates/...`, `tests/...`, a source file such as `exact/moves.rs`) is a
//! file or folder of the workspace, and every backticked `reach_core::...`,
//! `reach_render::...` or `reach_bench::...` path starts with modules and an item that its
//! crate's sources define. A file moved without its docs fails here with the line that
//! names it.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Folders at the top of the repository that a doc path may start with.
const TOP: &[&str] = &[
    "crates/",
    "docs/",
    "tests/",
    "scenarios/",
    "scripts/",
    "fuzz/",
    "assets/",
    ".ci/",
    ".github/",
];

/// Written by runs, not kept in the repository (git-ignored).
const GENERATED: &[&str] = &["tests/golden-diff/", "fuzz/artifacts/", "fuzz/target/"];

/// Every file of the workspace, relative to its root, `/`-separated (build output and
/// generated folders left out).
fn workspace_files() -> BTreeSet<String> {
    fn walk(dir: &Path, rel: &str, out: &mut BTreeSet<String>) {
        for e in std::fs::read_dir(dir).expect("read dir").flatten() {
            let name = e.file_name().to_string_lossy().into_owned();
            let path = if rel.is_empty() {
                name.clone()
            } else {
                format!("{rel}/{name}")
            };
            if matches!(name.as_str(), "target" | ".git" | "out" | "bench-out") {
                continue;
            }
            if e.file_type().is_ok_and(|t| t.is_dir()) {
                walk(&e.path(), &path, out);
            } else {
                out.insert(path);
            }
        }
    }
    let mut out = BTreeSet::new();
    walk(&root(), "", &mut out);
    out
}

/// `(line number, span)` of every inline code span outside fenced blocks; a span may run
/// over a line break (read as a space), not over a paragraph's end.
fn code_spans(text: &str) -> Vec<(usize, String)> {
    let mut spans = Vec::new();
    let mut fenced = false;
    let mut open: Option<(usize, String)> = None;
    for (n, line) in text.lines().enumerate() {
        if line.trim_start().starts_with("```") {
            fenced = !fenced;
            open = None;
            continue;
        }
        if fenced || line.trim().is_empty() {
            open = None;
            continue;
        }
        for c in line.chars() {
            match (c, open.take()) {
                ('`', Some(span)) => spans.push(span),
                ('`', None) => open = Some((n + 1, String::new())),
                (c, Some((at, mut span))) => {
                    span.push(c);
                    open = Some((at, span));
                }
                (_, None) => {}
            }
        }
        if let Some((_, span)) = open.as_mut() {
            span.push(' ');
        }
    }
    spans
}

/// A segment that stands for a name the reader picks (`NAME`, `TARGET`, `<set>`).
fn placeholder(segment: &str) -> bool {
    segment.contains('<')
        || (!segment.is_empty()
            && segment
                .chars()
                .all(|c| c.is_ascii_uppercase() || c == '-' || c == '_'))
}

/// Why a backticked path names nothing in the workspace (`None`: it exists, or it is not a
/// repository path).
fn missing_path(span: &str, files: &BTreeSet<String>) -> Option<String> {
    if span.contains(char::is_whitespace) || span.contains("://") {
        return None;
    }
    if !TOP.iter().any(|t| span.starts_with(t)) && !span.ends_with(".rs") {
        return None;
    }
    if GENERATED.iter().any(|g| span.starts_with(g)) || span.split('/').any(placeholder) {
        return None;
    }
    let path = span.trim_end_matches('/');
    // A glob (`rules/*.rs`): its folder must exist.
    let path = match path.find('*') {
        Some(i) => path[..i].trim_end_matches('/'),
        None => path,
    };
    let dir = format!("{path}/");
    let at_root = files.contains(path) || files.iter().any(|f| f.starts_with(&dir));
    // Or named from inside its crate (`exact/moves.rs`, `draw.rs`, a crate's `tests/x.rs`);
    // a `crates/...` path must be whole.
    let (tail, tail_dir) = (format!("/{path}"), format!("/{path}/"));
    let inside = !span.starts_with("crates/")
        && files
            .iter()
            .any(|f| f.ends_with(&tail) || f.contains(&tail_dir));
    let found = at_root || inside;
    (!found).then(|| format!("no such file or folder: {span}"))
}

/// Whether the module source `text` defines or re-exports `name`.
fn defines(text: &str, name: &str) -> bool {
    let word = |s: &str| {
        s.split(|c: char| !(c.is_alphanumeric() || c == '_'))
            .any(|w| w == name)
    };
    text.lines().any(|l| {
        let l = l.trim_start();
        let item = [
            "fn ", "struct ", "enum ", "trait ", "const ", "type ", "static ",
        ]
        .iter()
        .any(|k| {
            l.split(k)
                .nth(1)
                .is_some_and(|rest| rest.starts_with(name) && word(rest))
        });
        item || (l.starts_with("pub use") && word(l))
    }) || {
        // A re-export list spanning lines: `pub use x::{\n    A, B,\n};`.
        let mut in_use = false;
        text.lines().any(|l| {
            if l.trim_start().starts_with("pub use") && l.contains('{') && !l.contains('}') {
                in_use = true;
                return false;
            }
            if in_use && l.contains('}') {
                in_use = false;
            }
            in_use && word(l)
        })
    }
}

/// Why a backticked `reach_core::a::b` names nothing (`None`: its modules and its first
/// item exist; what follows an item, a method or a variant, is not checked).
fn missing_item(span: &str) -> Option<String> {
    let span = span.split(['(', '<', ' ', ',']).next().unwrap_or(span);
    let mut segs = span.split("::");
    let krate = segs.next()?;
    let dir = match krate {
        "reach_core" => "crates/reach-core/src",
        "reach_render" => "crates/reach-render/src",
        "reach_bench" => "crates/reach-bench/src",
        _ => return None,
    };
    let mut dir = root().join(dir);
    let mut file = dir.join("lib.rs");
    for seg in segs {
        if seg.is_empty() {
            break;
        }
        let (as_file, as_dir) = (dir.join(format!("{seg}.rs")), dir.join(seg).join("mod.rs"));
        let text = std::fs::read_to_string(&file).unwrap_or_default();
        let declared = text.contains(&format!("mod {seg};"));
        if declared && as_file.is_file() {
            file = as_file;
            dir = dir.join(seg);
        } else if declared && as_dir.is_file() {
            file = as_dir;
            dir = dir.join(seg);
        } else if defines(&text, seg) {
            return None;
        } else {
            return Some(format!(
                "{span}: no module or item `{seg}` in {}",
                file.strip_prefix(root()).unwrap_or(&file).display()
            ));
        }
    }
    None
}

#[test]
fn docs_name_only_files_and_items_that_exist() {
    let files = workspace_files();
    let mut docs = vec![root().join("README.md")];
    let mut in_docs: Vec<PathBuf> = std::fs::read_dir(root().join("docs"))
        .expect("docs/")
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "md"))
        .collect();
    in_docs.sort();
    docs.extend(in_docs);
    let mut wrong = Vec::new();
    let mut checked = 0;
    for doc in &docs {
        let text = std::fs::read_to_string(doc).expect("read doc");
        let name = doc
            .strip_prefix(root())
            .unwrap_or(doc)
            .display()
            .to_string();
        for (line, span) in code_spans(&text) {
            let why = if span.starts_with("reach_") {
                checked += 1;
                missing_item(&span)
            } else {
                let why = missing_path(&span, &files);
                checked += usize::from(span.ends_with(".rs") || span.starts_with("crates/"));
                why
            };
            if let Some(why) = why {
                wrong.push(format!("{name}:{line}: {why}"));
            }
        }
    }
    assert!(
        checked > 50,
        "only {checked} paths found: is the parser broken?"
    );
    assert!(
        wrong.is_empty(),
        "the docs name what does not exist (moved or renamed?):\n{}",
        wrong.join("\n")
    );
}

#[test]
fn the_checks_catch_stale_names() {
    let files = workspace_files();
    assert!(missing_path("crates/reach-core/src/limits.rs", &files).is_some());
    assert!(missing_path("src/statics.rs", &files).is_some());
    assert!(missing_path("crates/reach-core/src/scenario/limits.rs", &files).is_none());
    assert!(missing_path("exact/moves.rs", &files).is_none());
    assert!(missing_path("crates/reach-core/src/rules/*.rs", &files).is_none());
    assert!(missing_path("tests/golden/<set>/", &files).is_none());
    assert!(missing_item("reach_core::fsutil::write_atomic").is_some());
    assert!(missing_item("reach_core::check::check_plan").is_some());
    assert!(missing_item("reach_core::scenario::files::write_atomic").is_none());
    assert!(missing_item("reach_core::check_plan").is_none());
    assert!(missing_item("reach_core::motion").is_none());
    assert!(missing_item("reach_core::scenario::files::no_such_fn").is_some());
}

//! What the end-to-end tests of the `reach` binary share: running it, reading its output,
//! the paper's scenarios.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The workspace root (the `reach` package's folder).
pub fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// Runs the built `reach` binary with `args` in the workspace root.
pub fn reach(args: &[&str]) -> Output {
    reach_in(root(), args)
}

/// Runs the built `reach` binary with `args` in `dir`.
pub fn reach_in(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_reach"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("reach runs")
}

/// Output bytes as text.
pub fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

/// The path of `scenarios/NAME.ron`.
pub fn scenario(name: &str) -> String {
    scenario_path(name).display().to_string()
}

/// The path of `scenarios/NAME.ron`, as a path.
pub fn scenario_path(name: &str) -> PathBuf {
    root().join("scenarios").join(format!("{name}.ron"))
}

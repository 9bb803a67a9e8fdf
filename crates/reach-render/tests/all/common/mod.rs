//! Fixtures: the workspace's scenarios planned with their own planner (greedy).
#![allow(dead_code)]

use reach_core::planner_by_name;
use reach_core::PlanFile;
use reach_core::Scenario;
use reach_render::Scene;
use std::path::PathBuf;

/// The workspace root.
pub fn root() -> PathBuf {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
    root.canonicalize().unwrap_or(root)
}

/// The plan file of `scenarios/NAME.ron`.
pub fn plan(name: &str) -> PlanFile {
    let sc = Scenario::load(&root().join(format!("scenarios/{name}.ron"))).expect("scenario");
    let planner = planner_by_name(&sc.planner).expect("planner");
    let outcome = planner.solve(&sc.problem(), &sc.planner.budget);
    assert!(outcome.status.is_solved(), "{name}: {}", outcome.status);
    PlanFile::from_outcome(&sc, planner.name(), &outcome)
}

/// The plan file of `scenarios/NAME.ron` planned by `planner` instead of its own.
pub fn plan_with(name: &str, planner_name: &str) -> PlanFile {
    let mut sc = Scenario::load(&root().join(format!("scenarios/{name}.ron"))).expect("scenario");
    sc.planner.name = planner_name.to_string();
    let planner = planner_by_name(&sc.planner).expect("planner");
    let outcome = planner.solve(&sc.problem(), &sc.planner.budget);
    assert!(outcome.status.is_solved(), "{name}: {}", outcome.status);
    PlanFile::from_outcome(&sc, planner.name(), &outcome)
}

/// The scene of `scenarios/NAME.ron`.
pub fn scene(name: &str) -> Scene {
    Scene::from_plan(&plan(name))
}

/// A fresh, empty scratch folder under the target dir.
pub fn scratch(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("scratch dir");
    dir
}

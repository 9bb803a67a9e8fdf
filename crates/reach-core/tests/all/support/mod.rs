//! What the integration tests of reach-core share: the paper's scenarios, small worlds,
//! default stances, and one table cache for every solve of a test binary.
#![allow(dead_code)]

use reach_core::plan::PlanFile;
use reach_core::planner::{planner_by_name, Budget, Outcome, PlannerSettings, TableCache};
use reach_core::scenario::Scenario;
use reach_core::{Cell, Config, Env, Rect, Robot, World};
use std::path::PathBuf;
use std::sync::OnceLock;

/// The workspace root.
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// `scenarios/NAME` of the workspace (`NAME` with its `.ron`).
pub fn scenario(name: &str) -> Scenario {
    Scenario::load(&root().join("scenarios").join(name)).expect("scenario loads")
}

/// An obstacle by its two corners.
pub type Corners = ((i32, i32), (i32, i32));

/// A `w x h` world with these obstacles.
pub fn world(w: i32, h: i32, obstacles: &[Corners]) -> World {
    World {
        width: w,
        height: h,
        obstacles: obstacles
            .iter()
            .map(|&(a, b)| Rect::new(a.into(), b.into()))
            .collect(),
        anchors: None,
        stations: Vec::new(),
        grasp: None,
    }
}

/// [`world`] with a robot of this reach.
pub fn env(w: i32, h: i32, obstacles: &[Corners], reach: f64) -> Env {
    Env::new(world(w, h, obstacles), Robot::new(reach))
}

/// The default stance around body `(x, y)`.
pub fn stance(x: i32, y: i32) -> Config {
    Config::default_stance(Cell::new(x, y))
}

/// One pattern-table cache for the whole test binary, so that its many planners build
/// the shapes of a reach once (as one long-lived process would).
pub fn tables() -> TableCache {
    static TABLES: OnceLock<TableCache> = OnceLock::new();
    TABLES.get_or_init(TableCache::new).clone()
}

/// The scenario with its given guide and hind-foot measure dropped: our own A* body path
/// and line-of-sight subgoals, the cell-to-cell hind rule.
pub fn own_guide(mut sc: Scenario) -> Scenario {
    sc.planner.body_path = None;
    sc.planner.subgoals = None;
    sc.planner.hind_distance = None;
    sc
}

/// `sc` planned with `settings` (a registry planner) within `budget`: the outcome and its
/// plan file.
pub fn solve_with(
    sc: &Scenario,
    settings: &PlannerSettings,
    budget: &Budget,
) -> (Outcome, PlanFile) {
    let planner = planner_by_name(settings).expect("a registered planner");
    let outcome = planner.solve(&sc.problem(), budget);
    let plan = PlanFile::from_outcome(sc, planner.name(), &outcome);
    (outcome, plan)
}

/// `sc` planned by the planner called `name`, its other settings the scenario's.
pub fn solve(sc: &Scenario, name: &str, budget: &Budget) -> (Outcome, PlanFile) {
    let settings = PlannerSettings {
        name: name.into(),
        ..sc.planner.clone()
    };
    solve_with(sc, &settings, budget)
}

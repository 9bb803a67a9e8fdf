//! Planners by name, as scenario files and the command line select them.

use super::{
    AStar, Auto, Bfs, BfsTree, Budget, GivenGuide, Greedy, GreedyRecover, HindDistance, Hybrid,
    Iddfs, Planner, SubgoalStance, TableCache, WAStar,
};
use crate::Cell;
use crate::ObjectiveName;
use crate::Stance;
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// Names of the built-in planners.
pub const PLANNER_NAMES: &[&str] = &[
    "auto",
    "greedy",
    "greedy-recover",
    "bfs-tree",
    "bfs",
    "iddfs",
    "astar",
    "wastar",
    "hybrid",
];

/// The planners that minimise execution time when the objective is `time`: A* and
/// weighted A* on time costs, hybrid's segment searches, and `auto` (a first plan, then A* on
/// time costs). The others refuse it: the
/// breadth-first and depth-first searches order nodes by their number of actions, and the
/// greedy gaits minimise nothing.
pub const TIME_PLANNERS: &[&str] = &["auto", "astar", "wastar", "hybrid"];

/// The planners that maximise the success probability when the objective is `risk`: A*
/// and weighted A* on risk costs (`exact/risk.rs`), and `auto` (a first plan, then
/// A* on risk costs).
pub const RISK_PLANNERS: &[&str] = &["auto", "astar", "wastar"];

/// A planner choice and its parameters, as written in a scenario's `planner:` field.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PlannerSettings {
    /// Planner name (see [`PLANNER_NAMES`]); `auto` when a scenario names none.
    pub name: String,
    /// Cells by which obstacles and the border grow for the body path (paper: 2).
    pub inflate: u32,
    /// Search limits.
    pub budget: Budget,
    /// Which feet intermediate subgoals fix: `default` (the paper), `body_only` or
    /// `tailored` (see [`SubgoalStance`]). Unset: `greedy` (and `wastar`'s greedy seed)
    /// uses `default`, `greedy-recover` `tailored`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stance: Option<SubgoalStance>,
    /// Heuristic weight of `wastar` (default 1.5; at least 1).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub weight: Option<f64>,
    /// Deepest plan `bfs-tree` (default 10), `iddfs` and `astar` (default: no limit) look
    /// for.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_depth: Option<u32>,
    /// How `greedy`, `greedy-recover` and `wastar`'s greedy seed measure the hind-foot rule:
    /// `cells` (default) or `centre_to_corner` (the paper's reference code; see
    /// [`HindDistance`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub hind_distance: Option<HindDistance>,
    /// The body path `greedy`, `greedy-recover`, `hybrid` and `wastar`'s greedy seed follow,
    /// instead of planning one: points from the start body to the goal body, joined by
    /// Bresenham lines.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub body_path: Option<Vec<Cell>>,
    /// Their subgoals, instead of the line-of-sight ones: `(body: (x, y))` or, for a whole
    /// configuration, `(body: (x, y), feet: [...])`; the goal is appended unless the list
    /// ends on its body cell.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub subgoals: Option<Vec<Stance>>,
    /// What the planner minimises: `actions` (default) or `time`, the plan's execution
    /// time under the scenario's motion model (only the [`TIME_PLANNERS`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub objective: Option<ObjectiveName>,
    /// Plans less likely to succeed than this are refused (from 0 to 1; see
    /// [`MinSuccess`](super::MinSuccess)).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub min_success: Option<f64>,
}

impl Default for PlannerSettings {
    fn default() -> Self {
        Self {
            name: "auto".into(),
            inflate: 2,
            budget: Budget::default(),
            stance: None,
            weight: None,
            max_depth: None,
            hind_distance: None,
            body_path: None,
            subgoals: None,
            objective: None,
            min_success: None,
        }
    }
}

impl PlannerSettings {
    /// `Err` with a one-line reason when a parameter is out of range (`weight` below 1 or
    /// not finite, `max_depth` 0).
    pub fn validate(&self) -> Result<(), String> {
        if let Some(w) = self.weight {
            if !w.is_finite() || !(1.0..=1000.0).contains(&w) {
                return Err(format!(
                    "`planner.weight` is {w}; it must be a number from 1 to 1000"
                ));
            }
        }
        if self.max_depth == Some(0) {
            return Err("`planner.max_depth` must be at least 1".into());
        }
        if let Some(p) = self.min_success {
            if !(0.0..=1.0).contains(&p) {
                return Err(format!(
                    "`planner.min_success` (--min-success) is {p}; it must be a probability from 0 to 1"
                ));
            }
        }
        let (planners, what) = match self.objective {
            Some(ObjectiveName::Time) => (TIME_PLANNERS, "minimise execution time"),
            Some(ObjectiveName::Risk) => (RISK_PLANNERS, "maximise the success probability"),
            _ => return Ok(()),
        };
        let objective = self.objective.unwrap_or_default();
        if !planners.contains(&self.name.as_str()) {
            return Err(format!(
                "`planner.objective` is {objective}, but planner `{}` cannot {what} (the planners that can: {})",
                self.name,
                planners.join(", ")
            ));
        }
        if self.max_depth.is_some() {
            return Err(format!(
                "`planner.max_depth` bounds actions and cannot be combined with `planner.objective` {objective}"
            ));
        }
        Ok(())
    }
}

/// A planner name that is not built in.
#[derive(Clone, Debug, Error, PartialEq, Eq)]
#[error("unknown planner `{name}` (known: {})", PLANNER_NAMES.join(", "))]
pub struct UnknownPlanner {
    /// The name asked for.
    pub name: String,
}

impl PlannerSettings {
    /// The body path or subgoals the settings give.
    pub fn given_guide(&self) -> GivenGuide {
        GivenGuide {
            body_path: self.body_path.clone(),
            subgoals: self.subgoals.clone(),
        }
    }
}

/// The `greedy` planner the settings configure (also `wastar`'s seed).
fn greedy(settings: &PlannerSettings) -> Greedy {
    Greedy {
        inflate: settings.inflate,
        stance: settings.stance.unwrap_or(SubgoalStance::Default),
        hind: settings.hind_distance.unwrap_or_default(),
        guide: settings.given_guide(),
    }
}

/// The planner the settings name, configured by them, with a pattern-table cache of its
/// own (see [`planner_with_tables`] to share one).
pub fn planner_by_name(
    settings: &PlannerSettings,
) -> Result<Box<dyn Planner + Send + Sync>, UnknownPlanner> {
    planner_with_tables(settings, &TableCache::new())
}

/// The planner the settings name, configured by them; the planners that use pattern tables
/// (`astar`, `wastar`, `hybrid`) take their shapes from `tables`, so planners made with one
/// cache build the shapes of a reach once between them (a benchmark suite, a long-lived
/// service).
pub fn planner_with_tables(
    settings: &PlannerSettings,
    tables: &TableCache,
) -> Result<Box<dyn Planner + Send + Sync>, UnknownPlanner> {
    let planner = named(settings, tables)?;
    Ok(match settings.min_success {
        Some(_) => Box::new(super::MinSuccess {
            inner: planner,
            tables: tables.clone(),
        }),
        None => planner,
    })
}

/// The planner of [`planner_with_tables`] without the `--min-success` check.
fn named(
    settings: &PlannerSettings,
    tables: &TableCache,
) -> Result<Box<dyn Planner + Send + Sync>, UnknownPlanner> {
    match settings.name.as_str() {
        "auto" => Ok(Box::new(Auto {
            inflate: settings.inflate,
            tables: tables.clone(),
            ..Auto::default()
        })),
        "greedy" => Ok(Box::new(greedy(settings))),
        "greedy-recover" => Ok(Box::new(GreedyRecover {
            inflate: settings.inflate,
            stance: settings.stance.unwrap_or(GreedyRecover::default().stance),
            hind: settings.hind_distance.unwrap_or_default(),
            guide: settings.given_guide(),
            ..GreedyRecover::default()
        })),
        "bfs-tree" => Ok(Box::new(BfsTree {
            max_depth: settings.max_depth.unwrap_or(BfsTree::default().max_depth),
        })),
        "bfs" => Ok(Box::new(Bfs)),
        "iddfs" => Ok(Box::new(Iddfs {
            max_depth: settings.max_depth,
        })),
        "astar" => Ok(Box::new(AStar {
            max_depth: settings.max_depth,
            tables: tables.clone(),
            ..AStar::default()
        })),
        // Seeded by the greedy planner the same settings make.
        "wastar" => Ok(Box::new(WAStar {
            weight: settings.weight.unwrap_or(WAStar::default().weight),
            seed: greedy(settings),
            tables: tables.clone(),
            ..WAStar::default()
        })),
        "hybrid" => Ok(Box::new(Hybrid {
            inflate: settings.inflate,
            guide: settings.given_guide(),
            tables: tables.clone(),
            ..Hybrid::default()
        })),
        other => Err(UnknownPlanner {
            name: other.to_string(),
        }),
    }
}

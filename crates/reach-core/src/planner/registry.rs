//! Planners by name, as scenario files and the command line select them.

use super::{Budget, Greedy, Planner};
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// Names of the built-in planners.
pub const PLANNER_NAMES: &[&str] = &["greedy"];

/// A planner choice and its parameters, as written in a scenario's `planner:` field.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PlannerSettings {
    /// Planner name (see [`PLANNER_NAMES`]).
    pub name: String,
    /// Cells by which obstacles and the border grow for the body path (paper: 2).
    pub inflate: u32,
    /// Search limits.
    pub budget: Budget,
}

impl Default for PlannerSettings {
    fn default() -> Self {
        Self {
            name: "greedy".into(),
            inflate: 2,
            budget: Budget::default(),
        }
    }
}

/// A planner name that is not built in.
#[derive(Clone, Debug, Error, PartialEq, Eq)]
#[error("unknown planner `{name}` (known: {})", PLANNER_NAMES.join(", "))]
pub struct UnknownPlanner {
    /// The name asked for.
    pub name: String,
}

/// The planner the settings name, configured by them.
pub fn planner_by_name(
    settings: &PlannerSettings,
) -> Result<Box<dyn Planner + Send + Sync>, UnknownPlanner> {
    match settings.name.as_str() {
        "greedy" => Ok(Box::new(Greedy {
            inflate: settings.inflate,
        })),
        other => Err(UnknownPlanner {
            name: other.to_string(),
        }),
    }
}

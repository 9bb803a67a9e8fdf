//! Planners by name, as scenario files and the command line select them.

use super::{Budget, Greedy, Planner, SubgoalStance};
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
    /// Which feet intermediate subgoals fix: `default` (the paper), `body_only` or
    /// `tailored` (see [`SubgoalStance`]).
    #[serde(skip_serializing_if = "SubgoalStance::is_default")]
    pub stance: SubgoalStance,
}

impl Default for PlannerSettings {
    fn default() -> Self {
        Self {
            name: "greedy".into(),
            inflate: 2,
            budget: Budget::default(),
            stance: SubgoalStance::Default,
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
            stance: settings.stance,
        })),
        other => Err(UnknownPlanner {
            name: other.to_string(),
        }),
    }
}

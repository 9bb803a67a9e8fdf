//! Scenario files (RON): world, robot, start and goal, rules, planner and render options.
//!
//! ```ron
//! Scenario(
//!     name: "empty10",
//!     world: (width: 10, height: 10, obstacles: []),
//!     robot: (max_reach: 5.0),   // and, optionally, the physical model: docs/motion.md
//!     start: (body: (1, 1)),
//!     goal: (body: (8, 8)),
//!     constraints: paper,
//!     planner: (name: "greedy", inflate: 2),
//! )
//! ```
//!
//! `start` and `goal` give a body cell and, optionally, `feet: [(x, y), ...]`; without feet
//! the default stance around the body is used. `planner.subgoals` lists stances the same
//! way and `planner.body_path` cells (see [`PlannerSettings`]); both are checked here. Unknown
//! fields are errors, so a typo never silently falls back to a default.

pub mod files;
pub mod limits;
pub mod output_set;
mod render;
pub(crate) mod validate;

pub use render::RenderSettings;
pub use validate::robot as validate_robot;

use crate::motion::{Limits, MotionModelError};
use crate::planner::{planner_by_name, PlannerSettings, Problem};
use crate::{Env, Objective, ObjectiveName, Profile, ProfileName, Robot, Stance, Violation, World};
use limits::{MAX_FILE_BYTES, MAX_INFLATE};
use serde::{Deserialize, Serialize};
use std::path::Path;
use thiserror::Error;

/// A planning scenario as read from a `.ron` file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Name, used for output file names.
    pub name: String,
    /// The grid world.
    pub world: World,
    /// The robot.
    pub robot: Robot,
    /// Where the robot starts.
    pub start: Stance,
    /// Where it must end.
    pub goal: Stance,
    /// The constraint profile.
    #[serde(default)]
    pub constraints: ProfileName,
    /// The planner and its parameters.
    #[serde(default)]
    pub planner: PlannerSettings,
    /// How plans are drawn.
    #[serde(default)]
    pub render: RenderSettings,
}

/// Why a scenario (or the world of a plan file) was refused.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum ScenarioError {
    /// The file could not be read.
    #[error("{path}: cannot read: {cause}")]
    Io {
        /// The file.
        path: String,
        /// The cause (part of the message, not a chained source).
        cause: std::io::Error,
    },
    /// The file is not valid RON for a scenario.
    #[error("{path}:{line}:{col}: {message}")]
    Syntax {
        /// The file.
        path: String,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        col: usize,
        /// What the parser said.
        message: String,
    },
    /// A value is out of range or inconsistent.
    #[error("{path}: {message}")]
    Invalid {
        /// The file.
        path: String,
        /// What is wrong.
        message: String,
    },
    /// The start configuration breaks a rule of the scenario's profile.
    #[error("{path}: the start configuration is illegal: {violation}")]
    IllegalStart {
        /// The file.
        path: String,
        /// The first broken rule.
        violation: Violation,
    },
    /// The goal configuration breaks a rule of the scenario's profile.
    #[error("{path}: the goal configuration is illegal: {violation}")]
    IllegalGoal {
        /// The file.
        path: String,
        /// The first broken rule.
        violation: Violation,
    },
}

/// The RON options every file of this crate is read with: `Some` may be left out.
pub(crate) fn ron_options() -> ron::Options {
    ron::Options::default().with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME)
}

impl Scenario {
    /// Reads, parses and validates a scenario file.
    pub fn load(path: &Path) -> Result<Self, ScenarioError> {
        let shown = path.display().to_string();
        let bytes =
            files::read_capped(path, MAX_FILE_BYTES).map_err(|cause| ScenarioError::Io {
                path: shown.clone(),
                cause,
            })?;
        let text = String::from_utf8(bytes).map_err(|e| ScenarioError::Invalid {
            path: shown.clone(),
            message: format!("not UTF-8 text (byte {})", e.utf8_error().valid_up_to()),
        })?;
        Self::from_ron(&text, &shown)
    }

    /// Parses and validates scenario text; `origin` names it in errors.
    pub fn from_ron(text: &str, origin: &str) -> Result<Self, ScenarioError> {
        let scenario: Scenario =
            ron_options()
                .from_str(text)
                .map_err(|e| ScenarioError::Syntax {
                    path: origin.to_string(),
                    line: e.position.line,
                    col: e.position.col,
                    message: e.code.to_string(),
                })?;
        scenario.validate(origin)?;
        Ok(scenario)
    }

    /// Checks every value against its range and the start and goal against the rules.
    pub fn validate(&self, origin: &str) -> Result<(), ScenarioError> {
        let invalid = |message: String| ScenarioError::Invalid {
            path: origin.to_string(),
            message,
        };
        validate::world(&self.world).map_err(invalid)?;
        validate::robot(&self.robot).map_err(invalid)?;
        if self.name.trim().is_empty() {
            return Err(invalid("`name` is empty".into()));
        }
        if self.name.contains(['/', '\\']) || self.name.starts_with('.') {
            return Err(invalid(format!(
                "`name` {:?} must not contain a path separator or start with a dot",
                self.name
            )));
        }
        if self.planner.inflate > MAX_INFLATE {
            return Err(invalid(format!(
                "`planner.inflate` {} is more than {MAX_INFLATE}",
                self.planner.inflate
            )));
        }
        validate::budget(&self.planner).map_err(invalid)?;
        self.planner.validate().map_err(invalid)?;
        validate::render(&self.render).map_err(invalid)?;
        planner_by_name(&self.planner).map_err(|e| invalid(e.to_string()))?;
        let env = Env::new(self.world.clone(), self.robot);
        let profile = Profile::new(self.constraints);
        profile
            .check(&env, &self.start.config())
            .map_err(|violation| ScenarioError::IllegalStart {
                path: origin.to_string(),
                violation,
            })?;
        profile
            .check(&env, &self.goal.config())
            .map_err(|violation| ScenarioError::IllegalGoal {
                path: origin.to_string(),
                violation,
            })?;
        validate::station_stances(&env, &profile).map_err(invalid)?;
        validate::guide(self, &env, &profile).map_err(invalid)
    }

    /// The physical limits of the scenario's robot (`robot:` fields with their defaults
    /// filled in): what its plans' trajectories obey. Always `Ok` for a scenario that was
    /// read or validated.
    pub fn motion_limits(&self) -> Result<Limits, MotionModelError> {
        self.robot.motion_limits()
    }

    /// The planning problem this scenario describes, with its objective
    /// ([`Scenario::objective`]).
    pub fn problem(&self) -> Problem {
        Problem::new(
            Env::new(self.world.clone(), self.robot),
            Profile::new(self.constraints),
            self.start.config(),
            self.goal.config(),
        )
        .with_objective(self.objective())
    }

    /// The objective `planner.objective` names: actions, or execution time under
    /// [`Scenario::motion_limits`].
    pub fn objective(&self) -> Objective {
        match self.planner.objective.unwrap_or_default() {
            ObjectiveName::Actions => Objective::Actions,
            // Reading a scenario refuses a physical model without limits, so only a
            // hand-built, unvalidated scenario falls back to the default model here.
            ObjectiveName::Time => Objective::Time(
                self.motion_limits()
                    .unwrap_or_else(|_| Limits::defaults(&self.robot)),
            ),
        }
    }
}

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
//!
//! The world may instead come from a ROS map_server occupancy grid,
//! `world: (map: "lab.yaml", cell_m: 1.0, unknown: obstacle, anchor_image: "holds.pgm")`
//! ([`MapSource`], `docs/maps.md`): the scenario then holds the world the map describes,
//! so plan files carry its obstacles, never the map's path.

pub mod files;
pub mod limits;
mod map;
pub mod output_set;
mod overrides;
mod render;
pub(crate) mod validate;

pub use map::{MapSource, UnknownCells, DEFAULT_CELL_M};
pub use overrides::{OverrideError, PlannerOverrides};
pub use render::RenderSettings;
pub use validate::robot as validate_robot;

use crate::model::{GraspModel, Station};
use crate::motion::{Limits, MotionModelError};
use crate::planner::{planner_by_name, PlannerSettings, Problem};
use crate::{
    Cell, Env, Objective, ObjectiveName, Profile, ProfileName, Rect, Robot, Stance, Violation,
    World,
};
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

/// A scenario as its file writes it: the world as rectangles or as a map to read.
#[derive(Deserialize)]
#[serde(deny_unknown_fields, rename = "Scenario")]
struct ScenarioFile {
    name: String,
    world: WorldFile,
    robot: Robot,
    start: Stance,
    goal: Stance,
    #[serde(default)]
    constraints: ProfileName,
    #[serde(default)]
    planner: PlannerSettings,
    #[serde(default)]
    render: RenderSettings,
}

/// A scenario's `world:`, either written out (`width`, `height`, `obstacles`, `anchors`)
/// or read from a map (`map`, `cell_m`, `unknown`, `anchor_image`).
#[derive(Deserialize)]
#[serde(deny_unknown_fields, rename = "World")]
struct WorldFile {
    #[serde(default)]
    width: Option<i32>,
    #[serde(default)]
    height: Option<i32>,
    #[serde(default)]
    obstacles: Option<Vec<Rect>>,
    #[serde(default)]
    anchors: Option<Vec<Cell>>,
    #[serde(default)]
    map: Option<String>,
    #[serde(default)]
    cell_m: Option<f64>,
    #[serde(default)]
    unknown: Option<UnknownCells>,
    #[serde(default)]
    anchor_image: Option<String>,
    #[serde(default)]
    stations: Vec<Station>,
    #[serde(default)]
    grasp: Option<GraspModel>,
}

impl WorldFile {
    /// The world, reading its map (paths relative to `base`) if it names one.
    fn resolve(self, base: &Path) -> Result<World, String> {
        let Some(map) = self.map else {
            if let Some(k) = [
                ("cell_m", self.cell_m.is_some()),
                ("unknown", self.unknown.is_some()),
                ("anchor_image", self.anchor_image.is_some()),
            ]
            .iter()
            .find_map(|(k, set)| set.then_some(k))
            {
                return Err(format!(
                    "`world.{k}` is for a world read from a map; this world names no `map`"
                ));
            }
            let (Some(width), Some(height)) = (self.width, self.height) else {
                return Err("`world` needs `width` and `height` (or a `map` to read)".into());
            };
            return Ok(World {
                width,
                height,
                obstacles: self.obstacles.unwrap_or_default(),
                anchors: self.anchors,
                stations: self.stations,
                grasp: self.grasp,
            });
        };
        if let Some(k) = [
            ("width", self.width.is_some()),
            ("height", self.height.is_some()),
            ("obstacles", self.obstacles.is_some()),
            ("anchors", self.anchors.is_some()),
        ]
        .iter()
        .find_map(|(k, set)| set.then_some(k))
        {
            return Err(format!(
                "`world.{k}` and `world.map` together: a map gives the world's size, obstacles and anchors (`anchor_image`)"
            ));
        }
        let world = MapSource {
            map,
            cell_m: self.cell_m,
            unknown: self.unknown.unwrap_or_default(),
            anchor_image: self.anchor_image,
        }
        .world(base)?;
        // The grasp model's strengths are a property of the rock, not of the map's image.
        Ok(World {
            stations: self.stations,
            grasp: self.grasp,
            ..world
        })
    }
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
        let base = path.parent().unwrap_or(Path::new(""));
        Self::from_ron_in(&text, &shown, base)
    }

    /// Parses and validates scenario text; `origin` names it in errors. A map the world
    /// names is read relative to the current folder ([`Self::from_ron_in`]).
    pub fn from_ron(text: &str, origin: &str) -> Result<Self, ScenarioError> {
        Self::from_ron_in(text, origin, Path::new(""))
    }

    /// Parses and validates scenario text whose relative paths (a `world.map`, its
    /// `anchor_image`) are relative to the folder `base`; `origin` names it in errors.
    pub fn from_ron_in(text: &str, origin: &str, base: &Path) -> Result<Self, ScenarioError> {
        let file: ScenarioFile =
            ron_options()
                .from_str(text)
                .map_err(|e| ScenarioError::Syntax {
                    path: origin.to_string(),
                    line: e.position.line,
                    col: e.position.col,
                    message: e.code.to_string(),
                })?;
        let world = file
            .world
            .resolve(base)
            .map_err(|message| ScenarioError::Invalid {
                path: origin.to_string(),
                message,
            })?;
        let scenario = Scenario {
            name: file.name,
            world,
            robot: file.robot,
            start: file.start,
            goal: file.goal,
            constraints: file.constraints,
            planner: file.planner,
            render: file.render,
        };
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
        .with_min_success(self.planner.min_success)
    }

    /// The motion limits, or (only for a hand-built, unvalidated scenario) the defaults.
    fn limits_or_defaults(&self) -> Limits {
        self.motion_limits()
            .unwrap_or_else(|_| Limits::defaults(&self.robot))
    }

    /// The objective `planner.objective` names: actions, or execution time or risk under
    /// [`Scenario::motion_limits`].
    pub fn objective(&self) -> Objective {
        match self.planner.objective.unwrap_or_default() {
            ObjectiveName::Actions => Objective::Actions,
            ObjectiveName::Time => Objective::Time(self.limits_or_defaults()),
            ObjectiveName::Risk => Objective::Risk(self.limits_or_defaults()),
        }
    }
}

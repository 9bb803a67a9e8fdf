//! Scenario files (RON): world, robot, start and goal, rules, planner and render options.
//!
//! ```ron
//! Scenario(
//!     name: "empty10",
//!     world: (width: 10, height: 10, obstacles: []),
//!     robot: (max_reach: 5.0),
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

use crate::limits::*;
use crate::planner::{planner_by_name, PlannerSettings, Problem};
use crate::{Cell, Env, Profile, ProfileName, RenderSettings, Robot, Stance, Violation, World};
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
        let bytes = crate::fsutil::read_capped(path, MAX_FILE_BYTES).map_err(|cause| {
            ScenarioError::Io {
                path: shown.clone(),
                cause,
            }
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
        validate_world(&self.world).map_err(invalid)?;
        validate_robot(&self.robot).map_err(invalid)?;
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
        validate_budget(&self.planner).map_err(invalid)?;
        self.planner.validate().map_err(invalid)?;
        validate_render(&self.render).map_err(invalid)?;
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
        validate_guide(self, &env, &profile).map_err(invalid)
    }

    /// The planning problem this scenario describes.
    pub fn problem(&self) -> Problem {
        Problem::new(
            Env::new(self.world.clone(), self.robot),
            Profile::new(self.constraints),
            self.start.config(),
            self.goal.config(),
        )
    }
}

/// Checks a world's sizes, obstacles and anchors against their ranges and caps.
pub fn validate_world(w: &World) -> Result<(), String> {
    for (what, v) in [("width", w.width), ("height", w.height)] {
        if !(1..=MAX_GRID_SIDE).contains(&v) {
            return Err(format!(
                "`world.{what}` is {v}; it must be between 1 and {MAX_GRID_SIDE}"
            ));
        }
    }
    if w.obstacles.len() > MAX_OBSTACLES {
        return Err(format!(
            "{} obstacles; at most {MAX_OBSTACLES} are allowed",
            w.obstacles.len()
        ));
    }
    for (i, o) in w.obstacles.iter().enumerate() {
        if o.min.x >= o.max.x || o.min.y >= o.max.y {
            return Err(format!(
                "obstacle #{i} {}..{} is empty: `min` must be below and left of `max`",
                o.min, o.max
            ));
        }
        if o.min.x < 0 || o.min.y < 0 || o.max.x > w.width || o.max.y > w.height {
            return Err(format!(
                "obstacle #{i} {}..{} lies outside the {}x{} grid",
                o.min, o.max, w.width, w.height
            ));
        }
    }
    if let Some(anchors) = &w.anchors {
        if anchors.len() > MAX_ANCHORS {
            return Err(format!(
                "{} anchors; at most {MAX_ANCHORS} are allowed",
                anchors.len()
            ));
        }
        if let Some(a) = anchors.iter().find(|a| !w.contains(**a)) {
            return Err(format!(
                "anchor {a} lies outside the {}x{} grid",
                w.width, w.height
            ));
        }
    }
    Ok(())
}

/// Checks the robot's parameters.
pub fn validate_robot(r: &Robot) -> Result<(), String> {
    if !r.max_reach.is_finite() || r.max_reach <= 0.0 || r.max_reach > MAX_REACH {
        return Err(format!(
            "`robot.max_reach` is {}; it must be above 0 and at most {MAX_REACH}",
            r.max_reach
        ));
    }
    Ok(())
}

/// Checks render options against the image caps.
pub fn validate_render(r: &crate::RenderSettings) -> Result<(), String> {
    for (what, v) in [("width", r.width), ("height", r.height)] {
        if !(MIN_IMAGE_SIDE..=MAX_IMAGE_SIDE).contains(&v) {
            return Err(format!(
                "`render.{what}` is {v} pixels; it must be between {MIN_IMAGE_SIDE} and {MAX_IMAGE_SIDE}"
            ));
        }
    }
    Ok(())
}

/// Where a given body cell may not be: off the grid or on an obstacle.
fn cell_error(env: &Env, c: Cell) -> Option<String> {
    if !env.inside(c) {
        let w = &env.world();
        return Some(format!("lies outside the {}x{} grid", w.width, w.height));
    }
    env.blocking_obstacle(c)
        .map(|o| format!("lies on obstacle #{o}"))
}

/// Checks `planner.body_path` and `planner.subgoals` against the world, the start, the
/// goal and the rules.
fn validate_guide(sc: &Scenario, env: &Env, profile: &Profile) -> Result<(), String> {
    let (start, goal) = (sc.start.body, sc.goal.config());
    if let Some(path) = &sc.planner.body_path {
        if path.len() > MAX_GUIDE_POINTS {
            return Err(format!(
                "`planner.body_path` has {} points; at most {MAX_GUIDE_POINTS} are allowed",
                path.len()
            ));
        }
        let (Some(&first), Some(&last)) = (path.first(), path.last()) else {
            return Err(
                "`planner.body_path` is empty; it runs from the start body to the goal body".into(),
            );
        };
        for (i, &c) in path.iter().enumerate() {
            if let Some(why) = cell_error(env, c) {
                return Err(format!("`planner.body_path` point #{i} {c} {why}"));
            }
        }
        if first != start {
            return Err(format!(
                "`planner.body_path` starts at {first}, not at the start body {start}"
            ));
        }
        if last != goal.body {
            return Err(format!(
                "`planner.body_path` ends at {last}, not at the goal body {}",
                goal.body
            ));
        }
        let cells: u64 = path
            .windows(2)
            .map(|w| w[0].linf(w[1]).unsigned_abs())
            .sum();
        if cells > MAX_GUIDE_CELLS {
            return Err(format!(
                "`planner.body_path` joins its points with {cells} cells; at most {MAX_GUIDE_CELLS} are allowed"
            ));
        }
    }
    if let Some(list) = &sc.planner.subgoals {
        if list.len() > MAX_GUIDE_POINTS {
            return Err(format!(
                "`planner.subgoals` has {} entries; at most {MAX_GUIDE_POINTS} are allowed",
                list.len()
            ));
        }
        for (i, s) in list.iter().enumerate() {
            if let Some(why) = cell_error(env, s.body) {
                return Err(format!("`planner.subgoals[{i}]` body {} {why}", s.body));
            }
            if s.feet.is_some() {
                if let Err(v) = profile.check(env, &s.config()) {
                    return Err(format!(
                        "`planner.subgoals[{i}]` is an illegal configuration: {v}"
                    ));
                }
            }
        }
        if let Some(s) = list.last() {
            if s.body == goal.body && s.feet.is_some() && s.config() != goal {
                return Err(format!(
                    "`planner.subgoals[{}]` stands on the goal body {} with other feet than the goal's; the goal ends the subgoals",
                    list.len() - 1,
                    goal.body
                ));
            }
        }
        if sc.planner.body_path.is_none() {
            // The body path drawn is then the polyline through the subgoals.
            let cells: u64 = std::iter::once(start)
                .chain(list.iter().map(|s| s.body))
                .chain(std::iter::once(goal.body))
                .collect::<Vec<_>>()
                .windows(2)
                .map(|w| w[0].linf(w[1]).unsigned_abs())
                .sum();
            if cells > MAX_GUIDE_CELLS {
                return Err(format!(
                    "`planner.subgoals` are {cells} cells apart in all; at most {MAX_GUIDE_CELLS} are allowed"
                ));
            }
        }
    }
    Ok(())
}

fn validate_budget(p: &PlannerSettings) -> Result<(), String> {
    if let Some(s) = p.budget.max_seconds {
        if !s.is_finite() || s <= 0.0 {
            return Err(format!(
                "`planner.budget.max_seconds` is {s}; it must be a positive number"
            ));
        }
    }
    if p.budget.max_expansions == Some(0) {
        return Err("`planner.budget.max_expansions` must be at least 1".into());
    }
    if p.budget.max_memory_mb == Some(0) {
        return Err("`planner.budget.max_memory_mb` must be at least 1".into());
    }
    Ok(())
}

//! Plan files: the stable `reachbot-plan/1` interchange format, as JSON or RON.
//!
//! Readers ignore keys they do not know, at every level (the file, its world, obstacles,
//! robot, configurations, steps, statistics and render options), so other tools may add keys;
//! none of the documented keys may change meaning within `reachbot-plan/1`. A step needs
//! only its `limb` and `to`: a missing `state` is the configuration that the step leads to
//! from the one before, so a hand-written or foreign plan can be checked and drawn. A step
//! may carry its timing, `start` and `duration` (s, optional keys written by
//! `reach plan --timed`: [`PlanFile::set_timing`]); they describe the plan's trajectory
//! under the robot's physical model and are not needed to check or draw it. Scenario
//! files stay strict (`crate::scenario`): they are written by hand, and a typo there must
//! not silently fall back to a default.

mod check;
mod lenient;
mod timing;

pub use check::{check_plan, CheckReport, PlanViolation};
pub use timing::PlanTimingError;

use crate::guide::{BodyRoute, SubgoalKind};
pub use crate::planner::plan_micros;
use crate::planner::{Outcome, Problem, Stats, Step};
use crate::scenario::files::{read_capped, write_atomic};
use crate::scenario::limits::{MAX_FILE_BYTES, MAX_PLAN_STEPS};
use crate::scenario::{ron_options, Scenario};
use crate::{Cell, Config, Objective, ObjectiveName, ProfileName, RenderSettings, Robot, World};

use serde::{Deserialize, Serialize};
use std::path::Path;
use thiserror::Error;

/// The format tag of this version of the plan file.
pub const PLAN_FORMAT: &str = "reachbot-plan/1";

/// A plan with everything needed to check or draw it without the scenario.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(from = "lenient::PlanFileIn")]
pub struct PlanFile {
    /// Always [`PLAN_FORMAT`].
    pub format: String,
    /// Name of the scenario it was planned for.
    pub scenario: String,
    /// The world.
    pub world: World,
    /// The robot.
    pub robot: Robot,
    /// The constraint profile every configuration obeys.
    pub constraints: ProfileName,
    /// The planner that made it.
    pub planner: String,
    /// Start configuration.
    pub start: Config,
    /// Goal configuration.
    pub goal: Config,
    /// The body path the planner followed (may be empty).
    #[serde(default)]
    pub body_path: Vec<Cell>,
    /// How the body path was found (`given`, `inflate N`, `cells`, `hops`): an added key.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub body_route: Option<BodyRoute>,
    /// Subgoal configurations, the goal last (may be empty).
    #[serde(default)]
    pub subgoals: Vec<Config>,
    /// What reaching each subgoal means (`body` or `configuration`), one per subgoal: an
    /// added key. Left out, the last subgoal is a configuration and the others body cells.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub subgoal_kinds: Vec<SubgoalKind>,
    /// The actions in order.
    pub steps: Vec<Step>,
    /// Whether the last configuration is the goal.
    pub reached_goal: bool,
    /// The planner's status code (`optimal`, `feasible`, `stuck`, ...; see
    /// [`Status::code`](crate::planner::Status::code)): an added key. An old file's
    /// `solved` reads as `feasible`.
    #[serde(default)]
    pub status: String,
    /// The largest lower bound on the fewest actions of any plan that the planner proved
    /// (`auto`; equal to the plan's length when it is optimal): an added key, left out when
    /// none is known.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lower_bound: Option<u32>,
    /// The planner's status in words: an added key.
    #[serde(default)]
    pub message: String,
    /// Planner statistics.
    #[serde(default)]
    pub stats: Stats,
    /// How to draw the plan (the scenario's render options): an added key.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub render: Option<RenderSettings>,
    /// What the planner minimised, when not the number of actions (`time`): an added key.
    /// With `time`, `optimal` means the least execution time under the motion model.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub objective: Option<ObjectiveName>,
    /// With the objective `time`: the plan's execution time (s), the sum of its actions'
    /// durations each rounded up to the microsecond, as the planner minimised it: an added
    /// key.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cost_s: Option<f64>,
    /// With the objective `time`: the largest lower bound on the execution time (s) of any
    /// plan that the planner proved (`auto`; whole microseconds as the time searches cost
    /// actions; equal to `cost_s` when the plan is time-optimal): an added key. Under
    /// `time`, `lower_bound` (which counts actions) is left out.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lower_bound_s: Option<f64>,
    /// The probability that every grasp holds through the whole plan
    /// ([`Trajectory::success`](crate::motion::Trajectory::success), rounded to 1e-12),
    /// recorded when the plan carries a load or declared grasp strengths: an added key.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub success: Option<f64>,
}

/// Why a plan file could not be read or written.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum PlanFileError {
    /// The file could not be read or written.
    #[error("{path}: {cause}")]
    Io {
        /// The file.
        path: String,
        /// The cause (part of the message, not a chained source).
        cause: std::io::Error,
    },
    /// The extension is neither `.json` nor `.ron`.
    #[error("{path}: plan files end in .json or .ron")]
    Extension {
        /// The file.
        path: String,
    },
    /// The contents are not a plan.
    #[error("{path}:{line}:{col}: {message}")]
    Parse {
        /// The file.
        path: String,
        /// 1-based line (0 when unknown).
        line: usize,
        /// 1-based column (0 when unknown).
        col: usize,
        /// What the parser said.
        message: String,
    },
    /// The plan is well-formed but out of range.
    #[error("{path}: {message}")]
    Invalid {
        /// The file.
        path: String,
        /// What is wrong.
        message: String,
    },
}

/// Encoding by file extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PlanEncoding {
    /// `.json`
    Json,
    /// `.ron`
    Ron,
}

impl PlanEncoding {
    /// The encoding a path's extension names.
    pub fn from_path(path: &Path) -> Option<Self> {
        match crate::scenario::files::extension_of(path).as_deref() {
            Some("json") => Some(Self::Json),
            Some("ron") => Some(Self::Ron),
            _ => None,
        }
    }
}

impl PlanFile {
    /// The plan file of a solve's outcome: everything needed to check or draw the plan
    /// without a scenario. `name` names it (as a scenario's name does, for output files);
    /// no render options are recorded. `planner` is the planner's name
    /// ([`Planner::name`](crate::planner::Planner::name)).
    pub fn new(name: &str, problem: &Problem, planner: &str, outcome: &Outcome) -> Self {
        let env = &problem.env;
        Self::made(
            name,
            env.world().clone(),
            *env.robot(),
            problem.profile.name(),
            (problem.start, problem.goal),
            planner,
            outcome,
        )
        .with_objective(&problem.objective)
    }

    /// Records a time or risk objective and, for a plan that reaches the goal under time,
    /// its execution time (`objective`, `cost_s`); nothing for actions, so those files stay
    /// as they were.
    pub fn with_objective(mut self, objective: &Objective) -> Self {
        if let Objective::Risk(_) = objective {
            self.objective = Some(objective.name());
        }
        if let Objective::Time(lim) = objective {
            self.objective = Some(objective.name());
            if self.reached_goal {
                self.cost_s = Some(plan_micros(lim, self.start, &self.steps) as f64 / 1e6);
            }
        }
        self
    }

    /// The plan file of a scenario's outcome, with the scenario's render options.
    pub fn from_outcome(scenario: &Scenario, planner: &str, outcome: &Outcome) -> Self {
        let mut plan = Self::made(
            &scenario.name,
            scenario.world.clone(),
            scenario.robot,
            scenario.constraints,
            (scenario.start.config(), scenario.goal.config()),
            planner,
            outcome,
        );
        plan.render = Some(scenario.render.clone());
        plan.with_objective(&scenario.objective())
    }

    fn made(
        name: &str,
        world: World,
        robot: Robot,
        constraints: ProfileName,
        (start, goal): (Config, Config),
        planner: &str,
        outcome: &Outcome,
    ) -> Self {
        let last = outcome.steps.last().map_or(start, |s| s.state);
        Self {
            format: PLAN_FORMAT.to_string(),
            scenario: name.to_string(),
            world,
            robot,
            constraints,
            planner: planner.to_string(),
            start,
            goal,
            body_path: outcome.body_path.clone(),
            body_route: outcome.body_route,
            subgoals: outcome.subgoals.clone(),
            subgoal_kinds: outcome.subgoal_kinds.clone(),
            steps: outcome.steps.clone(),
            reached_goal: last == goal,
            status: outcome.status.code().to_string(),
            lower_bound: outcome.lower_bound,
            message: outcome.message(),
            stats: outcome.stats.clone(),
            render: None,
            objective: None,
            cost_s: None,
            lower_bound_s: outcome.lower_bound_us.map(|us| us as f64 / 1e6),
            success: None,
        }
    }

    /// What reaching subgoal `k` means: as the file says, else
    /// [`SubgoalKind::unstated`].
    pub fn subgoal_kind(&self, k: usize) -> SubgoalKind {
        self.subgoal_kinds
            .get(k)
            .copied()
            .unwrap_or_else(|| SubgoalKind::unstated(k, self.subgoals.len()))
    }

    /// The configurations of the plan: the start, then one per step.
    pub fn configurations(&self) -> impl Iterator<Item = Config> + '_ {
        std::iter::once(self.start).chain(self.steps.iter().map(|s| s.state))
    }

    /// Serialises in the given encoding (JSON pretty-printed, RON pretty-printed).
    pub fn to_string(&self, enc: PlanEncoding) -> String {
        match enc {
            PlanEncoding::Json => {
                let mut s = serde_json::to_string_pretty(self).expect("plan serialises");
                s.push('\n');
                s
            }
            PlanEncoding::Ron => {
                let cfg = ron::ser::PrettyConfig::new()
                    .struct_names(false)
                    .depth_limit(3);
                let mut s = ron::ser::to_string_pretty(self, cfg).expect("plan serialises");
                s.push('\n');
                s
            }
        }
    }

    /// Parses plan text of the given encoding; `origin` names it in errors.
    pub fn parse(text: &str, enc: PlanEncoding, origin: &str) -> Result<Self, PlanFileError> {
        let parse_err = |line, col, message: String| PlanFileError::Parse {
            path: origin.to_string(),
            line,
            col,
            message,
        };
        let plan: PlanFile = match enc {
            PlanEncoding::Json => serde_json::from_str(text).map_err(|e| {
                // serde_json appends " at line L column C"; the position leads instead.
                let full = e.to_string();
                let suffix = format!(" at line {} column {}", e.line(), e.column());
                let msg = full.strip_suffix(&suffix).unwrap_or(&full).to_string();
                parse_err(e.line(), e.column(), msg)
            })?,
            PlanEncoding::Ron => ron_options()
                .from_str(text)
                .map_err(|e| parse_err(e.position.line, e.position.col, e.code.to_string()))?,
        };
        let invalid = |message: String| PlanFileError::Invalid {
            path: origin.to_string(),
            message,
        };
        if plan.format != PLAN_FORMAT {
            return Err(invalid(format!(
                "format is {:?}; this tool reads {PLAN_FORMAT:?}",
                plan.format
            )));
        }
        if plan.steps.len() > MAX_PLAN_STEPS {
            return Err(invalid(format!(
                "{} steps; at most {MAX_PLAN_STEPS} are allowed",
                plan.steps.len()
            )));
        }
        crate::scenario::validate::world(&plan.world).map_err(invalid)?;
        if let Some(r) = &plan.render {
            crate::scenario::validate::render(r).map_err(invalid)?;
        }
        crate::scenario::validate::robot(&plan.robot).map_err(invalid)?;
        Ok(plan)
    }

    /// Reads a plan file, choosing the encoding by extension.
    pub fn load(path: &Path) -> Result<Self, PlanFileError> {
        let shown = path.display().to_string();
        let enc = PlanEncoding::from_path(path).ok_or_else(|| PlanFileError::Extension {
            path: shown.clone(),
        })?;
        let bytes = read_capped(path, MAX_FILE_BYTES).map_err(|cause| PlanFileError::Io {
            path: shown.clone(),
            cause,
        })?;
        let text = String::from_utf8(bytes).map_err(|e| PlanFileError::Invalid {
            path: shown.clone(),
            message: format!("not UTF-8 text (byte {})", e.utf8_error().valid_up_to()),
        })?;
        Self::parse(&text, enc, &shown)
    }

    /// Writes the plan atomically, choosing the encoding by extension.
    pub fn save(&self, path: &Path) -> Result<(), PlanFileError> {
        let shown = path.display().to_string();
        let enc = PlanEncoding::from_path(path).ok_or_else(|| PlanFileError::Extension {
            path: shown.clone(),
        })?;
        write_atomic(path, self.to_string(enc).as_bytes())
            .map_err(|cause| PlanFileError::Io { path: shown, cause })
    }
}

//! A planning problem: the world and robot, the rules, where to start and where to end,
//! and what a plan's cost is.

use crate::motion::Limits;
use crate::rules::{unholdable, Unholdable};
use crate::{Config, Env, Profile, Violation};
use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;

/// What a plan costs: what the exact planners minimise, and what `optimal` means. Part of
/// the problem, as an optimisation objective is part of an OMPL problem definition.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum Objective {
    /// The number of actions (the paper's measure).
    #[default]
    Actions,
    /// Execution time: each action costs the duration of its time-optimal trajectory
    /// under these motion limits, in whole microseconds rounded up (see
    /// `exact/time.rs`).
    Time(Limits),
    /// Risk: the most likely plan to succeed under these motion limits and the world's
    /// grasp strengths (the largest [`Trajectory::success`](crate::motion::Trajectory::success)),
    /// ties broken by fewer actions; each action costs `-ln` of the probability that the
    /// grasps it loads hold, in whole nano-nats rounded down (see `exact/risk.rs`).
    Risk(Limits),
}

impl Objective {
    /// Its name in scenario files and on the command line.
    pub fn name(&self) -> ObjectiveName {
        match self {
            Objective::Actions => ObjectiveName::Actions,
            Objective::Time(_) => ObjectiveName::Time,
            Objective::Risk(_) => ObjectiveName::Risk,
        }
    }
}

/// An objective's name: `actions`, `time` or `risk`, as a scenario's `planner.objective` and the
/// command line's `--objective` write it.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ObjectiveName {
    /// The number of actions.
    #[default]
    Actions,
    /// Execution time under the scenario's motion model.
    Time,
    /// The probability that every grasp holds, under the motion model and the world's
    /// grasp strengths.
    Risk,
}

impl ObjectiveName {
    /// The name as written.
    pub fn as_str(self) -> &'static str {
        match self {
            ObjectiveName::Actions => "actions",
            ObjectiveName::Time => "time",
            ObjectiveName::Risk => "risk",
        }
    }
}

impl fmt::Display for ObjectiveName {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// An objective name that is not `actions`, `time` or `risk`.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("unknown objective `{0}` (known: actions, time, risk)")]
pub struct UnknownObjective(pub String);

impl FromStr for ObjectiveName {
    type Err = UnknownObjective;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "actions" => Ok(ObjectiveName::Actions),
            "time" => Ok(ObjectiveName::Time),
            "risk" => Ok(ObjectiveName::Risk),
            other => Err(UnknownObjective(other.to_string())),
        }
    }
}

/// A planning problem: the world and robot, the rules, where to start and where to end.
#[derive(Debug)]
pub struct Problem {
    /// World, robot and lookup tables.
    pub env: Env,
    /// The constraint profile every configuration of a plan must obey.
    pub profile: Profile,
    /// The start configuration.
    pub start: Config,
    /// The goal configuration.
    pub goal: Config,
    /// What a plan costs (default: actions).
    pub objective: Objective,
    /// Plans whose success probability ([`Trajectory::success`](crate::motion::Trajectory::success))
    /// is below this are refused (`--min-success`); `None`: any plan.
    pub min_success: Option<f64>,
}

/// The start or the goal of a problem breaks a rule of its profile, or a quick bound
/// proves that no plan joins them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum IllegalEnd {
    /// The start configuration's first broken rule.
    Start(Violation),
    /// The goal configuration's first broken rule.
    Goal(Violation),
    /// Under `strict` with a load: a foot that must move leaves three booms too weak for
    /// the load ([`crate::rules::unholdable`]), so no plan exists.
    Unholdable(Unholdable),
}

impl fmt::Display for IllegalEnd {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            IllegalEnd::Start(v) => write!(f, "invalid start: {v}"),
            IllegalEnd::Goal(v) => write!(f, "invalid goal: {v}"),
            IllegalEnd::Unholdable(u) => write!(f, "no plan exists: {u}"),
        }
    }
}

impl std::error::Error for IllegalEnd {}

impl Problem {
    /// A problem from its parts, counting actions.
    pub fn new(env: Env, profile: Profile, start: Config, goal: Config) -> Self {
        Self {
            env,
            profile,
            start,
            goal,
            objective: Objective::Actions,
            min_success: None,
        }
    }

    /// The same problem refusing plans less likely to succeed than `p`.
    pub fn with_min_success(mut self, p: Option<f64>) -> Self {
        self.min_success = p;
        self
    }

    /// The same problem with another objective.
    pub fn with_objective(mut self, objective: Objective) -> Self {
        self.objective = objective;
        self
    }

    /// `Err` with the start's or goal's first broken rule, or, under `strict` with a load,
    /// a proof that three booms cannot carry it while a foot that must move is in the air
    /// (a bound over every geometry within reach, in microseconds: docs/strict.md).
    pub fn validate(&self) -> Result<(), IllegalEnd> {
        self.profile
            .check(&self.env, &self.start)
            .map_err(IllegalEnd::Start)?;
        self.profile
            .check(&self.env, &self.goal)
            .map_err(IllegalEnd::Goal)?;
        let supported = self.profile.motion_rules().any(|m| m.name() == "support");
        match unholdable(&self.env, &self.start, &self.goal) {
            Some(u) if supported => Err(IllegalEnd::Unholdable(u)),
            _ => Ok(()),
        }
    }
}

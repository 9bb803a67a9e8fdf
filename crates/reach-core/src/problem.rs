//! A planning problem: the world and robot, the rules, where to start and where to end.

use crate::{Config, Env, Profile, Violation};
use std::fmt;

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
}

/// The start or the goal of a problem breaks a rule of its profile.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum IllegalEnd {
    /// The start configuration's first broken rule.
    Start(Violation),
    /// The goal configuration's first broken rule.
    Goal(Violation),
}

impl fmt::Display for IllegalEnd {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            IllegalEnd::Start(v) => write!(f, "invalid start: {v}"),
            IllegalEnd::Goal(v) => write!(f, "invalid goal: {v}"),
        }
    }
}

impl std::error::Error for IllegalEnd {}

impl Problem {
    /// A problem from its parts.
    pub fn new(env: Env, profile: Profile, start: Config, goal: Config) -> Self {
        Self {
            env,
            profile,
            start,
            goal,
        }
    }

    /// `Err` with the start's or goal's first broken rule.
    pub fn validate(&self) -> Result<(), IllegalEnd> {
        self.profile
            .check(&self.env, &self.start)
            .map_err(IllegalEnd::Start)?;
        self.profile
            .check(&self.env, &self.goal)
            .map_err(IllegalEnd::Goal)
    }
}

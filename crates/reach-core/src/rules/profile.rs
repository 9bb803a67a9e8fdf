//! Constraint profiles: named lists of rules.

use super::*;
use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;
use thiserror::Error;

/// The name of a built-in constraint profile, as written in scenario and plan files.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
#[non_exhaustive]
pub enum ProfileName {
    /// The rules as the paper's reference code computes them.
    #[default]
    Paper,
    /// Physics instead of approximations: legs clear of obstacles, tension equilibrium,
    /// support while a foot moves, and exact motion validity of body moves.
    Strict,
}

impl ProfileName {
    /// Every built-in profile.
    pub const ALL: [ProfileName; 2] = [ProfileName::Paper, ProfileName::Strict];

    /// The name used in files and on the command line.
    pub fn as_str(self) -> &'static str {
        match self {
            ProfileName::Paper => "paper",
            ProfileName::Strict => "strict",
        }
    }

    /// Parses a name used in files and on the command line.
    pub fn parse(s: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|p| p.as_str() == s)
    }
}

/// A profile name that is not built in.
#[derive(Clone, Debug, Error, PartialEq, Eq)]
#[error(
    "unknown constraint profile `{name}` (known: {})",
    ProfileName::known()
)]
pub struct UnknownProfile {
    /// The name asked for.
    pub name: String,
}

impl ProfileName {
    fn known() -> String {
        let names: Vec<&str> = Self::ALL.iter().map(|p| p.as_str()).collect();
        names.join(", ")
    }
}

impl FromStr for ProfileName {
    type Err = UnknownProfile;

    /// [`parse`](ProfileName::parse), with an error that lists the known names.
    fn from_str(s: &str) -> Result<Self, UnknownProfile> {
        Self::parse(s).ok_or_else(|| UnknownProfile {
            name: s.to_string(),
        })
    }
}

impl fmt::Display for ProfileName {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// A named list of state rules and motion rules.
///
/// The rules are checked in list order and [`check`](Profile::check) reports the first one
/// broken, so cheap rules and rules that others rely on (inside the grid) come first.
pub struct Profile {
    name: ProfileName,
    states: Vec<Box<dyn Constraint>>,
    motions: Vec<Box<dyn MotionConstraint>>,
}

impl fmt::Debug for Profile {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Profile")
            .field("name", &self.name)
            .field(
                "states",
                &self.states.iter().map(|c| c.name()).collect::<Vec<_>>(),
            )
            .field(
                "motions",
                &self.motions.iter().map(|c| c.name()).collect::<Vec<_>>(),
            )
            .finish()
    }
}

impl Profile {
    /// The built-in profile of that name.
    pub fn new(name: ProfileName) -> Self {
        match name {
            ProfileName::Paper => Self::paper(),
            ProfileName::Strict => Self::strict(),
        }
    }

    /// The paper's rules: inside the grid, not on obstacles, distinct cells, reach, the
    /// bounding-box tension approximation, legs clear of the body, legs uncrossed. No motion
    /// rules: the paper judges configurations only.
    ///
    /// It also holds the anchor rule ([`OnAnchors`]): a no-op on the paper's worlds, which
    /// list no anchors, so the paper's results are unchanged; on a world with sparse anchors
    /// (the paper's future work) a foot off an anchor is physically impossible whatever
    /// the profile, so every planner and `reach check` honour it.
    pub fn paper() -> Self {
        Self {
            name: ProfileName::Paper,
            states: vec![
                Box::new(InGrid),
                Box::new(NotBlocked),
                Box::new(OnAnchors),
                Box::new(DistinctCells),
                Box::new(Reach),
                Box::new(TensionBox),
                Box::new(LegsClearOfBody),
                Box::new(LegsDoNotCross),
            ],
            motions: Vec::new(),
        }
    }

    /// The strict rules: the paper's, with the bounding-box approximation replaced by the
    /// tension equilibrium, legs kept out of obstacles, and two motion rules: support while
    /// a foot is in the air, and exact validity of every body translation.
    pub fn strict() -> Self {
        Self {
            name: ProfileName::Strict,
            states: vec![
                Box::new(InGrid),
                Box::new(NotBlocked),
                Box::new(OnAnchors),
                Box::new(DistinctCells),
                Box::new(Reach),
                Box::new(TensionEquilibrium),
                Box::new(LegsClearOfBody),
                Box::new(LegsDoNotCross),
                Box::new(LegsClearOfObstacles),
            ],
            motions: vec![Box::new(SupportWhileLifted), Box::new(BodyTranslation)],
        }
    }

    /// The profile's name.
    pub fn name(&self) -> ProfileName {
        self.name
    }

    /// The state rules, in checking order.
    pub fn state_rules(&self) -> impl Iterator<Item = &dyn Constraint> {
        self.states.iter().map(|b| b.as_ref())
    }

    /// The motion rules, in checking order.
    pub fn motion_rules(&self) -> impl Iterator<Item = &dyn MotionConstraint> {
        self.motions.iter().map(|b| b.as_ref())
    }

    /// Adds a state rule at the end of the list.
    pub fn push(&mut self, rule: Box<dyn Constraint>) {
        self.states.push(rule);
    }

    /// Adds a motion rule at the end of the list.
    pub fn push_motion(&mut self, rule: Box<dyn MotionConstraint>) {
        self.motions.push(rule);
    }

    /// The first state rule the configuration breaks.
    pub fn check(&self, env: &Env, cfg: &Config) -> Result<(), Violation> {
        self.states.iter().try_for_each(|c| c.check(env, cfg))
    }

    /// Whether the configuration obeys every state rule.
    pub fn is_legal(&self, env: &Env, cfg: &Config) -> bool {
        self.check(env, cfg).is_ok()
    }

    /// Every state rule the configuration breaks (one violation per rule).
    pub fn violations(&self, env: &Env, cfg: &Config) -> Vec<Violation> {
        self.states
            .iter()
            .filter_map(|c| c.check(env, cfg).err())
            .collect()
    }

    /// The first rule broken by moving `limb` of `from` to `to`: the state rules on the end
    /// configuration, then the motion rules.
    pub fn check_move(
        &self,
        env: &Env,
        from: &Config,
        limb: Limb,
        to: Cell,
    ) -> Result<(), Violation> {
        let next = from.with(limb, to);
        self.check(env, &next)?;
        self.motions
            .iter()
            .try_for_each(|m| m.check_motion(env, from, limb, to))
    }

    /// Whether some state rule keeps every leg out of the obstacles' interiors
    /// ([`Constraint::keeps_legs_clear_of_obstacles`]; `strict`'s `legs_clear_of_obstacles`).
    pub fn keeps_legs_clear_of_obstacles(&self) -> bool {
        self.states
            .iter()
            .any(|r| r.keeps_legs_clear_of_obstacles())
    }

    /// Whether the profile has motion rules (planners may skip motion checks otherwise).
    pub fn has_motion_rules(&self) -> bool {
        !self.motions.is_empty()
    }

    /// Whether two moves of `limb` in a row can always be replaced by one: true when every
    /// motion rule merges them ([`MotionConstraint::merges_repeated_moves`]), since the
    /// state rules judge only the end configuration. Then a plan with the fewest actions
    /// never moves `limb` twice in a row, and searches may skip such moves. Under `paper`
    /// (no motion rules) for every part; under `strict` for the feet but not the body.
    pub fn merges_repeated_moves(&self, limb: Limb) -> bool {
        self.motions.iter().all(|m| m.merges_repeated_moves(limb))
    }
}

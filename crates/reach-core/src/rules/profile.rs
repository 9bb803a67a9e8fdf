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

    /// Whether the moves of `limb` from a configuration never depend on `limb`'s own cell
    /// there: true when every motion rule says so
    /// ([`MotionConstraint::moves_ignore_own_cell`]), since the state rules judge only the
    /// end configuration. Then two configurations that differ only in `limb` reach the same
    /// configurations by a move of `limb` (each other, and the rest), and a search that has
    /// expanded one of them may skip those moves of the other. Under `paper` for every
    /// part; under `strict` for the feet but not the body.
    pub fn moves_ignore_own_cell(&self, limb: Limb) -> bool {
        self.motions.iter().all(|m| m.moves_ignore_own_cell(limb))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Rect, Robot, World};
    use std::collections::BTreeSet;

    /// A motion rule whose verdict depends on the moving foot's own cell: a foot moves at
    /// most one cell (a step length).
    struct ShortSteps;

    impl MotionConstraint for ShortSteps {
        fn name(&self) -> &'static str {
            "short_steps"
        }
        fn rule(&self) -> &'static str {
            "a foot moves at most one cell"
        }
        fn check_motion(
            &self,
            _: &Env,
            from: &Config,
            limb: Limb,
            to: Cell,
        ) -> Result<(), Violation> {
            let here = from.get(limb);
            if limb == Limb::Body || ((here.x - to.x).abs() <= 1 && (here.y - to.y).abs() <= 1) {
                Ok(())
            } else {
                Err(Violation::new(
                    self.name(),
                    ViolationKind::NoSupport { lifted: limb },
                ))
            }
        }
    }

    /// The cells `limb` of `cfg` may move to, with its own cell: the configurations that
    /// differ from `cfg` only in `limb` and are reached from it by one move, and `cfg`.
    fn reached(p: &Profile, env: &Env, cfg: &Config, limb: Limb) -> BTreeSet<(i32, i32)> {
        let (w, h) = (env.world().width, env.world().height);
        let cells = (0..h).flat_map(|y| (0..w).map(move |x| Cell::new(x, y)));
        let ok = |&c: &Cell| c == cfg.get(limb) || p.check_move(env, cfg, limb, c).is_ok();
        cells.filter(ok).map(|c| (c.x, c.y)).collect()
    }

    /// Whether some legal configuration and another that differs from it only in `limb`
    /// reach different configurations by a move of `limb`, searched breadth first from the
    /// default stance over the first 60 configurations.
    fn own_cell_matters(p: &Profile, env: &Env, limb: Limb) -> bool {
        let start = Config::default_stance(Cell::new(4, 4));
        let (mut queue, mut seen) = (vec![start], BTreeSet::new());
        let mut k = 0;
        while k < queue.len().min(60) {
            let cfg = queue[k];
            k += 1;
            let mine = reached(p, env, &cfg, limb);
            for &(x, y) in &mine {
                let other = cfg.with(limb, Cell::new(x, y));
                if reached(p, env, &other, limb) != mine {
                    return true;
                }
            }
            for l in Limb::ALL {
                for (x, y) in reached(p, env, &cfg, l) {
                    let next = cfg.with(l, Cell::new(x, y));
                    if seen.insert(format!("{next:?}")) {
                        queue.push(next);
                    }
                }
            }
        }
        false
    }

    #[test]
    fn foot_moves_that_ignore_the_feet_own_cells_say_so() {
        let mut world = World::empty(9, 9);
        world.obstacles = vec![Rect::new(Cell::new(6, 2), Cell::new(7, 3))];
        let env = Env::new(world, Robot::new(3.0));
        let mut short = Profile::paper();
        short.push_motion(Box::new(ShortSteps));
        for foot in [Limb::Foot1, Limb::Foot3] {
            assert!(Profile::paper().moves_ignore_own_cell(foot));
            assert!(Profile::strict().moves_ignore_own_cell(foot));
            assert!(!own_cell_matters(&Profile::paper(), &env, foot));
            assert!(!own_cell_matters(&Profile::strict(), &env, foot));
            // Where the rule says otherwise, it is so.
            assert!(!short.moves_ignore_own_cell(foot));
            assert!(own_cell_matters(&short, &env, foot));
        }
        // A strict body move sweeps from where the body stands.
        assert!(!Profile::strict().moves_ignore_own_cell(Limb::Body));
    }
}

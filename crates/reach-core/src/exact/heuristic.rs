//! The admissible heuristics of the informed searches: per part, the fewest actions that
//! can carry it to its goal cell ([`parts`]), and the pattern tables ([`super::patterns`]),
//! chosen by [`HeuristicKind`].

use super::cache::HeldTables;
use super::packing::Packing;
use super::patterns::{PatternGoal, Recall};
use crate::search::Limit;
use crate::search::DEAD_END;
use crate::{Cell, Config, Env, Limb};

/// Which admissible heuristic an informed search uses.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum HeuristicKind {
    /// Per part, the fewest actions its distance needs (admissible under every profile:
    /// it uses only the reach rule).
    Parts,
    /// The (body, foot i, foot j) pattern tables, max over pairings, with the completions
    /// of the profile's tension rule (see `patterns::Tension::of`). Built where
    /// the reach is at most 5 cells; elsewhere, and when the tables do not fit the memory
    /// budget, [`Parts`](HeuristicKind::Parts) is used.
    #[default]
    Patterns,
}

/// A heuristic ready to evaluate packed configurations.
pub(crate) enum Heuristic {
    /// [`parts`] toward a configuration.
    Parts(Config),
    /// [`body_only`] toward a body cell.
    Body(Cell),
    /// Sets of pattern tables toward one goal; the bound is the largest of theirs.
    Patterns(Vec<HeldTables>),
}

impl Heuristic {
    /// Builds the heuristic `kind` toward `goal`, with the pattern tables `tables` gives
    /// (called only for [`HeuristicKind::Patterns`]; `None` where they do not apply).
    /// Pattern tables that do not fit the memory budget give way to the per-part bound;
    /// `Err` when another limit stopped the build.
    pub fn build(
        kind: HeuristicKind,
        tables: impl FnOnce() -> Result<Option<HeldTables>, Limit>,
        goal: PatternGoal,
    ) -> Result<Self, Limit> {
        if kind == HeuristicKind::Patterns {
            match tables() {
                Ok(Some(t)) => return Ok(Heuristic::Patterns(vec![t])),
                Ok(None) | Err(Limit::Memory) => {}
                Err(limit) => return Err(limit),
            }
        }
        Ok(Self::fallback(goal))
    }

    /// The per-part bound toward `goal`.
    pub fn fallback(goal: PatternGoal) -> Self {
        match goal {
            PatternGoal::Config(c) => Heuristic::Parts(c),
            PatternGoal::Body(b) => Heuristic::Body(b),
        }
    }

    /// Whether pattern tables back it.
    pub fn has_tables(&self) -> bool {
        matches!(self, Heuristic::Patterns(_))
    }

    /// Adds tables toward the same goal (a staged build: a search starts on one pairing
    /// while the others are built); the bound becomes the largest of all. A heuristic
    /// without tables becomes these tables.
    pub fn add(&mut self, more: HeldTables) {
        match self {
            Heuristic::Patterns(v) => v.push(more),
            _ => *self = Heuristic::Patterns(vec![more]),
        }
    }

    /// `h` of a key; [`DEAD_END`] where no plan exists.
    pub fn h(&self, env: &Env, pk: &Packing, key: u64) -> u32 {
        self.h_near(env, pk, key, &mut Recalls::default())
    }

    /// [`Self::h`], reading again only the pattern tables whose parts differ from the key
    /// `recalls` was last given (see [`Recall`]); a search keeps one `Recalls` for its
    /// heuristic calls.
    pub(crate) fn h_near(&self, env: &Env, pk: &Packing, key: u64, recalls: &mut Recalls) -> u32 {
        match self {
            Heuristic::Parts(g) => parts(env, &pk.decode(key), g),
            Heuristic::Body(b) => body_only(env, &pk.decode(key), *b),
            // The per-part bound adds nothing measurable to the pattern bound and costs
            // a decode per node, so it is left out.
            Heuristic::Patterns(sets) => {
                let mut best = 0;
                for (k, t) in sets.iter().enumerate() {
                    let mut spare = Recall::default();
                    let recall = recalls.0.get_mut(k).unwrap_or(&mut spare);
                    match t.tables.h_recalled(pk, key, recall) {
                        Some(v) => best = best.max(v),
                        None => return DEAD_END,
                    }
                }
                best
            }
        }
    }
}

/// What [`Heuristic::h_near`] remembers between calls: the last configuration each of the
/// first sets of tables was asked about (a staged build holds up to three sets).
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Recalls([Recall; 3]);

/// Fewest actions that move one part by squared distance `dsq`: a foot moves at most
/// `2 * max_reach` per action (from one cell within reach of the body to another; the body
/// does not move meanwhile) and so does the body (from within reach of a foot to within
/// reach of it again), so `k` actions cover at most `2k * sqrt(reach_sq)`; the smallest such
/// `k`, computed exactly in integers.
pub fn actions_for(dsq: i64, reach_sq: i64) -> u32 {
    if dsq <= 0 {
        return 0;
    }
    let per = 4 * reach_sq.max(1);
    let mut k = ((dsq as f64 / per as f64).sqrt().ceil() as i64).max(1);
    while k * k * per < dsq {
        k += 1;
    }
    while k > 1 && (k - 1) * (k - 1) * per >= dsq {
        k -= 1;
    }
    k as u32
}

/// The per-part bound: the sum over the five parts of
/// [`actions_for`] their distance to the goal. Admissible, because an action moves one
/// part; consistent, because an action changes one term by at most 1.
pub fn parts(env: &Env, cfg: &Config, goal: &Config) -> u32 {
    Limb::ALL
        .iter()
        .map(|&l| actions_for(cfg.get(l).dist_sq(goal.get(l)), env.reach_sq()))
        .sum()
}

/// The same bound for a goal that fixes only the body cell.
pub fn body_only(env: &Env, cfg: &Config, goal_body: Cell) -> u32 {
    actions_for(cfg.body.dist_sq(goal_body), env.reach_sq())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn actions_are_exact_ceilings() {
        // reach 5: one action covers up to 10 cells.
        assert_eq!(actions_for(0, 25), 0);
        assert_eq!(actions_for(1, 25), 1);
        assert_eq!(actions_for(100, 25), 1);
        assert_eq!(actions_for(101, 25), 2);
        assert_eq!(actions_for(400, 25), 2);
        assert_eq!(actions_for(401, 25), 3);
    }
}

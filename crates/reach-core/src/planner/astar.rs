//! `astar`: A* over configurations with an admissible heuristic.

use super::best_first::{solve_best_first, BestFirstRun};
use super::search_setup::defaults;
use super::{Outcome, Planner, Problem, Quality, Termination};
use crate::exact::heuristic::HeuristicKind;
use crate::exact::patterns::ASTAR_PAIRINGS;
use crate::exact::TableCache;
use crate::search::BestFirstOptions;

/// A* with duplicate detection and a consistent admissible heuristic (by default the
/// pattern tables where they apply, the per-part bound elsewhere; see `docs/search.md`): a
/// plan with the fewest actions, or, when the problem's objective is
/// [`Objective::Time`](crate::Objective::Time), the least execution time (each action costing its duration in
/// whole microseconds, with the time heuristic of `exact/time.rs`; `max_depth`
/// is then ignored, as it bounds actions, not time).
#[derive(Clone, Debug, Default)]
pub struct AStar {
    /// The heuristic.
    pub heuristic: HeuristicKind,
    /// Deepest plan looked for; `None`: no limit but the budget.
    pub max_depth: Option<u32>,
    /// Where the pattern shapes come from (and stay for later solves).
    pub tables: TableCache,
}

impl Planner for AStar {
    fn name(&self) -> &'static str {
        "astar"
    }

    fn solve_with(&self, problem: &Problem, term: &Termination) -> Outcome {
        let term = defaults(term);
        let opts = BestFirstOptions {
            weight: 1.0,
            upper_bound: self.max_depth.map(|d| d.saturating_add(1)),
        };
        let run = BestFirstRun {
            kind: self.heuristic,
            tables: &self.tables,
            pairings: ASTAR_PAIRINGS,
            opts,
            quality: Quality::Optimal,
            max_depth: self.max_depth,
            time_upper_bound: None,
        };
        solve_best_first(problem, &term, run).outcome
    }
}

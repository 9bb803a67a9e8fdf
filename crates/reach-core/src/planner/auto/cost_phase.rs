//! The A* on costs that `auto` runs after the action phases under the time and risk
//! objectives ([`super::time`], [`super::risk`]): one search, pruned by the seed's cost.

use super::Auto;
use crate::exact::heuristic::HeuristicKind;
use crate::exact::patterns::ASTAR_PAIRINGS;
use crate::planner::best_first::{solve_best_first, BestFirstRun};
use crate::planner::outcome::quality_of;
use crate::planner::{Budget, Outcome, Problem, Quality, Stats, Status, Step, Termination};
use crate::search::BestFirstOptions;

/// How [`Auto::beat_seed`] ended (outcomes not yet finished, their statistics the phases').
pub(super) enum CostEnd {
    /// A plan cheaper than the seed, optimal.
    Found(Outcome),
    /// The seed, kept, and the lower bound on any plan's cost (at most the seed's).
    Kept(Outcome, u64),
    /// No seed: what the search found out (a proof of infeasibility, or what stopped it).
    Unseeded(Outcome),
}

impl Auto {
    /// A* on the problem's objective with the rest of the budget (after `stats`), pruned by
    /// the seed's cost, so that a plan it finds is cheaper than the seed and optimal, and an
    /// open list that empties proves the seed optimal. Stopped, it keeps the seed and the
    /// largest `f` it expanded as a bound.
    pub(super) fn beat_seed(
        &self,
        problem: &Problem,
        term: &Termination,
        seed: Option<(Vec<Step>, u64)>,
        mut stats: Stats,
    ) -> CostEnd {
        let rest = term.narrowed(Budget {
            max_expansions: term
                .budget()
                .max_expansions
                .map(|m| m.saturating_sub(stats.expanded)),
            ..*term.budget()
        });
        let run = BestFirstRun {
            kind: HeuristicKind::default(),
            // The caller's cache: the action phases built these tables already.
            tables: &self.tables,
            pairings: ASTAR_PAIRINGS,
            opts: BestFirstOptions::default(),
            quality: Quality::Optimal,
            max_depth: None,
            time_upper_bound: seed.as_ref().map(|s| s.1),
        };
        let end = solve_best_first(problem, &rest, run);
        let mut best = end.outcome;
        stats.absorb(&best.stats);
        best.stats = stats;
        if best.status.is_solved() {
            return CostEnd::Found(best);
        }
        let Some((steps, seed_cost)) = seed else {
            return CostEnd::Unseeded(best);
        };
        let (lb, stopped) = match best.status {
            // Nothing cheaper than the seed exists.
            Status::Infeasible { .. } => (seed_cost, None),
            Status::BudgetExhausted { limit, .. } => (end.time_bound.unwrap_or(0), Some(limit)),
            _ => (0, term.exceeded(best.stats.expanded, 0)),
        };
        let lb = lb.min(seed_cost);
        let quality = quality_of(seed_cost, lb);
        let mut o = Outcome::failed(Status::Solved { quality }, best.stats);
        o.steps = steps;
        o.stopped = if lb >= seed_cost { None } else { stopped };
        CostEnd::Kept(o, lb)
    }
}

//! `auto` under the time objective: A* on execution time after the action phases.

use super::Auto;
use crate::exact::heuristic::HeuristicKind;
use crate::exact::patterns::ASTAR_PAIRINGS;
use crate::motion::Limits;
use crate::planner::best_first::{solve_best_first, BestFirstRun};
use crate::planner::outcome::{finish, plan_micros, quality_of};
use crate::planner::{Budget, Outcome, Problem, Quality, Stats, Status, Step, Termination};
use crate::search::BestFirstOptions;

impl Auto {
    /// Under the time objective, after the action phases left `seed` (the plan with the
    /// fewest actions they found): A* on execution time with the rest of the budget,
    /// pruned by the seed's time, so that a plan it finds is faster than the seed and
    /// optimal, and an open list that empties proves the seed time-optimal. Stopped, it
    /// keeps the seed and states the largest `f` it expanded as a bound on the time
    /// (`lower_bound_us`; `lower_bound`, which counts actions, is left out).
    pub(super) fn fastest(
        &self,
        problem: &Problem,
        lim: Limits,
        term: &Termination,
        seed: Option<Vec<Step>>,
        mut stats: Stats,
    ) -> Outcome {
        let seed_us = seed.as_ref().map(|s| plan_micros(&lim, problem.start, s));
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
            time_upper_bound: seed_us,
        };
        let end = solve_best_first(problem, &rest, run);
        let mut best = end.outcome;
        stats.absorb(&best.stats);
        best.stats = stats;
        if best.status.is_solved() {
            best.lower_bound_us = Some(plan_micros(&lim, problem.start, &best.steps));
            return finish(best, term);
        }
        let Some(steps) = seed else {
            // No seed: whatever the time search found out (a proof of infeasibility, or
            // what stopped it).
            return finish(best, term);
        };
        let seed_us = seed_us.unwrap_or(u64::MAX);
        let (lb, stopped) = match best.status {
            // Nothing faster than the seed exists.
            Status::Infeasible { .. } => (seed_us, None),
            Status::BudgetExhausted { limit, .. } => (end.time_bound.unwrap_or(0), Some(limit)),
            _ => (0, term.exceeded(best.stats.expanded, 0)),
        };
        let lb = lb.min(seed_us);
        let quality = quality_of(seed_us, lb);
        let mut o = Outcome::failed(Status::Solved { quality }, best.stats);
        o.steps = steps;
        o.lower_bound_us = Some(lb).filter(|&b| b > 0);
        o.stopped = if lb >= seed_us { None } else { stopped };
        finish(o, term)
    }
}

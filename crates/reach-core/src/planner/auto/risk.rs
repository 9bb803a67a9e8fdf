//! `auto` under the risk objective: A* on risk costs after the action phases, and the
//! `--min-success` handling of their plan.

use super::Auto;
use crate::exact::heuristic::HeuristicKind;
use crate::exact::patterns::ASTAR_PAIRINGS;
use crate::exact::risk::{plan_risk_cost, plan_success};
use crate::motion::Limits;
use crate::planner::best_first::{solve_best_first, BestFirstRun};
use crate::planner::outcome::{finish, quality_of, states};
use crate::planner::{Budget, Outcome, Problem, Quality, Stats, Status, Step, Termination};
use crate::search::BestFirstOptions;

impl Auto {
    /// Under the risk objective, after the action phases left `seed` (the plan with the
    /// fewest actions they found): A* on risk costs with the rest of the budget, pruned by
    /// the seed's cost, as [`Auto::fastest`] does on time. Under `--min-success` a seed less
    /// likely to succeed is no incumbent; if nothing is found its success is the best a
    /// [`Status::TooRisky`] names. Costs are in risk units, so no `lower_bound_us`.
    pub(super) fn safest(
        &self,
        problem: &Problem,
        lim: Limits,
        term: &Termination,
        seed: Option<Vec<Step>>,
        mut stats: Stats,
    ) -> Outcome {
        let env = &problem.env;
        let mut seed_success = None;
        let seed = match problem.min_success {
            Some(p) => seed.filter(|s| {
                let ok = plan_success(&lim, env, problem.start, &states(s));
                seed_success = Some(ok);
                ok >= p
            }),
            None => seed,
        };
        let seed_cost = seed
            .as_ref()
            .map(|s| plan_risk_cost(&lim, env, problem.start, &states(s)));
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
            time_upper_bound: seed_cost,
        };
        let end = solve_best_first(problem, &rest, run);
        let mut best = end.outcome;
        stats.absorb(&best.stats);
        best.stats = stats;
        if best.status.is_solved() {
            return finish(best, term);
        }
        let Some(steps) = seed else {
            // No seed: whatever the risk search found out (a proof of infeasibility, or
            // what stopped it), naming the action plan's success under `--min-success`.
            if let (Some(p), Some(_)) = (problem.min_success, seed_success) {
                let limit = match best.status {
                    Status::Infeasible { .. } => Some(None),
                    Status::BudgetExhausted { limit, .. } => Some(Some(limit)),
                    _ => None,
                };
                if let Some(limit) = limit {
                    best.status = Status::TooRisky {
                        min_success: p,
                        best: seed_success,
                        limit,
                    };
                }
            }
            return finish(best, term);
        };
        let seed_cost = seed_cost.unwrap_or(u64::MAX);
        let (lb, stopped) = match best.status {
            // Nothing less risky than the seed exists.
            Status::Infeasible { .. } => (seed_cost, None),
            Status::BudgetExhausted { limit, .. } => (end.time_bound.unwrap_or(0), Some(limit)),
            _ => (0, term.exceeded(best.stats.expanded, 0)),
        };
        let lb = lb.min(seed_cost);
        let quality = quality_of(seed_cost, lb);
        let mut o = Outcome::failed(Status::Solved { quality }, best.stats);
        o.steps = steps;
        o.stopped = if lb >= seed_cost { None } else { stopped };
        finish(o, term)
    }
}

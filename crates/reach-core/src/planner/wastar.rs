//! `wastar`: weighted A*, seeded by the greedy plan.

use super::best_first::{solve_best_first, BestFirstRun};
use super::outcome::{finish, round_up};
use super::search_setup::defaults;
use super::{Budget, Greedy, Outcome, Planner, Problem, Quality, Status, Termination};
use crate::exact::patterns::{ALL_PAIRINGS, ASTAR_PAIRINGS};
use crate::exact::{HeuristicKind, TableCache};
use crate::search::BestFirstOptions;

/// Weighted A* (`f = g + w * h`, no reopening) with the pattern heuristic, seeded by the
/// paper's greedy plan: the greedy plan's length `L` is an upper bound, so only plans with
/// fewer than `L` actions are searched for, and the greedy plan is returned when none is
/// found. The result is never longer than greedy's.
///
/// Bounds reported (rounded up to 1/1000): a plan found is within `w` of the optimum (and
/// within `len / h(start)` when that is smaller). When the bounded search runs out of
/// nodes, the greedy plan is within `w` too: some node of an optimal path was dropped with
/// `g + h >= L`, and weighted A* keeps `g <= w * g*` for the nodes it generates, so
/// `L <= w * optimum`. When the budget stops the search first, the greedy plan is returned
/// as [`Status::SeedKept`] (code `budget_exhausted`) with the bound `L / h(start)`.
///
/// The seed is the `greedy` planner as the scenario configures it ([`seed`](WAStar::seed):
/// its inflation, hind-foot rule and any given body path or subgoals).
///
/// With the objective [`Objective::Time`](crate::Objective::Time) it is weighted A* on
/// execution time (costs and heuristic of `exact/time.rs`) without the seed, whose
/// length bounds actions, not time: a plan found takes at most `w` times the least
/// execution time (the same argument, on costs: without reopening, a consistent heuristic
/// keeps `g <= w * g*`). With [`Objective::Risk`](crate::Objective::Risk) likewise on risk
/// costs: the plan's `-ln` success is at most `w` times the least (its success at least the
/// best's to the power `w`), to within the rounding of `exact/risk.rs`.
#[derive(Clone, Debug)]
pub struct WAStar {
    /// The weight `w >= 1` (read to 1/1000).
    pub weight: f64,
    /// The greedy planner whose plan seeds the search.
    pub seed: Greedy,
    /// The heuristic.
    pub heuristic: HeuristicKind,
    /// Pattern tables of all three pairings of the feet, rather than only the top and
    /// bottom pairs (the default above weight 1: a third of the tables' cost for a weaker
    /// bound, which the weighted search hardly needs; on cluttered 52 actions in a third of
    /// the time of all three's 51) or, at weight 1, `astar`'s two.
    pub all_pairings: bool,
    /// Where the pattern shapes come from (and stay for later solves).
    pub tables: TableCache,
}

impl Default for WAStar {
    fn default() -> Self {
        Self {
            weight: 1.5,
            seed: Greedy::default(),
            heuristic: HeuristicKind::Patterns,
            all_pairings: false,
            tables: TableCache::default(),
        }
    }
}

impl WAStar {
    /// The pairings of the tables at weight `w`: all three when asked; at weight 1 (A*
    /// seeded by greedy) `astar`'s two, whose stronger bound pays there; otherwise the top
    /// and bottom pairs. Measured under `strict` (docs/strict.md, "wastar's tables"): at
    /// 1.5 the second pairing cut expansions but cost more in its build than it saved, and
    /// plans were no shorter; at 1 it proved rand-7305 in 217,112 expansions against
    /// 608,704.
    fn pairings(&self, w: f64) -> &'static [usize] {
        if self.all_pairings {
            ALL_PAIRINGS
        } else if w == 1.0 {
            ASTAR_PAIRINGS
        } else {
            &[0]
        }
    }
}

impl Planner for WAStar {
    fn name(&self) -> &'static str {
        "wastar"
    }

    fn solve_with(&self, problem: &Problem, term: &Termination) -> Outcome {
        let term = defaults(term);
        let w = if self.weight.is_finite() {
            self.weight.clamp(1.0, 1000.0)
        } else {
            1.0
        };
        if !matches!(problem.objective, crate::Objective::Actions) {
            let quality = if w == 1.0 {
                Quality::Optimal
            } else {
                Quality::Bounded {
                    factor: round_up(w),
                }
            };
            let run = BestFirstRun {
                kind: self.heuristic,
                tables: &self.tables,
                pairings: self.pairings(w),
                opts: BestFirstOptions {
                    weight: w,
                    upper_bound: None,
                },
                quality,
                max_depth: None,
                time_upper_bound: None,
            };
            return solve_best_first(problem, &term, run).outcome;
        }
        let greedy = &self.seed;
        // The seed's gait steps are not search expansions: only time, memory and the cancel
        // flag limit it.
        let seed_term = term.narrowed(Budget {
            max_expansions: None,
            ..*term.budget()
        });
        let seed = greedy.solve_with(problem, &seed_term);
        let bound = seed.status.is_solved().then_some(seed.steps.len() as u32);
        let pairings = self.pairings(w);
        let opts = BestFirstOptions {
            weight: w,
            upper_bound: bound,
        };
        let run = BestFirstRun {
            kind: self.heuristic,
            tables: &self.tables,
            pairings,
            opts,
            quality: Quality::Feasible,
            max_depth: None,
            time_upper_bound: None,
        };
        let end = solve_best_first(problem, &term, run);
        let (o, h_start) = (end.outcome, end.h_start);
        let seeded = |mut o: Outcome, status: Status| {
            o.status = status;
            o.steps = seed.steps.clone();
            o.body_path = seed.body_path.clone();
            o.body_route = seed.body_route;
            o.subgoals = seed.subgoals.clone();
            o.subgoal_kinds = seed.subgoal_kinds.clone();
            finish(o, &term)
        };
        // The bound len / h(start), when it is known.
        let ratio = |len: usize| {
            h_start
                .filter(|&h| h > 0)
                .map(|h| round_up(len as f64 / f64::from(h)))
        };
        let quality = |factor: f64| {
            if factor <= 1.0 {
                Quality::Optimal
            } else {
                Quality::Bounded { factor }
            }
        };
        match (&o.status, bound) {
            (Status::Solved { .. }, _) => {
                let factor = ratio(o.steps.len()).map_or(w, |r| r.min(w));
                let mut o = o;
                o.status = Status::Solved {
                    quality: quality(factor),
                };
                o
            }
            (Status::Infeasible { .. }, Some(l)) => {
                let factor = ratio(l as usize).map_or(w, |r| r.min(w));
                seeded(
                    o,
                    Status::Solved {
                        quality: quality(factor),
                    },
                )
            }
            (&Status::BudgetExhausted { limit, .. }, Some(l)) => {
                let status = Status::SeedKept {
                    limit,
                    seed: greedy.name(),
                    factor: ratio(l as usize),
                };
                seeded(o, status)
            }
            _ => o,
        }
    }
}

//! `astar`: A* over configurations with an admissible heuristic.

use super::outcome::finish;
use super::search_setup::{defaults, outcome, whole_grid, SearchSetup};
use super::{Outcome, Planner, Problem, Quality, Stats, Status, Termination};
use crate::exact::heuristic::{self, HeuristicKind};
use crate::exact::packing::Node;
use crate::exact::patterns::{PatternGoal, ASTAR_PAIRINGS};
use crate::exact::risk::RiskCosts;
use crate::exact::time::{TimeCosts, TimeHeuristic};
use crate::exact::TableCache;
use crate::search::astar::{BestFirst, Lazy};
use crate::search::{drive, SearchEnd};
use crate::search::{BestFirstOptions, DEAD_END};
use crate::Objective;

/// A* with duplicate detection and a consistent admissible heuristic (by default the
/// pattern tables where they apply, the per-part bound elsewhere; see `docs/search.md`): a
/// plan with the fewest actions, or, when the problem's objective is
/// [`Objective::Time`], the least execution time (each action costing its duration in
/// whole microseconds, with the time heuristic of [`crate::exact::time`]; `max_depth`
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

/// A best-first search on action costs (`estimate` a lower bound or the cost, `exact` the
/// cost) with heuristic `h`, weight and upper bound `bounds`: how it ended and, when it
/// stopped, the lower bound on any plan's cost from the largest `f` expanded.
fn run_costed(
    setup: &SearchSetup<'_>,
    term: &Termination,
    stats: &mut Stats,
    bounds: (f64, Option<u64>),
    estimate: impl Fn(u64, u64) -> (u64, bool),
    exact: impl Fn(u64, u64) -> u64,
    h: impl Fn(u64) -> u64,
) -> (SearchEnd<Node>, Option<u64>) {
    let mut search = BestFirst::with_costs(
        setup.start_node(),
        |n: &Node| setup.successors(n),
        Lazy {
            estimate: |a: &Node, b: &Node| estimate(a.key(), b.key()),
            exact: |a: &Node, b: &Node| exact(a.key(), b.key()),
        },
        |n: &Node| h(n.key()),
        |n: &Node| setup.is_goal(n),
        bounds.0,
        bounds.1,
    );
    let end = drive(&mut search, term, stats);
    (end, search.cost_lower_bound())
}

/// What one best-first search over the whole problem is run with.
pub(crate) struct BestFirstRun<'a> {
    /// The heuristic.
    pub kind: HeuristicKind,
    /// Where the pattern shapes come from.
    pub tables: &'a TableCache,
    /// Which foot pairings the pattern tables use.
    pub pairings: &'a [usize],
    /// Weight and upper bound of the search.
    pub opts: BestFirstOptions,
    /// What a plan found may claim.
    pub quality: Quality,
    /// Deepest plan looked for.
    pub max_depth: Option<u32>,
    /// Under the time objective: nodes with `g + h` at least this many microseconds are
    /// dropped (an incumbent's execution time).
    pub time_upper_bound: Option<u64>,
}

/// How [`solve_best_first`] ended.
pub(crate) struct BestFirstEnd {
    /// The outcome.
    pub outcome: Outcome,
    /// `h(start)`, a lower bound on the plan length, when the problem could be set up (from
    /// the heuristic searched with, or the per-part bound when the budget stopped the
    /// heuristic's build) and finite; `None` under the time objective.
    pub h_start: Option<u32>,
    /// Under the time objective, a search that stopped: a lower bound on the execution
    /// time of any plan (us), from the largest `f` expanded.
    pub time_bound: Option<u64>,
}

/// One best-first search over the whole problem: builds the heuristic, searches, reports
/// (with the bounds of [`BestFirstEnd`]).
pub(crate) fn solve_best_first(
    problem: &Problem,
    term: &Termination,
    run: BestFirstRun<'_>,
) -> BestFirstEnd {
    let BestFirstRun {
        kind,
        tables,
        pairings,
        opts,
        quality,
        max_depth,
        time_upper_bound,
    } = run;
    let ended = |outcome, h_start| BestFirstEnd {
        outcome,
        h_start,
        time_bound: None,
    };
    let mut stats = Stats::default();
    let setup = match SearchSetup::new(problem, term) {
        Ok(s) => s,
        Err(status) => return ended(finish(Outcome::failed(status, stats), term), None),
    };
    let goal = PatternGoal::Config(problem.goal);
    let h = match setup.heuristic(kind, tables, goal, whole_grid(problem), pairings, term) {
        Ok(h) => h,
        Err(limit) => {
            let parts = heuristic::parts(&problem.env, &problem.start, &problem.goal);
            let status = Status::BudgetExhausted {
                limit,
                lower_bound: Some(parts).filter(|&b| b > 0),
            };
            return ended(finish(Outcome::failed(status, stats), term), Some(parts));
        }
    };
    // Execution time and risk: the same kernel with costs; the bound is on the cost, so
    // neither the upper bound on actions nor a depth limit applies.
    let env = &problem.env;
    let costed = |search_end: (SearchEnd<Node>, Option<u64>), stats: Stats| {
        let (end, cost_bound) = search_end;
        let time_bound = match end {
            SearchEnd::Stopped { .. } => cost_bound,
            _ => None,
        };
        BestFirstEnd {
            outcome: finish(outcome(&setup, end, quality, None, stats), term),
            h_start: None,
            time_bound,
        }
    };
    match problem.objective {
        Objective::Time(lim) => {
            let costs = TimeCosts::new(lim, setup.pk);
            let th = TimeHeuristic::new(h, goal, lim, env);
            let end = run_costed(
                &setup,
                term,
                &mut stats,
                (opts.weight, time_upper_bound),
                |a, b| costs.estimate(a, b),
                |a, b| costs.cost(a, b),
                |k| th.h(env, &setup.pk, k),
            );
            return costed(end, stats);
        }
        Objective::Risk(lim) => {
            let costs = RiskCosts::new(lim, env, setup.pk);
            let floor = problem
                .min_success
                .and_then(|p| costs.bound_for(p, &problem.start));
            let upper = match (time_upper_bound, floor) {
                (Some(a), Some(b)) => Some(a.min(b)),
                (a, b) => a.or(b),
            };
            let end = run_costed(
                &setup,
                term,
                &mut stats,
                (opts.weight, upper),
                |a, b| costs.estimate(a, b),
                |a, b| costs.cost(a, b),
                |k| costs.h(setup.h(&h, k)),
            );
            return costed(end, stats);
        }
        Objective::Actions => {}
    }
    let h_start = Some(setup.h(&h, setup.start)).filter(|&v| v != DEAD_END);
    let mut search = BestFirst::new(
        setup.start_node(),
        |n: &Node| setup.successors(n),
        |n: &Node| setup.h(&h, n.key()),
        |n: &Node| setup.is_goal(n),
        opts,
    );
    let end = drive(&mut search, term, &mut stats);
    ended(
        finish(outcome(&setup, end, quality, max_depth, stats), term),
        h_start,
    )
}

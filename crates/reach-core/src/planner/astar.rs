//! `astar`: A* over configurations with an admissible heuristic.

use super::outcome::finish;
use super::search_setup::{defaults, outcome, whole_grid, SearchSetup};
use super::{Outcome, Planner, Problem, Quality, Stats, Status, Termination};
use crate::exact::heuristic::{self, HeuristicKind};
use crate::exact::packing::Node;
use crate::exact::patterns::{PatternGoal, TableCost, TableSpec, ASTAR_PAIRINGS, TIME_PAIRINGS};
use crate::exact::time::{TimeCosts, TimeHeuristic};
use crate::exact::{HeldTables, TableCache};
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
    if let Objective::Time(lim) = problem.objective {
        // Execution time: the same kernel with costs; the bound is on time, so neither the
        // upper bound on actions nor a depth limit applies.
        let costs = TimeCosts::new(lim, setup.pk);
        let th = TimeHeuristic::new(h, goal, lim, &problem.env).with_tables(
            (kind == HeuristicKind::Patterns)
                .then(|| time_tables(&setup, tables, goal, lim, term))
                .flatten(),
        );
        let env = &problem.env;
        let mut search = BestFirst::with_costs(
            setup.start_node(),
            |n: &Node| setup.successors(n),
            Lazy {
                estimate: |a: &Node, b: &Node| costs.estimate(a.key(), b.key()),
                exact: |a: &Node, b: &Node| costs.cost(a.key(), b.key()),
            },
            |n: &Node| th.h(env, &setup.pk, n.key()),
            |n: &Node| setup.is_goal(n),
            opts.weight,
            time_upper_bound,
        );
        let end = drive(&mut search, term, &mut stats);
        let time_bound = match end {
            SearchEnd::Stopped { .. } => search.cost_lower_bound(),
            _ => None,
        };
        return BestFirstEnd {
            outcome: finish(outcome(&setup, end, quality, None, stats), term),
            h_start: None,
            time_bound,
        };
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

/// Pattern tables weighted by action durations under `lim` for the whole grid, where they
/// apply and fit; `None` otherwise (the time heuristic keeps its other terms).
fn time_tables(
    setup: &SearchSetup<'_>,
    cache: &TableCache,
    goal: PatternGoal,
    lim: crate::motion::Limits,
    term: &Termination,
) -> Option<HeldTables> {
    let spec = TableSpec {
        cost: TableCost::time(lim, &setup.pk),
        ..TableSpec::new(goal, whole_grid(setup.problem), TIME_PAIRINGS)
    };
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get().min(2));
    setup
        .pattern_tables(cache, &spec, threads, None, term)
        .ok()
        .flatten()
}

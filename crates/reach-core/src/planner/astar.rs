//! `astar`: A* over configurations with an admissible heuristic.

use super::exact::{finish, outcome, whole_grid, with_defaults, Heuristic, HeuristicKind, Setup};
use super::{Budget, Outcome, Planner, Problem, Quality, Stats, Status, Termination};
use crate::exact::packing::Node;
use crate::exact::patterns::PatternGoal;
use crate::search::astar::{BestFirst, BestFirstOptions, DEAD_END};
use crate::search::drive;

/// A* with duplicate detection and a consistent admissible heuristic (by default the
/// pattern tables, see `docs/search.md`): a plan with the fewest actions.
#[derive(Clone, Copy, Debug, Default)]
pub struct AStar {
    /// The heuristic.
    pub heuristic: HeuristicKind,
    /// Deepest plan looked for; `None`: no limit but the budget.
    pub max_depth: Option<u32>,
}

impl Planner for AStar {
    fn name(&self) -> &'static str {
        "astar"
    }

    fn solve(&self, problem: &Problem, budget: &Budget) -> Outcome {
        let term = Termination::start(with_defaults(budget));
        let opts = BestFirstOptions {
            weight: 1.0,
            upper_bound: self.max_depth.map(|d| d.saturating_add(1)),
        };
        solve_best_first(
            problem,
            &term,
            self.heuristic,
            opts,
            Quality::Optimal,
            self.max_depth,
        )
        .0
    }
}

/// One best-first search over the whole problem: builds the heuristic, searches, reports;
/// also returns `h(start)` when the heuristic was built (and is finite).
pub(crate) fn solve_best_first(
    problem: &Problem,
    term: &Termination,
    kind: HeuristicKind,
    opts: BestFirstOptions,
    quality: Quality,
    max_depth: Option<u32>,
) -> (Outcome, Option<u32>) {
    let mut stats = Stats::default();
    let setup = match Setup::new(problem) {
        Ok(s) => s,
        Err(status) => return (finish(Outcome::failed(status, stats), term), None),
    };
    let goal = PatternGoal::Config(problem.goal);
    let h = match Heuristic::build(kind, &setup, goal, whole_grid(problem), term) {
        Ok(h) => h,
        Err(limit) => {
            let status = Status::BudgetExhausted {
                limit,
                lower_bound: None,
            };
            return (finish(Outcome::failed(status, stats), term), None);
        }
    };
    let h_start = Some(h.h(&setup, setup.start)).filter(|&v| v != DEAD_END);
    let (goal_key, skip) = (setup.goal, setup.skip_last_is_safe());
    let mut search = BestFirst::new(
        Node::new(setup.start, None),
        |n: &Node| setup.successors(n, skip),
        |n: &Node| h.h(&setup, n.key()),
        |n: &Node| n.key() == goal_key,
        opts,
    );
    search.extra_bytes = h.bytes();
    let end = drive(&mut search, term, &mut stats);
    (
        finish(outcome(&setup, end, quality, max_depth, stats), term),
        h_start,
    )
}

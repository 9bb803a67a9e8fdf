//! `iddfs`: depth-first iterative deepening, the paper's future work.

use super::exact::{finish, outcome, with_defaults, Setup};
use super::{Budget, Outcome, Planner, Problem, Quality, Stats, Termination};
use crate::exact::packing::Node;
use crate::search::iddfs::iddfs;

/// Iterative deepening (Korf 1985) over configurations with the paper's pruning (never the
/// same part twice in a row) and a check against cycles on the current path: fewest
/// actions, memory linear in the depth, time exponential in it.
#[derive(Clone, Copy, Debug, Default)]
pub struct Iddfs {
    /// Deepest plan looked for; `None`: no limit but the budget.
    pub max_depth: Option<u32>,
}

impl Planner for Iddfs {
    fn name(&self) -> &'static str {
        "iddfs"
    }

    fn solve(&self, problem: &Problem, budget: &Budget) -> Outcome {
        let term = Termination::start(with_defaults(budget));
        let mut stats = Stats::default();
        let setup = match Setup::new(problem) {
            Ok(s) => s,
            Err(status) => return finish(Outcome::failed(status, stats), &term),
        };
        let goal = setup.goal;
        let end = iddfs(
            Node::new(setup.start, None),
            |n| setup.successors(n, true),
            |n| n.key() == goal,
            self.max_depth.unwrap_or(u32::MAX),
            &term,
            &mut stats,
        );
        finish(
            outcome(&setup, end, Quality::Optimal, self.max_depth, stats),
            &term,
        )
    }
}

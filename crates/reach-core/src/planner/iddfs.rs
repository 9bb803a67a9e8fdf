//! `iddfs`: depth-first iterative deepening, the paper's future work.

use super::search_setup::solve_uninformed;
use super::{Outcome, Planner, Problem, Termination};
use crate::search::iddfs;

/// Iterative deepening (Korf 1985) over configurations with a check against cycles on the
/// current path: fewest actions, memory linear in the depth, time exponential in it.
///
/// It prunes as the paper's tree does, never moving the same part twice in a row, but only
/// where that loses no plan: for every part without motion rules (`paper`), for the feet
/// under `strict`, whose body may need two translations in a row to get around what one
/// straight translation cannot pass. So its claims (optimal, no plan within the depth) hold
/// under every profile.
#[derive(Clone, Copy, Debug, Default)]
pub struct Iddfs {
    /// Deepest plan looked for; `None`: no limit but the budget.
    pub max_depth: Option<u32>,
}

impl Planner for Iddfs {
    fn name(&self) -> &'static str {
        "iddfs"
    }

    fn solve_with(&self, problem: &Problem, term: &Termination) -> Outcome {
        let depth = self.max_depth.unwrap_or(u32::MAX);
        solve_uninformed(problem, term, self.max_depth, |s, term, stats| {
            let start = s.start_node();
            iddfs(
                start,
                |n| s.successors(n),
                |n| s.is_goal(n),
                depth,
                term,
                stats,
            )
        })
    }
}

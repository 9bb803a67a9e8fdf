//! Step 1 of `auto`: the first plan.

use super::Auto;
use crate::planner::{Budget, GreedyRecover, Outcome, Planner, Problem, Termination};

impl Auto {
    /// greedy-recover's plan within the whole budget `outer` (not the early stop of the
    /// later phases), no expansion cap.
    pub(super) fn first_plan(&self, problem: &Problem, outer: &Termination) -> Outcome {
        let first = outer.narrowed(Budget {
            max_expansions: None,
            ..*outer.budget()
        });
        let gr = GreedyRecover {
            inflate: self.inflate,
            ..GreedyRecover::default()
        };
        gr.solve_with(problem, &first)
    }
}

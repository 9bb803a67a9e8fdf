//! `bfs`: breadth-first search over configurations with duplicate detection.

use super::search_setup::solve_uninformed;
use super::{Outcome, Planner, Problem, Termination};
use crate::search::bfs;

/// Breadth-first search with a visited set over packed configurations: fewest actions,
/// each configuration generated once. Memory grows with the number of reachable
/// configurations (34.7 M on `empty10`), so it is for small worlds.
#[derive(Clone, Copy, Debug, Default)]
pub struct Bfs;

impl Planner for Bfs {
    fn name(&self) -> &'static str {
        "bfs"
    }

    fn solve_with(&self, problem: &Problem, term: &Termination) -> Outcome {
        solve_uninformed(problem, term, None, |s, term, stats| {
            bfs(
                s.start_node(),
                |n| s.successors(n),
                |n| s.is_goal(n),
                term,
                stats,
            )
        })
    }
}

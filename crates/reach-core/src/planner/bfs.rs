//! `bfs`: breadth-first search over configurations with duplicate detection.

use super::exact::{finish, outcome, with_defaults, Setup};
use super::{Budget, Outcome, Planner, Problem, Quality, Stats, Termination};
use crate::exact::packing::Node;
use crate::search::bfs::bfs;

/// Breadth-first search with a visited set over packed configurations: fewest actions,
/// each configuration generated once. Memory grows with the number of reachable
/// configurations (34.7 M on `empty10`), so it is for small worlds.
#[derive(Clone, Copy, Debug, Default)]
pub struct Bfs;

impl Planner for Bfs {
    fn name(&self) -> &'static str {
        "bfs"
    }

    fn solve(&self, problem: &Problem, budget: &Budget) -> Outcome {
        let term = Termination::start(with_defaults(budget));
        let mut stats = Stats::default();
        let setup = match Setup::new(problem) {
            Ok(s) => s,
            Err(status) => return finish(Outcome::failed(status, stats), &term),
        };
        let (goal, skip) = (setup.goal, setup.skip_last_is_safe());
        let end = bfs(
            Node::new(setup.start, None),
            |n| setup.successors(n, skip),
            |n| n.key() == goal,
            &term,
            &mut stats,
        );
        finish(outcome(&setup, end, Quality::Optimal, None, stats), &term)
    }
}

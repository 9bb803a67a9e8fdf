//! `bfs-tree`: the paper's STRIPS decision tree as written.

use super::exact::{finish, outcome, with_defaults, Setup};
use super::{Budget, Outcome, Planner, Problem, Quality, Stats, Termination};
use crate::search::bfs_tree::bfs_tree;

/// Breadth-first over full configurations with no duplicate detection: an action moves one
/// part to any legal cell, never the part moved by the previous action, up to `max_depth`
/// actions. Kept to reproduce the paper's blow-up: the tree has about `b^d` nodes.
#[derive(Clone, Copy, Debug)]
pub struct BfsTree {
    /// Deepest plan looked for (the paper estimates depths 5 and 10).
    pub max_depth: u32,
}

impl Default for BfsTree {
    fn default() -> Self {
        Self { max_depth: 10 }
    }
}

impl Planner for BfsTree {
    fn name(&self) -> &'static str {
        "bfs-tree"
    }

    fn solve(&self, problem: &Problem, budget: &Budget) -> Outcome {
        let term = Termination::start(with_defaults(budget));
        let mut stats = Stats::default();
        let setup = match Setup::new(problem) {
            Ok(s) => s,
            Err(status) => return finish(Outcome::failed(status, stats), &term),
        };
        let goal = setup.goal;
        let end = bfs_tree(
            crate::exact::packing::Node::new(setup.start, None),
            |n| setup.successors(n, true),
            |n| n.key() == goal,
            self.max_depth,
            &term,
            &mut stats,
        );
        let o = outcome(&setup, end, Quality::Optimal, Some(self.max_depth), stats);
        finish(o, &term)
    }
}

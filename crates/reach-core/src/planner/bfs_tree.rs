//! `bfs-tree`: the paper's STRIPS decision tree.

use super::search_setup::solve_uninformed;
use super::{Outcome, Planner, Problem, Termination};
use crate::search::bfs_tree;

/// Breadth-first over full configurations with no duplicate detection: an action moves one
/// part to any legal cell, up to `max_depth` actions. Kept to reproduce the paper's blow-up:
/// the tree has about `b^d` nodes.
///
/// The paper's tree never moves the part moved by the previous action. That loses no plan
/// without motion rules (two moves of a part in a row are one move to the second's end), so
/// under `paper` this is the paper's tree exactly. Under `strict` the body may need two
/// translations in a row (the straight one can be blocked where a bent path is not), so
/// there only the feet are pruned so: the tree's answers (optimal, no plan within
/// `max_depth`) are true under every profile.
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

    fn solve_with(&self, problem: &Problem, term: &Termination) -> Outcome {
        let depth = self.max_depth;
        solve_uninformed(problem, term, Some(depth), |s, term, stats| {
            let start = s.start_node();
            bfs_tree(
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

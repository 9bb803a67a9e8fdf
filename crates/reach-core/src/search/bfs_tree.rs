//! Breadth-first tree search: no duplicate detection, a depth limit.

use super::layers::Layers;
use super::{drive, Progress, Search, SearchEnd};
use super::{Limit, Stats, Termination};

/// Breadth-first search of the tree of paths from `start` (the paper's STRIPS decision
/// tree): every path is a node of its own, nothing is recognised as seen before, so the tree
/// grows as `branching^depth`. Nodes at depth `max_depth` are not expanded. Returns a path
/// with the fewest edges; `Exhausted { complete: false }` when the depth limit cut the tree.
///
/// Any pruning (the paper's "never the same part twice in a row") belongs in `successors`,
/// which sees the node and may carry the last action in it.
///
/// ```
/// use reach_core::search::{Budget, Stats, Termination};
/// use reach_core::search::{bfs_tree, SearchEnd};
/// let term = Termination::start(Budget::default());
/// let mut stats = Stats::default();
/// // Without a visited set node 2 is reached twice (as 1 + 1 and as 1 * 2).
/// let end = bfs_tree(1u32, |&n| [n + 1, n * 2], |&n| n == 8, 3, &term, &mut stats);
/// assert_eq!(end, SearchEnd::Found(vec![1, 2, 4, 8]));
/// assert_eq!(stats.duplicates, 0);
/// let mut stats = Stats::default();
/// let end = bfs_tree(1u32, |&n| [n + 1, n * 2], |&n| n == 100, 3, &term, &mut stats);
/// assert_eq!(end, SearchEnd::Exhausted { complete: false });
/// assert_eq!(stats.expanded, 1 + 2 + 4);
/// ```
pub fn bfs_tree<N, FN, IN, FS>(
    start: N,
    successors: FN,
    success: FS,
    max_depth: u32,
    term: &Termination,
    stats: &mut Stats,
) -> SearchEnd<N>
where
    N: Clone,
    FN: FnMut(&N) -> IN,
    IN: IntoIterator<Item = N>,
    FS: FnMut(&N) -> bool,
{
    let mut search = BfsTree::new(start, successors, success, max_depth);
    drive(&mut search, term, stats)
}

/// The state machine behind [`bfs_tree`].
pub(crate) struct BfsTree<N, FN, FS> {
    layers: Layers<N>,
    max_depth: u32,
    cut: bool,
    successors: FN,
    success: FS,
}

impl<N: Clone, FN, FS> BfsTree<N, FN, FS> {
    /// A search from `start` to at most `max_depth` edges.
    pub(crate) fn new(start: N, successors: FN, success: FS, max_depth: u32) -> Self {
        Self {
            layers: Layers::new(start),
            max_depth,
            cut: false,
            successors,
            success,
        }
    }
}

impl<N, FN, IN, FS> Search for BfsTree<N, FN, FS>
where
    N: Clone,
    FN: FnMut(&N) -> IN,
    IN: IntoIterator<Item = N>,
    FS: FnMut(&N) -> bool,
{
    type Node = N;

    fn step(&mut self, stats: &mut Stats) -> Progress<N> {
        if let Some(found) = self.layers.test_start(&mut self.success, stats) {
            return found;
        }
        if !self.layers.next_node_exists() {
            return Progress::Exhausted {
                complete: !self.cut,
            };
        }
        if self.layers.depth() >= self.max_depth {
            // Every node left is at the depth limit: none is expanded.
            self.cut = true;
            return Progress::Exhausted { complete: false };
        }
        if self.layers.full() {
            return Progress::Stopped(Limit::Memory);
        }
        self.layers
            .expand(stats, &mut self.successors, &mut self.success, |_, _| true)
    }

    fn memory_bytes(&self) -> u64 {
        self.layers.memory_bytes()
    }

    fn lower_bound(&self) -> Option<u32> {
        self.layers.lower_bound()
    }
}

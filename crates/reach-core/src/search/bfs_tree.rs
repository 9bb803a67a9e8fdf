//! Breadth-first tree search: no duplicate detection, a depth limit.

use super::{drive, trace, vec_bytes, Progress, Search, SearchEnd, GROWTH_SLACK};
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
    nodes: Vec<N>,
    parents: Vec<u32>,
    head: usize,
    depth: u32,
    layer_end: usize,
    max_depth: u32,
    cut: bool,
    started: bool,
    successors: FN,
    success: FS,
}

impl<N, FN, FS> BfsTree<N, FN, FS> {
    /// A search from `start` to at most `max_depth` edges.
    pub(crate) fn new(start: N, successors: FN, success: FS, max_depth: u32) -> Self {
        Self {
            nodes: vec![start],
            parents: vec![0],
            head: 0,
            depth: 0,
            layer_end: 1,
            max_depth,
            cut: false,
            started: false,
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
        if !self.started {
            self.started = true;
            stats.peak_visited = stats.peak_visited.max(1);
            if (self.success)(&self.nodes[0]) {
                return Progress::Found(vec![self.nodes[0].clone()]);
            }
        }
        if self.head == self.layer_end {
            if self.head == self.nodes.len() {
                return Progress::Exhausted {
                    complete: !self.cut,
                };
            }
            self.depth += 1;
            self.layer_end = self.nodes.len();
        }
        if self.depth >= self.max_depth {
            // Every node left is at the depth limit: none is expanded.
            self.cut = true;
            return Progress::Exhausted { complete: false };
        }
        if self.nodes.len() >= u32::MAX as usize - GROWTH_SLACK {
            // Parents are indexed by u32; a memory budget stops the tree long before.
            return Progress::Stopped(Limit::Memory);
        }
        let idx = self.head;
        self.head += 1;
        stats.expanded += 1;
        stats.depth = stats.depth.max(self.depth);
        let node = self.nodes[idx].clone();
        for child in (self.successors)(&node) {
            stats.generated += 1;
            self.nodes.push(child);
            self.parents.push(idx as u32);
            if (self.success)(self.nodes.last().expect("just pushed")) {
                stats.peak_visited = stats.peak_visited.max(self.nodes.len() as u64);
                stats.depth = stats.depth.max(self.depth + 1);
                let last = (self.nodes.len() - 1) as u32;
                return Progress::Found(trace(
                    |i| self.nodes[i as usize].clone(),
                    |i| self.parents[i as usize],
                    last,
                ));
            }
        }
        stats.peak_visited = stats.peak_visited.max(self.nodes.len() as u64);
        Progress::Running
    }

    fn memory_bytes(&self) -> u64 {
        let len = self.nodes.len();
        vec_bytes(
            len,
            self.nodes.capacity(),
            std::mem::size_of::<N>(),
            GROWTH_SLACK,
        ) + vec_bytes(len, self.parents.capacity(), 4, GROWTH_SLACK)
    }

    fn lower_bound(&self) -> Option<u32> {
        Some(if self.started { self.depth + 1 } else { 0 })
    }
}

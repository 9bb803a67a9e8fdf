//! Breadth-first search with duplicate detection.

use super::GROWTH_SLACK;
use super::{drive, table_bytes, trace, vec_bytes, KeySet, Progress, Search, SearchEnd};
use super::{Limit, Stats, Termination};
use std::hash::Hash;

/// Breadth-first search from `start` for a node satisfying `success`, with a visited set:
/// each node is generated once. Returns a path with the fewest edges (goals are tested when
/// generated, which keeps that guarantee for unit edges). Stops when `term` says so.
///
/// Nodes are stored twice (a queue that doubles as the parent table, and the visited set),
/// so keep them small: the planners use a `u64` per configuration.
///
/// ```
/// use reach_core::search::{Budget, Stats, Termination};
/// use reach_core::search::{bfs, SearchEnd};
/// // Integers, edges n -> n+1 and n -> 2n; fewest edges from 1 to 10: 1 2 4 5 10.
/// let term = Termination::start(Budget::default());
/// let mut stats = Stats::default();
/// let end = bfs(1u64, |&n| [n + 1, 2 * n], |&n| n == 10, &term, &mut stats);
/// assert_eq!(end, SearchEnd::Found(vec![1, 2, 4, 5, 10]));
/// assert_eq!(stats.expanded, 6);
/// assert_eq!(stats.duplicates, 3);
/// ```
pub fn bfs<N, FN, IN, FS>(
    start: N,
    successors: FN,
    success: FS,
    term: &Termination,
    stats: &mut Stats,
) -> SearchEnd<N>
where
    N: Eq + Hash + Clone,
    FN: FnMut(&N) -> IN,
    IN: IntoIterator<Item = N>,
    FS: FnMut(&N) -> bool,
{
    let mut search = Bfs::new(start, successors, success);
    drive(&mut search, term, stats)
}

/// The state machine behind [`bfs`].
pub(crate) struct Bfs<N, FN, FS> {
    nodes: Vec<N>,
    parents: Vec<u32>,
    seen: KeySet<N>,
    head: usize,
    depth: u32,
    layer_end: usize,
    started: bool,
    successors: FN,
    success: FS,
}

impl<N: Eq + Hash + Clone, FN, FS> Bfs<N, FN, FS> {
    /// A search from `start`.
    pub(crate) fn new(start: N, successors: FN, success: FS) -> Self {
        let mut seen = KeySet::default();
        seen.insert(start.clone());
        Self {
            nodes: vec![start],
            parents: vec![0],
            seen,
            head: 0,
            depth: 0,
            layer_end: 1,
            started: false,
            successors,
            success,
        }
    }
}

impl<N, FN, IN, FS> Search for Bfs<N, FN, FS>
where
    N: Eq + Hash + Clone,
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
                return Progress::Exhausted { complete: true };
            }
            self.depth += 1;
            self.layer_end = self.nodes.len();
        }
        if self.nodes.len() >= u32::MAX as usize - GROWTH_SLACK {
            // The parent table is indexed by u32; a memory budget stops searches long before.
            return Progress::Stopped(Limit::Memory);
        }
        let idx = self.head;
        self.head += 1;
        stats.expanded += 1;
        stats.depth = stats.depth.max(self.depth);
        let node = self.nodes[idx].clone();
        for child in (self.successors)(&node) {
            stats.generated += 1;
            if !self.seen.insert(child.clone()) {
                stats.duplicates += 1;
                continue;
            }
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
        let n = std::mem::size_of::<N>();
        let len = self.nodes.len();
        vec_bytes(len, self.nodes.capacity(), n, GROWTH_SLACK)
            + vec_bytes(len, self.parents.capacity(), 4, GROWTH_SLACK)
            + table_bytes(self.seen.len(), self.seen.capacity(), n, GROWTH_SLACK)
    }

    /// Every node of depth `d` (the depth of the next node to expand) has been generated and
    /// tested, so a goal is at least `d + 1` edges away.
    fn lower_bound(&self) -> Option<u32> {
        Some(if self.started { self.depth + 1 } else { 0 })
    }
}

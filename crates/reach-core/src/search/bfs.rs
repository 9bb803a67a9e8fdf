//! Breadth-first search with duplicate detection.

use super::layers::Layers;
use super::GROWTH_SLACK;
use super::{drive, table_bytes, KeySet, Progress, Search, SearchEnd};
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
    layers: Layers<N>,
    seen: KeySet<N>,
    successors: FN,
    success: FS,
}

impl<N: Eq + Hash + Clone, FN, FS> Bfs<N, FN, FS> {
    /// A search from `start`.
    pub(crate) fn new(start: N, successors: FN, success: FS) -> Self {
        let mut seen = KeySet::default();
        seen.insert(start.clone());
        Self {
            layers: Layers::new(start),
            seen,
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
        if let Some(found) = self.layers.test_start(&mut self.success, stats) {
            return found;
        }
        if !self.layers.next_node_exists() {
            return Progress::Exhausted { complete: true };
        }
        if self.layers.full() {
            return Progress::Stopped(Limit::Memory);
        }
        let seen = &mut self.seen;
        self.layers.expand(
            stats,
            &mut self.successors,
            &mut self.success,
            |c, stats| {
                let fresh = seen.insert(c.clone());
                if !fresh {
                    stats.duplicates += 1;
                }
                fresh
            },
        )
    }

    fn memory_bytes(&self) -> u64 {
        let n = std::mem::size_of::<N>();
        self.layers.memory_bytes()
            + table_bytes(self.seen.len(), self.seen.capacity(), n, GROWTH_SLACK)
    }

    fn lower_bound(&self) -> Option<u32> {
        self.layers.lower_bound()
    }
}

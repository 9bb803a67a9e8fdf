//! Breadth-first search with duplicate detection.

use super::fibers::Fibers;
use super::layers::Layers;
use super::node_index::{Hashed, Keys};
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
    let mut successors = successors;
    let successors = move |n: &N, _: u8| successors(n);
    let mut search = Bfs::new(start, successors, success);
    drive(&mut search, term, stats)
}

/// The state machine behind [`bfs`]. `successors(n, skip)` may leave out the moves of the
/// fibers set in `skip` (bit `i` for `keys.fibers()[i]`): a node of the same fiber was
/// expanded no deeper, so they are all duplicates, and their goals were tested when that
/// node generated them (`search/fibers.rs`).
pub(crate) struct Bfs<N, FN, FS, K = Hashed> {
    layers: Layers<N>,
    seen: KeySet<N>,
    successors: FN,
    success: FS,
    keys: K,
    /// The least depth expanded per fiber (where `keys` names fibers).
    fibers: Fibers,
}

impl<N: Eq + Hash + Clone, FN, FS> Bfs<N, FN, FS> {
    /// A search from `start`, without fibers.
    pub(crate) fn new(start: N, successors: FN, success: FS) -> Self {
        Self::with_keys(start, successors, success, Hashed)
    }
}

impl<N: Eq + Hash + Clone, FN, FS, K: Keys<N>> Bfs<N, FN, FS, K> {
    /// A search from `start` with the fibers that `keys` names.
    pub(crate) fn with_keys(start: N, successors: FN, success: FS, keys: K) -> Self {
        let mut seen = KeySet::default();
        seen.insert(start.clone());
        let fibers = Fibers::new(keys.fibers());
        Self {
            layers: Layers::new(start),
            seen,
            successors,
            success,
            keys,
            fibers,
        }
    }
}

impl<N, FN, IN, FS, K> Search for Bfs<N, FN, FS, K>
where
    N: Eq + Hash + Clone,
    FN: FnMut(&N, u8) -> IN,
    IN: IntoIterator<Item = N>,
    FS: FnMut(&N) -> bool,
    K: Keys<N>,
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
        // Layers are expanded in order, so the depth never falls.
        let skip = if self.fibers.is_empty() {
            0
        } else {
            let key = self.keys.key(self.layers.peek());
            self.fibers.expand(key, u64::from(self.layers.depth()))
        };
        let seen = &mut self.seen;
        let successors = &mut self.successors;
        self.layers.expand(
            stats,
            |n: &N| successors(n, skip),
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
            + self.fibers.bytes()
    }

    fn lower_bound(&self) -> Option<u32> {
        self.layers.lower_bound()
    }
}

//! Search kernels: generic functions over `successors`, `heuristic` and `success` closures,
//! one algorithm per file (as the `pathfinding` crate lays them out), all driven by one
//! budgeted loop, `drive`, and stopped by one termination condition, [`Termination`].
//!
//! Each kernel is a state machine implementing `Search`: one `Search::step` is one node
//! expansion. `drive` asks the [`Termination`] before every step whether a limit of the
//! [`Budget`] (expansions, seconds, the caller's cancel flag, bytes held by the visited set
//! and open list together with the solve's other reserved memory) is exceeded, so every
//! search stops the same way, with the same statistics ([`Stats`]). The functions
//! [`bfs`], [`bfs_tree`], [`iddfs`], [`astar`] and [`best_first`] (one file each) build
//! the state machine and drive it.
//!
//! This is the lowest layer of the planners: it knows no configuration, rule or planner,
//! only nodes, closures and the termination condition (the planners re-export
//! [`Termination`], [`Budget`], [`Limit`] and [`Stats`]).
//!
//! Why not the `pathfinding` crate's own `bfs`, `iddfs` and `astar` for the configuration
//! search: they cannot be stopped by a budget (their `iddfs` loops forever when no plan
//! exists), they do not report the statistics the planners must report, and their visited
//! sets hold the full node plus an `IndexMap` slot per state. See `docs/search.md` for the
//! measurement. The body path ([`crate::guide`]) still uses `pathfinding::astar`, where none of
//! this matters.

pub(crate) mod astar;
pub(crate) mod bfs;
mod bfs_tree;
mod fibers;
mod iddfs;
mod layers;
mod node_index;
mod open_list;
mod stats;
mod termination;

pub use astar::{astar, best_first, best_first_costed, BestFirstOptions, Cost, DEAD_END};
pub use bfs::bfs;
pub use bfs_tree::bfs_tree;
/// The search's hash map: `rustc-hash`'s multiply-and-rotate hasher, for keys that are
/// already well spread integers (SipHash is several times slower here and its DoS
/// resistance buys nothing for keys the planner makes itself); no random seed.
pub(crate) type KeyMap<K, V> = rustc_hash::FxHashMap<K, V>;
/// The search's hash set (see [`KeyMap`]).
pub(crate) type KeySet<K> = rustc_hash::FxHashSet<K>;
pub use iddfs::iddfs;
pub(crate) use node_index::Keys;
pub use stats::Stats;
pub use termination::{Budget, Clock, Limit, Reservation, Termination};

/// What one step of a search did.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) enum Progress<N> {
    /// Still searching.
    Running,
    /// A path from the start to a node that satisfies `success`, both ends included.
    Found(Vec<N>),
    /// Nothing left to search.
    Exhausted {
        /// `true` when the whole reachable space was searched; `false` when some nodes were
        /// left unexpanded because of a depth limit or an upper bound.
        complete: bool,
    },
    /// The search cannot go on (its node indices would overflow).
    Stopped(Limit),
}

/// How a driven search ended.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum SearchEnd<N> {
    /// A path from the start to a goal node, both ends included.
    Found(Vec<N>),
    /// No goal is reachable (`complete`), or none within the depth limit (`!complete`).
    Exhausted {
        /// Whether the proof covers every depth.
        complete: bool,
    },
    /// A budget limit stopped the search.
    Stopped {
        /// The limit that was hit.
        limit: Limit,
        /// A lower bound on the number of edges of any path to a goal, when known.
        lower_bound: Option<u32>,
    },
}

/// A search as a state machine, one expansion per step.
pub(crate) trait Search {
    /// The node type.
    type Node;
    /// Expands one node (or finishes).
    fn step(&mut self, stats: &mut Stats) -> Progress<Self::Node>;
    /// Bytes held by the visited set and open list, counting a container that is about to
    /// grow at its grown size, so a limit is hit before the allocation rather than after.
    fn memory_bytes(&self) -> u64;
    /// A lower bound on the number of edges of any path to a goal, from what has been
    /// searched so far.
    fn lower_bound(&self) -> Option<u32> {
        None
    }
}

/// The one budgeted driver loop: steps `search` until it finds a goal, runs out of nodes, or
/// `term` says a limit is exceeded (checked before every step). `stats.peak_visited` and
/// `stats.seconds` are left to the kernels and the caller.
pub(crate) fn drive<S: Search>(
    search: &mut S,
    term: &Termination,
    stats: &mut Stats,
) -> SearchEnd<S::Node> {
    loop {
        if let Some(limit) = term.exceeded(stats.expanded, search.memory_bytes()) {
            return SearchEnd::Stopped {
                limit,
                lower_bound: search.lower_bound(),
            };
        }
        match search.step(stats) {
            Progress::Running => {}
            Progress::Found(path) => return SearchEnd::Found(path),
            Progress::Exhausted { complete } => return SearchEnd::Exhausted { complete },
            Progress::Stopped(limit) => {
                return SearchEnd::Stopped {
                    limit,
                    lower_bound: search.lower_bound(),
                }
            }
        }
    }
}

/// Bytes of a `Vec` of `cap` elements of `elem` bytes holding `len`, counted at twice its
/// capacity when fewer than `slack` more elements fit.
pub(crate) fn vec_bytes(len: usize, cap: usize, elem: usize, slack: usize) -> u64 {
    let cap = if len + slack > cap {
        (2 * cap).max(len + slack)
    } else {
        cap
    };
    (cap * elem) as u64
}

/// Bytes of a hash table of `item`-byte entries (`size_of` of the key, or of the key and
/// value tuple; hashbrown layout: one control byte per slot, 8 slots per 7 items). When fewer
/// than `slack` more items fit, the table is about to grow, and while it rehashes the old
/// table and the new one (twice the slots) are both held: both are counted then.
pub(crate) fn table_bytes(len: usize, cap: usize, item: usize, slack: usize) -> u64 {
    let slots = |cap: usize| (cap as u64 * 8 / 7) * (item as u64 + 1);
    if len + slack > cap {
        slots(cap) + slots((2 * cap).max(len + slack))
    } else {
        slots(cap)
    }
}

/// Most successors a kernel assumes one expansion adds, for the growth projection above.
pub(crate) const GROWTH_SLACK: usize = 4096;

/// Follows parent links from `idx` back to the root (whose parent is itself), `node(i)`
/// giving node `i`.
pub(crate) fn trace<N>(
    node: impl Fn(u32) -> N,
    parent: impl Fn(u32) -> u32,
    mut idx: u32,
) -> Vec<N> {
    let mut path = vec![node(idx)];
    while parent(idx) != idx {
        idx = parent(idx);
        path.push(node(idx));
    }
    path.reverse();
    path
}

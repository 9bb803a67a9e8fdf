//! Best-first search on unit-cost edges: A* and weighted A*.

use super::open_list::OpenList;
use super::GROWTH_SLACK;
use super::{drive, table_bytes, trace, vec_bytes, KeyMap, Progress, Search, SearchEnd};
use super::{Limit, Stats, Termination};
use std::collections::hash_map::Entry;
use std::hash::Hash;

/// The heuristic value that marks a node from which no goal can be reached: it is dropped.
pub const DEAD_END: u32 = u32::MAX;

/// Options of [`best_first`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BestFirstOptions {
    /// Weight `w` of the heuristic in `f = g + w * h` (1 is A*). Read to 1/1000.
    pub weight: f64,
    /// Only paths with fewer edges than this are wanted: nodes with `g + h >= bound` are
    /// dropped (the heuristic must be admissible for this to lose nothing).
    pub upper_bound: Option<u32>,
}

impl Default for BestFirstOptions {
    fn default() -> Self {
        Self {
            weight: 1.0,
            upper_bound: None,
        }
    }
}

/// A* from `start` to a node satisfying `success`, every edge costing 1. With an admissible
/// and consistent `heuristic` (a lower bound on the edges to a goal that drops by at most 1
/// along an edge; [`DEAD_END`] for nodes that cannot reach one) the path returned has the
/// fewest edges.
///
/// ```
/// use reach_core::search::{Budget, Stats, Termination};
/// use reach_core::search::{astar, SearchEnd};
/// // Moves on a line by +1, -1 or +3; to reach 10 from 0 takes 4 (3+3+3+1).
/// let term = Termination::start(Budget::default());
/// let mut stats = Stats::default();
/// let end = astar(
///     0i32,
///     |&n| [n + 1, n - 1, n + 3],
///     |&n| ((10 - n).max(0) as u32).div_ceil(3),
///     |&n| n == 10,
///     &term,
///     &mut stats,
/// );
/// let SearchEnd::Found(path) = end else { panic!() };
/// assert_eq!(path.len() - 1, 4);
/// assert_eq!(stats.expanded, 5);
/// ```
pub fn astar<N, FN, IN, FH, FS>(
    start: N,
    successors: FN,
    heuristic: FH,
    success: FS,
    term: &Termination,
    stats: &mut Stats,
) -> SearchEnd<N>
where
    N: Eq + Hash + Clone,
    FN: FnMut(&N) -> IN,
    IN: IntoIterator<Item = N>,
    FH: FnMut(&N) -> u32,
    FS: FnMut(&N) -> bool,
{
    let opts = BestFirstOptions::default();
    best_first(start, successors, heuristic, success, opts, term, stats)
}

/// Best-first search ordered by `f = g + w * h` (ties: larger `g` first, then the node
/// generated last), every edge costing 1, goals tested when expanded, no reopening of
/// expanded nodes. With `w = 1` this is [`astar`]; with `w > 1` and a consistent heuristic
/// the path has at most `w` times the fewest edges (weighted A* without reopening keeps the
/// bound for consistent heuristics; Likhachev et al., ARA*, 2003). `upper_bound` drops
/// every node that cannot lead to a shorter path than a known one (the planners seed it with
/// the greedy plan's length).
///
/// ```
/// use reach_core::search::{Budget, Stats, Termination};
/// use reach_core::search::{best_first, BestFirstOptions, SearchEnd};
/// let term = Termination::start(Budget::default());
/// let mut stats = Stats::default();
/// // Nothing shorter than 4 edges exists, so a bound of 4 leaves no path.
/// let opts = BestFirstOptions { weight: 2.0, upper_bound: Some(4) };
/// let h = |&n: &i32| ((10 - n).max(0) as u32).div_ceil(3);
/// let end = best_first(0i32, |&n| [n + 1, n + 3], h, |&n| n == 10, opts, &term, &mut stats);
/// assert_eq!(end, SearchEnd::Exhausted { complete: false });
/// ```
pub fn best_first<N, FN, IN, FH, FS>(
    start: N,
    successors: FN,
    heuristic: FH,
    success: FS,
    opts: BestFirstOptions,
    term: &Termination,
    stats: &mut Stats,
) -> SearchEnd<N>
where
    N: Eq + Hash + Clone,
    FN: FnMut(&N) -> IN,
    IN: IntoIterator<Item = N>,
    FH: FnMut(&N) -> u32,
    FS: FnMut(&N) -> bool,
{
    let mut search = BestFirst::new(start, successors, heuristic, success, opts);
    drive(&mut search, term, stats)
}

/// Per-node bookkeeping: parent index, path length so far, heuristic, expanded flag.
#[derive(Clone, Copy, Debug)]
struct Info {
    parent: u32,
    g: u32,
    h: u32,
    closed: bool,
}

/// The state machine behind [`best_first`].
pub(crate) struct BestFirst<N, FN, FH, FS> {
    nodes: Vec<N>,
    info: Vec<Info>,
    index: KeyMap<N, u32>,
    open: OpenList,
    weight_milli: u64,
    upper_bound: Option<u32>,
    pruned: bool,
    h_start: u32,
    best_f: u32,
    start: Option<N>,
    successors: FN,
    heuristic: FH,
    success: FS,
}

impl<N, FN, IN, FH, FS> BestFirst<N, FN, FH, FS>
where
    N: Eq + Hash + Clone,
    FN: FnMut(&N) -> IN,
    IN: IntoIterator<Item = N>,
    FH: FnMut(&N) -> u32,
{
    /// A search from `start`.
    pub(crate) fn new(
        start: N,
        successors: FN,
        mut heuristic: FH,
        success: FS,
        opts: BestFirstOptions,
    ) -> Self {
        let h_start = heuristic(&start);
        let weight_milli = (opts.weight.clamp(1.0, 1000.0) * 1000.0).round() as u64;
        Self {
            nodes: Vec::new(),
            info: Vec::new(),
            index: KeyMap::default(),
            open: OpenList::default(),
            weight_milli,
            upper_bound: opts.upper_bound,
            pruned: false,
            h_start,
            best_f: 0,
            start: Some(start),
            successors,
            heuristic,
            success,
        }
    }

    fn f(&self, g: u32, h: u32) -> u64 {
        1000 * u64::from(g) + self.weight_milli * u64::from(h)
    }

    fn admit(&mut self, g: u32, h: u32) -> bool {
        if h == DEAD_END {
            return false;
        }
        if self
            .upper_bound
            .is_some_and(|b| u64::from(g) + u64::from(h) >= u64::from(b))
        {
            self.pruned = true;
            return false;
        }
        true
    }

    fn push(&mut self, node: N, parent: Option<u32>, g: u32, h: u32) {
        let idx = self.nodes.len() as u32;
        self.nodes.push(node.clone());
        self.info.push(Info {
            parent: parent.unwrap_or(idx),
            g,
            h,
            closed: false,
        });
        self.index.insert(node, idx);
        self.open.push(self.f(g, h), g, idx);
    }
}

impl<N, FN, IN, FH, FS> Search for BestFirst<N, FN, FH, FS>
where
    N: Eq + Hash + Clone,
    FN: FnMut(&N) -> IN,
    IN: IntoIterator<Item = N>,
    FH: FnMut(&N) -> u32,
    FS: FnMut(&N) -> bool,
{
    type Node = N;

    fn step(&mut self, stats: &mut Stats) -> Progress<N> {
        if let Some(start) = self.start.take() {
            let h = self.h_start;
            if self.admit(0, h) {
                self.push(start, None, 0, h);
            }
        }
        let (idx, g) = loop {
            let Some((top_g, top_idx)) = self.open.pop() else {
                return Progress::Exhausted {
                    complete: !self.pruned,
                };
            };
            let info = &mut self.info[top_idx as usize];
            if info.closed || info.g != top_g {
                continue; // stale entry: the node was reached more cheaply since
            }
            info.closed = true;
            self.best_f = self.best_f.max(info.g + info.h);
            break (top_idx, info.g);
        };
        let node = self.nodes[idx as usize].clone();
        if (self.success)(&node) {
            return Progress::Found(trace(&self.nodes, |i| self.info[i as usize].parent, idx));
        }
        stats.expanded += 1;
        stats.depth = stats.depth.max(g);
        let g1 = g + 1;
        for child in (self.successors)(&node) {
            stats.generated += 1;
            let next = self.nodes.len() as u32;
            match self.index.entry(child.clone()) {
                Entry::Occupied(seen) => {
                    let seen = *seen.get();
                    let info = &mut self.info[seen as usize];
                    if info.closed || info.g <= g1 {
                        stats.duplicates += 1;
                        continue;
                    }
                    // A shorter way to a node still open: re-parent it and queue it again.
                    info.g = g1;
                    info.parent = idx;
                    let h = info.h;
                    self.nodes[seen as usize] = child;
                    let f = self.f(g1, h);
                    self.open.push(f, g1, seen);
                }
                Entry::Vacant(slot) => {
                    let h = (self.heuristic)(&child);
                    let bound = self.upper_bound;
                    if h == DEAD_END {
                        continue;
                    }
                    if bound.is_some_and(|b| u64::from(g1) + u64::from(h) >= u64::from(b)) {
                        self.pruned = true;
                        continue;
                    }
                    slot.insert(next);
                    self.nodes.push(child);
                    self.info.push(Info {
                        parent: idx,
                        g: g1,
                        h,
                        closed: false,
                    });
                    let f = 1000 * u64::from(g1) + self.weight_milli * u64::from(h);
                    self.open.push(f, g1, next);
                }
            }
        }
        stats.peak_visited = stats.peak_visited.max(self.nodes.len() as u64);
        if self.nodes.len() >= u32::MAX as usize - GROWTH_SLACK {
            // Node indices are u32; a memory budget stops searches long before.
            return Progress::Stopped(Limit::Memory);
        }
        Progress::Running
    }

    fn memory_bytes(&self) -> u64 {
        let n = std::mem::size_of::<N>();
        let len = self.nodes.len();
        vec_bytes(len, self.nodes.capacity(), n, GROWTH_SLACK)
            + vec_bytes(
                len,
                self.info.capacity(),
                std::mem::size_of::<Info>(),
                GROWTH_SLACK,
            )
            + table_bytes(
                self.index.len(),
                self.index.capacity(),
                std::mem::size_of::<(N, u32)>(),
                GROWTH_SLACK,
            )
            + self.open.bytes() * 2
    }

    /// With `w = 1` and a consistent heuristic, `f` never decreases along the expansion
    /// order, so the largest `f` expanded bounds every path to a goal from below; otherwise
    /// only `h(start)` is known.
    fn lower_bound(&self) -> Option<u32> {
        if self.h_start == DEAD_END {
            return None;
        }
        Some(if self.weight_milli == 1000 {
            self.best_f.max(self.h_start)
        } else {
            self.h_start
        })
    }
}

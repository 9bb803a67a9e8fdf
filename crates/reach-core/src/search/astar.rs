//! Best-first search: A* and weighted A*, on unit-cost edges ([`astar`], [`best_first`]) or
//! on whole-number edge costs from a closure ([`best_first_costed`]); one kernel for both.

use super::fibers::Fibers;
use super::node_index::{slot_g, Hashed, Keys, NodeIndex};
use super::open_list::OpenList;
use super::GROWTH_SLACK;
use super::{drive, trace, vec_bytes, Progress, Search, SearchEnd};
use super::{Limit, Stats, Termination};
use std::hash::Hash;

/// The heuristic value that marks a node from which no goal can be reached: it is dropped.
pub const DEAD_END: u32 = u32::MAX;

/// A path cost of the best-first kernel. Costs are whole numbers, so sums are exact and
/// independent of their order, and ties between paths are decided the same way on every
/// machine (floating-point sums of the same costs in another order may differ in the last
/// bit). `u32` counts edges; `u64` holds larger costs such as microseconds of execution
/// time.
pub trait Cost: Copy + Ord + Eq + Hash + std::fmt::Debug {
    /// No cost.
    const ZERO: Self;
    /// The heuristic value that marks a dead end (the type's maximum).
    const DEAD_END: Self;
    /// `self + other`, saturating at the maximum.
    fn plus(self, other: Self) -> Self;
    /// The value as `u64`, in the same order (`a < b` exactly when `a.to_u64() <
    /// b.to_u64()`: the visited set compares costs in this form).
    fn to_u64(self) -> u64;
    /// The cost of value `v`, saturating at the maximum.
    fn from_u64(v: u64) -> Self;
}

impl Cost for u32 {
    const ZERO: Self = 0;
    const DEAD_END: Self = u32::MAX;
    #[inline]
    fn plus(self, other: Self) -> Self {
        self.saturating_add(other)
    }
    #[inline]
    fn to_u64(self) -> u64 {
        u64::from(self)
    }
    #[inline]
    fn from_u64(v: u64) -> Self {
        u32::try_from(v).unwrap_or(u32::MAX)
    }
}

impl Cost for u64 {
    const ZERO: Self = 0;
    const DEAD_END: Self = u64::MAX;
    #[inline]
    fn plus(self, other: Self) -> Self {
        self.saturating_add(other)
    }
    #[inline]
    fn to_u64(self) -> u64 {
        self
    }
    #[inline]
    fn from_u64(v: u64) -> Self {
        v
    }
}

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
/// expanded nodes. Up to `w = 1.2` expansions are partial: an expansion at level `F`
/// stores only the new successors with `f <= F` and queues the node again at the least `f`
/// of the others (partial expansion A*), so successors above the `f` where the search ends
/// are never stored; `Stats::expanded` counts every expansion. With `w = 1` this is
/// [`astar`]; with `w > 1` and a consistent heuristic the path has at most `w` times the
/// fewest edges (weighted A* without reopening keeps the bound for consistent heuristics;
/// Likhachev et al., ARA*, 2003). `upper_bound` drops every node that cannot lead to a
/// shorter path than a known one (the planners seed it with the greedy plan's length).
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
    let mut successors = successors;
    let successors = move |n: &N, _: u8| successors(n);
    let mut search = BestFirst::new(start, successors, heuristic, success, opts, Hashed);
    drive(&mut search, term, stats)
}

/// [`best_first`] on edges whose costs come from `cost(parent, child)` (whole numbers of
/// type `C`, at least 0), ordered by `f = g + w * h` with `g` the path's cost and `h` the
/// heuristic in the same unit ([`Cost::DEAD_END`] for dead ends); nodes with
/// `g + h >= upper_bound` are dropped. With `weight` 1 and a consistent heuristic
/// (`h(n) <= cost(n, m) + h(m)`) the path returned has the least total cost; a node reached
/// more cheaply while still open is re-parented (expanded nodes are not reopened, which a
/// consistent heuristic makes unnecessary). `f` saturates at `u64::MAX` (costs above
/// about 1.8e16 at weight 1000, 1.8e19 at weight 1, are no longer told apart). With unit
/// costs this is [`best_first`], step for step.
///
/// ```
/// use reach_core::search::{Budget, Stats, Termination};
/// use reach_core::search::{best_first_costed, SearchEnd};
/// // +1 costs 5, +3 costs 20: reaching 6 from 0 is cheaper by six +1 (30) than two +3 (40).
/// let term = Termination::start(Budget::default());
/// let mut stats = Stats::default();
/// let cost = |&a: &i32, &b: &i32| if b - a == 1 { 5u64 } else { 20 };
/// let h = |&n: &i32| 5 * (6 - n).max(0) as u64; // +1 is the cheapest per unit of progress
/// let succ = |&n: &i32| [n + 1, n + 3];
/// let end = best_first_costed(0i32, succ, cost, h, |&n| n == 6, 1.0, None, &term, &mut stats);
/// let SearchEnd::Found(path) = end else { panic!() };
/// assert_eq!(path, [0, 1, 2, 3, 4, 5, 6]);
/// ```
#[allow(clippy::too_many_arguments)]
pub fn best_first_costed<N, C, FN, IN, FC, FH, FS>(
    start: N,
    successors: FN,
    cost: FC,
    heuristic: FH,
    success: FS,
    weight: f64,
    upper_bound: Option<C>,
    term: &Termination,
    stats: &mut Stats,
) -> SearchEnd<N>
where
    N: Eq + Hash + Clone,
    C: Cost,
    FN: FnMut(&N) -> IN,
    IN: IntoIterator<Item = N>,
    FC: FnMut(&N, &N) -> C,
    FH: FnMut(&N) -> C,
    FS: FnMut(&N) -> bool,
{
    let mut successors = successors;
    let successors = move |n: &N, _: u8| successors(n);
    let mut search = BestFirst::with_costs(
        start,
        successors,
        Exact(cost),
        heuristic,
        success,
        weight,
        upper_bound,
        Hashed,
    );
    drive(&mut search, term, stats)
}

/// Edge costs of the kernel: an estimate when an edge is generated, `(cost, exact)`, and
/// the exact cost when asked. An inexact estimate must be a lower bound of the exact cost;
/// the kernel asks for the exact cost only when the node is about to be expanded or two
/// ways to it must be compared (lazy evaluation: an edge whose end is never expanded is
/// never costed exactly).
pub(crate) trait EdgeCost<N, C> {
    /// `(cost, true)`, or `(lower bound, false)`.
    fn estimate(&mut self, from: &N, to: &N) -> (C, bool);
    /// The exact cost.
    fn exact(&mut self, from: &N, to: &N) -> C;
}

/// Every edge costs 1: the costs of [`best_first`].
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Unit;

impl<N> EdgeCost<N, u32> for Unit {
    #[inline]
    fn estimate(&mut self, _: &N, _: &N) -> (u32, bool) {
        (1, true)
    }
    #[inline]
    fn exact(&mut self, _: &N, _: &N) -> u32 {
        1
    }
}

/// Costs from one closure, always exact.
pub(crate) struct Exact<F>(pub F);

impl<N, C, F: FnMut(&N, &N) -> C> EdgeCost<N, C> for Exact<F> {
    #[inline]
    fn estimate(&mut self, a: &N, b: &N) -> (C, bool) {
        ((self.0)(a, b), true)
    }
    #[inline]
    fn exact(&mut self, a: &N, b: &N) -> C {
        (self.0)(a, b)
    }
}

/// Costs from an estimating closure and an exact one.
pub(crate) struct Lazy<FE, FX> {
    /// `(cost, true)` or `(lower bound, false)`.
    pub estimate: FE,
    /// The exact cost.
    pub exact: FX,
}

impl<N, C, FE, FX> EdgeCost<N, C> for Lazy<FE, FX>
where
    FE: FnMut(&N, &N) -> (C, bool),
    FX: FnMut(&N, &N) -> C,
{
    #[inline]
    fn estimate(&mut self, a: &N, b: &N) -> (C, bool) {
        (self.estimate)(a, b)
    }
    #[inline]
    fn exact(&mut self, a: &N, b: &N) -> C {
        (self.exact)(a, b)
    }
}

/// Per-node bookkeeping read when a node is met again and its index slot cannot decide
/// alone (see `search/node_index.rs`): the node, its parent index with
/// the expanded flag and whether `g` is only a lower bound (the last edge's cost not yet
/// exact), and the path cost so far. The node sits beside its bookkeeping so that a
/// duplicate costs one cache miss, not two; with `u32` costs and a packed configuration
/// 16 bytes, four to a cache line and never across two (24 bytes with the heuristic
/// inside, a quarter of them straddling a line). The heuristic, read when a node is
/// expanded or re-parented, not when it is met again, is kept apart.
#[derive(Clone, Copy, Debug)]
struct Info<N, C> {
    node: N,
    /// The parent's index times 4, plus [`CLOSED`] and [`LAZY`].
    link: u32,
    g: C,
}

/// Flag of [`Info::link`]: the node was expanded.
const CLOSED: u32 = 1;
/// Flag of [`Info::link`]: `g` is only a lower bound.
const LAZY: u32 = 2;
/// The largest weight (in thousandths) at which unit-cost expansions are partial.
const PARTIAL_MAX_WEIGHT_MILLI: u64 = 1200;

/// Node indices stay below this, so that a parent index fits [`Info::link`] beside its
/// flags.
const MAX_NODES: usize = 1 << 30;

impl<N, C> Info<N, C> {
    #[inline]
    fn new(node: N, parent: u32, g: C, lazy: bool) -> Self {
        let link = parent << 2 | if lazy { LAZY } else { 0 };
        Self { node, link, g }
    }

    #[inline]
    fn parent(&self) -> u32 {
        self.link >> 2
    }

    #[inline]
    fn closed(&self) -> bool {
        self.link & CLOSED != 0
    }

    #[inline]
    fn lazy(&self) -> bool {
        self.link & LAZY != 0
    }
}

/// The state machine behind [`best_first`] and [`best_first_costed`].
pub(crate) struct BestFirst<N, FN, FH, FS, C = u32, FC = Unit, K = Hashed> {
    info: Vec<Info<N, C>>,
    /// Each node's heuristic, by node index.
    hs: Vec<C>,
    /// The visited set, keyed by `keys`.
    index: NodeIndex,
    keys: K,
    /// One expansion's successors, their hashes, the nodes their first slots name, and
    /// the heuristic of those not yet seen (buffers kept from one expansion to the next).
    children: Vec<N>,
    hashes: Vec<u64>,
    guesses: Vec<u32>,
    /// Each successor's slot, or the empty slot where it would go.
    found: Vec<Result<usize, usize>>,
    fresh_h: Vec<C>,
    open: OpenList<C>,
    /// The least `g` expanded per fiber (with unit costs, where `keys` names fibers).
    fibers: Fibers,
    /// Whether expansions are partial (unit costs up to weight 1.2, see [`best_first`]):
    /// an expansion at level `F` stores the new successors with `f <= F` and queues the
    /// node again at the least `f` of the others.
    partial: bool,
    /// Under partial expansion, each node's fiber skips of its first expansion, by node
    /// index (its later expansions skip the same moves).
    skips: Vec<u8>,
    weight_milli: u64,
    upper_bound: Option<C>,
    /// Whether every edge costs 1, so that costs are edge counts (depth, lower bounds).
    unit: bool,
    pruned: bool,
    /// Whether an expanded node was later reached more cheaply (possible above weight 1 or
    /// with an inconsistent heuristic; it is not reopened).
    undercut: bool,
    h_start: C,
    best_f: C,
    start: Option<N>,
    successors: FN,
    cost: FC,
    heuristic: FH,
    success: FS,
}

impl<N, FN, IN, FH, FS, K> BestFirst<N, FN, FH, FS, u32, Unit, K>
where
    N: Eq + Hash + Clone,
    FN: FnMut(&N, u8) -> IN,
    IN: IntoIterator<Item = N>,
    FH: FnMut(&N) -> u32,
    K: Keys<N>,
{
    /// A search from `start`, every edge costing 1, its visited set keyed by `keys`;
    /// `successors(n, skip)` may leave out the moves of the fibers set in `skip` (bit `i`
    /// for `keys.fibers()[i]`), all duplicates then (`search/fibers.rs`).
    pub(crate) fn new(
        start: N,
        successors: FN,
        heuristic: FH,
        success: FS,
        opts: BestFirstOptions,
        keys: K,
    ) -> Self {
        let mut s = BestFirst::with_costs(
            start,
            successors,
            Unit,
            heuristic,
            success,
            opts.weight,
            opts.upper_bound,
            keys,
        );
        s.unit = true;
        s.fibers = Fibers::new(s.keys.fibers());
        // Up to weight 1.2 (A* and `auto`'s last restarts, where its proofs come from) the
        // layers of `f` are steep, so the successors above the last one are most of the
        // nodes and are never needed. The diving searches at 1.25 and above need the
        // successors left out soon, and each then costs its parent another expansion:
        // partial at every weight, `auto` under the Mars load lost plans it found
        // (rand-24005 41 to 75 actions at 1 s; docs/search.md, the pea round).
        s.partial = s.weight_milli <= PARTIAL_MAX_WEIGHT_MILLI;
        s
    }
}

impl<N, FN, IN, FH, FS, C, FC, K> BestFirst<N, FN, FH, FS, C, FC, K>
where
    N: Eq + Hash + Clone,
    FN: FnMut(&N, u8) -> IN,
    IN: IntoIterator<Item = N>,
    FH: FnMut(&N) -> C,
    FC: EdgeCost<N, C>,
    C: Cost,
    K: Keys<N>,
{
    /// A search from `start` with edge costs from `cost`, its visited set keyed by `keys`.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn with_costs(
        start: N,
        successors: FN,
        cost: FC,
        mut heuristic: FH,
        success: FS,
        weight: f64,
        upper_bound: Option<C>,
        keys: K,
    ) -> Self {
        let h_start = heuristic(&start);
        let weight_milli = (weight.clamp(1.0, 1000.0) * 1000.0).round() as u64;
        Self {
            info: Vec::new(),
            hs: Vec::new(),
            index: NodeIndex::new(keys.bits(), keys.identity()),
            keys,
            children: Vec::new(),
            hashes: Vec::new(),
            guesses: Vec::new(),
            found: Vec::new(),
            fresh_h: Vec::new(),
            open: OpenList::default(),
            fibers: Fibers::default(),
            partial: false,
            skips: Vec::new(),
            weight_milli,
            upper_bound,
            unit: false,
            pruned: false,
            undercut: false,
            h_start,
            best_f: C::ZERO,
            start: Some(start),
            successors,
            cost,
            heuristic,
            success,
        }
    }

    /// A lower bound on the cost of any path to a goal, in the search's own cost unit
    /// (edges, or microseconds of execution time): with `w = 1` and a consistent heuristic,
    /// `f` never decreases along the expansion order, so the largest `f` expanded bounds
    /// every path to a goal from below; otherwise only `h(start)` is known. `None` at a
    /// dead-end start.
    pub(crate) fn cost_lower_bound(&self) -> Option<C> {
        if self.h_start == C::DEAD_END {
            return None;
        }
        Some(if self.weight_milli == 1000 {
            self.best_f.max(self.h_start)
        } else {
            self.h_start
        })
    }

    /// The same search with every expansion whole (for tests that compare the two).
    #[cfg(test)]
    pub(crate) fn expand_fully(mut self) -> Self {
        self.partial = false;
        self
    }

    /// Every expanded node with its `g`, in the order of their records (for tests that
    /// compare two searches).
    #[cfg(test)]
    pub(crate) fn expanded(&self) -> Vec<(N, C)> {
        let closed = self.info.iter().filter(|i| i.closed());
        closed.map(|i| (i.node.clone(), i.g)).collect()
    }

    /// Whether an exhausted open list proves that no path to a goal costs less than the
    /// upper bound, at any weight: true unless an expanded node was reached more cheaply
    /// later. (Along a cheaper path every node is then generated with at most its cost on
    /// that path, so under the bound and an admissible heuristic it is admitted and
    /// expanded, and the goal at its end would have been found.)
    pub(crate) fn exhaustion_proves_bound(&self) -> bool {
        !self.undercut
    }

    /// `1000 g + 1000 w h`, exact for `u32` costs, saturating for larger ones.
    #[inline]
    fn f(&self, g: C, h: C) -> u64 {
        g.to_u64()
            .saturating_mul(1000)
            .saturating_add(self.weight_milli.saturating_mul(h.to_u64()))
    }

    /// Whether `g + h` reaches the upper bound (the node is dropped).
    #[inline]
    fn beyond_bound(&self, g: C, h: C) -> bool {
        self.upper_bound.is_some_and(|b| g.plus(h) >= b)
    }

    fn admit(&mut self, g: C, h: C) -> bool {
        if h == C::DEAD_END {
            return false;
        }
        if self.beyond_bound(g, h) {
            self.pruned = true;
            return false;
        }
        true
    }

    /// Makes room in the index for `more` nodes.
    fn reserve(&mut self, more: usize) {
        if !self.index.fits(more) {
            let (info, keys) = (&self.info, &self.keys);
            self.index.grow(more, |i| keys.key(&info[i as usize].node));
        }
    }

    /// Adds a node not seen before, with its hash, and queues it.
    fn push(&mut self, node: N, hash: u64, parent: u32, g: C, h: C, lazy: bool) {
        let info = &self.info;
        let Err(pos) = self.index.find(hash, |i| info[i as usize].node == node) else {
            unreachable!("pushed nodes are new")
        };
        self.push_at(pos, node, hash, parent, g, h, lazy);
    }

    /// [`push`](Self::push) at the empty slot `pos` the index's lookup of `node` gave.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn push_at(&mut self, pos: usize, node: N, hash: u64, parent: u32, g: C, h: C, lazy: bool) {
        let idx = self.info.len() as u32;
        self.index
            .insert_at(pos, hash, idx, slot_g(g.to_u64(), lazy));
        self.info.push(Info::new(node, parent, g, lazy));
        self.hs.push(h);
        if self.partial {
            self.skips.push(0);
        }
        self.open.push(self.f(g, h), g, idx);
    }
}

impl<N, FN, IN, FH, FS, C, FC, K> Search for BestFirst<N, FN, FH, FS, C, FC, K>
where
    N: Eq + Hash + Clone,
    FN: FnMut(&N, u8) -> IN,
    IN: IntoIterator<Item = N>,
    FH: FnMut(&N) -> C,
    FS: FnMut(&N) -> bool,
    FC: EdgeCost<N, C>,
    C: Cost,
    K: Keys<N>,
{
    type Node = N;

    fn step(&mut self, stats: &mut Stats) -> Progress<N> {
        if let Some(start) = self.start.take() {
            let h = self.h_start;
            if self.admit(C::ZERO, h) {
                self.reserve(1);
                let hash = self.index.mix(self.keys.key(&start));
                self.push(start, hash, 0, C::ZERO, h, false);
            }
        }
        let (idx, g, level, again) = loop {
            let Some((top_f, top_g, top_idx)) = self.open.pop() else {
                return Progress::Exhausted {
                    complete: !self.pruned,
                };
            };
            let info = &mut self.info[top_idx as usize];
            if info.closed() {
                // Queued again by a partial expansion at the least `f` it left out (above
                // its own `f`), or stale.
                let h = self.hs[top_idx as usize];
                if self.partial && info.g == top_g && top_f > self.f(top_g, h) {
                    if self.weight_milli == 1000 {
                        // Nothing below this level is left (`f` is `1000 (g + h)`).
                        self.best_f = self.best_f.max(C::from_u64(top_f / 1000));
                    }
                    break (top_idx, top_g, top_f, true);
                }
                continue;
            }
            if info.g != top_g {
                continue; // stale entry: the node was reached more cheaply since
            }
            if info.lazy() {
                // Cost the last edge exactly; if it costs more, queue the node again.
                info.link &= !LAZY;
                let p = info.parent() as usize;
                let (gp, h) = (self.info[p].g, self.hs[top_idx as usize]);
                let e = (self.cost).exact(&self.info[p].node, &self.info[top_idx as usize].node);
                let g = gp.plus(e);
                if g != top_g {
                    self.info[top_idx as usize].g = g;
                    let f = self.f(g, h);
                    self.open.push(f, g, top_idx);
                    continue;
                }
            }
            let info = &mut self.info[top_idx as usize];
            let h = self.hs[top_idx as usize];
            if self.upper_bound.is_some_and(|b| info.g.plus(h) >= b) {
                // Admitted on an estimate, over the bound at its exact cost: dropped (not
                // closed, so a cheaper way to it is still taken).
                self.pruned = true;
                continue;
            }
            info.link |= CLOSED;
            self.best_f = self.best_f.max(info.g.plus(h));
            let g = info.g;
            break (top_idx, g, self.f(g, h), false);
        };
        let node = self.info[idx as usize].node.clone();
        if !again && (self.success)(&node) {
            return Progress::Found(trace(
                |i| self.info[i as usize].node.clone(),
                |i| self.info[i as usize].parent(),
                idx,
            ));
        }
        stats.expanded += 1;
        if self.unit {
            stats.depth = stats.depth.max(g.to_u64() as u32);
        }
        let mut children = std::mem::take(&mut self.children);
        let mut hashes = std::mem::take(&mut self.hashes);
        let mut fresh_h = std::mem::take(&mut self.fresh_h);
        children.clear();
        // No fibers (skip 0) unless every edge costs 1 (`new`). A node expanded again
        // skips what it skipped the first time: the members of its fibers it relied on
        // then are still expanded (partially) at no larger `g`, and will be again.
        let skip = if again {
            self.skips[idx as usize]
        } else if self.fibers.is_empty() {
            0
        } else {
            self.fibers.expand(self.keys.key(&node), g.to_u64())
        };
        if self.partial {
            self.skips[idx as usize] = skip;
        }
        children.extend((self.successors)(&node, skip));
        self.reserve(children.len());
        stats.generated += children.len() as u64;
        // Under partial expansion, the heuristic first: a successor above the level is
        // left out without looking it up (where it was stored before at a larger `g`, this
        // node's next expansion, at or below its `f`, finds it and re-parents it before it
        // is expanded). Kept: those at or below the level, and those over the upper bound
        // while no node was dropped by it (so that `pruned` means what it did).
        let mut deferred = u64::MAX;
        fresh_h.clear();
        if self.partial {
            let mut kept = 0;
            for k in 0..children.len() {
                let h = (self.heuristic)(&children[k]);
                if h == C::DEAD_END {
                    continue;
                }
                let g1 = g.plus(C::from_u64(1));
                let (f1, beyond) = (self.f(g1, h), self.beyond_bound(g1, h));
                if beyond && self.pruned {
                    continue;
                }
                if f1 > level && !beyond {
                    deferred = deferred.min(f1);
                    continue;
                }
                children.swap(kept, k);
                fresh_h.push(h);
                kept += 1;
            }
            children.truncate(kept);
        }
        // Passes over all successors before they are handled one by one, so that the cache
        // misses of the large visited set overlap instead of queueing: read every
        // successor's first slot, then (only where slots cannot decide duplicates alone)
        // the node it names (clamped, without branches), then look every one up (now
        // mostly in cache), then evaluate the heuristic of those not seen. The handling
        // below is the same as one successor at a time. (Each pass a loop of few
        // instructions, so that many of its loads are in flight: the reorder buffer holds
        // a few hundred instructions, so a long loop body keeps few misses in flight.)
        hashes.clear();
        let (index, keys) = (&self.index, &self.keys);
        // The expanded node's slot too, marked expanded below (its duplicates are decided
        // there); its miss overlaps the successors'.
        let own = index.mix(keys.key(&node));
        let mut touched = index.first(own);
        // (`extend` over a zip or map of slices reserves once, so the index's fields stay
        // in registers: a `push` per item may reallocate and makes the compiler reload
        // them.)
        hashes.extend(children.iter().map(|c| {
            let h = index.mix(keys.key(c));
            touched ^= index.first(h);
            h
        }));
        // Where the slots decide duplicates alone (complete slots, small `g`), the records
        // are not read.
        if !(self.index.exact() && self.unit) {
            let mut guesses = std::mem::take(&mut self.guesses);
            guesses.clear();
            guesses.extend(hashes.iter().map(|&h| self.index.touch(h)));
            let last = self.info.len().saturating_sub(1);
            for &i in &guesses {
                touched ^= u64::from(self.info[(i as usize).min(last)].link);
            }
            self.guesses = guesses;
        }
        std::hint::black_box(touched);
        let Some(slot) = self.index.locate(own, idx) else {
            unreachable!("every stored node has a slot")
        };
        self.index.set_state(slot, true, slot_g(g.to_u64(), false));
        // Each successor is looked up once: a node seen stays at its index, and the empty
        // slot where a new one would go stays right unless an earlier successor of this
        // expansion took it (only that slot can change: the probe before it was full).
        let mut found = std::mem::take(&mut self.found);
        found.clear();
        let (index, info) = (&self.index, &self.info);
        found.extend(
            children
                .iter()
                .zip(&hashes)
                .map(|(c, &hash)| index.find(hash, |i| info[i as usize].node == *c)),
        );
        if !self.partial {
            let heuristic = &mut self.heuristic;
            fresh_h.extend(children.iter().zip(&found).map(|(c, f)| {
                if f.is_err() {
                    heuristic(c)
                } else {
                    C::ZERO
                }
            }));
        }
        for (k, child) in children.drain(..).enumerate() {
            let hash = hashes[k];
            let (c1, exact1) = self.cost.estimate(&node, &child);
            let mut g1 = g.plus(c1);
            let found = match found[k] {
                Err(pos) if !self.index.vacant(pos) => {
                    let info = &self.info;
                    self.index.find(hash, |i| info[i as usize].node == child)
                }
                f => f,
            };
            match found {
                Ok(pos) => {
                    let hit = self.index.hit(pos);
                    let seen = hit.idx();
                    if let Some(g_seen) = hit.g() {
                        // The slot decides most duplicates alone, as the record would below
                        // (the slot's `g` is exact and not lazy), without reading it.
                        let (closed, g1) = (hit.closed(), g1.to_u64());
                        if closed || g_seen <= g1 {
                            self.undercut |= closed && g1 < g_seen;
                            stats.duplicates += 1;
                            continue;
                        }
                    }
                    let info = &self.info[seen as usize];
                    let (closed, lazy, g_seen, parent) =
                        (info.closed(), info.lazy(), info.g, info.parent());
                    // The new way costs at least g1; the old one exactly g_seen unless lazy.
                    if closed || (!lazy && g_seen <= g1) {
                        // `g1` is at most the new way's cost: below `g`, it may be cheaper.
                        self.undercut |= closed && g1 < g_seen;
                        stats.duplicates += 1;
                        continue;
                    }
                    if !(exact1 && g1 < g_seen) {
                        // Two ways, one only bounded: cost both exactly, keep the cheaper.
                        let mut g0 = g_seen;
                        if lazy {
                            let p = parent as usize;
                            let e = (self.cost)
                                .exact(&self.info[p].node, &self.info[seen as usize].node);
                            g0 = self.info[p].g.plus(e);
                            self.index.set_state(pos, false, slot_g(g0.to_u64(), false));
                            let slot = &mut self.info[seen as usize];
                            slot.link &= !LAZY;
                            if g0 != slot.g {
                                slot.g = g0;
                                let f = self.f(g0, self.hs[seen as usize]);
                                self.open.push(f, g0, seen);
                            }
                        }
                        if !exact1 {
                            g1 = g.plus((self.cost).exact(&node, &child));
                        }
                        if g0 <= g1 {
                            stats.duplicates += 1;
                            continue;
                        }
                    }
                    // A cheaper way to a node still open: re-parent it and queue it again.
                    self.info[seen as usize] = Info::new(child, idx, g1, false);
                    self.index.set_state(pos, false, slot_g(g1.to_u64(), false));
                    let f = self.f(g1, self.hs[seen as usize]);
                    self.open.push(f, g1, seen);
                }
                Err(pos) => {
                    // Looked up as fresh above (a successor listed twice is found the
                    // second time), so its heuristic is known.
                    let h = fresh_h[k];
                    if h == C::DEAD_END {
                        continue;
                    }
                    let bound = self.upper_bound;
                    if bound.is_some_and(|b| g1.plus(h) >= b) {
                        self.pruned = true;
                        continue;
                    }
                    let f1 = self.f(g1, h);
                    if self.partial && f1 > level {
                        deferred = deferred.min(f1);
                        continue;
                    }
                    self.push_at(pos, child, hash, idx, g1, h, !exact1);
                }
            }
        }
        if deferred != u64::MAX {
            self.open.push(deferred, g, idx);
        }
        self.children = children;
        self.hashes = hashes;
        self.found = found;
        self.fresh_h = fresh_h;
        stats.peak_visited = stats.peak_visited.max(self.info.len() as u64);
        if self.info.len() >= MAX_NODES - GROWTH_SLACK {
            // Node indices fit 30 bits; a memory budget stops searches long before.
            return Progress::Stopped(Limit::Memory);
        }
        Progress::Running
    }

    fn memory_bytes(&self) -> u64 {
        let len = self.info.len();
        let item = std::mem::size_of::<Info<N, C>>();
        vec_bytes(len, self.info.capacity(), item, GROWTH_SLACK)
            + vec_bytes(
                len,
                self.hs.capacity(),
                std::mem::size_of::<C>(),
                GROWTH_SLACK,
            )
            + self.index.bytes(GROWTH_SLACK)
            + self.open.bytes() * 2
            + self.fibers.bytes()
            + vec_bytes(len, self.skips.capacity(), 1, GROWTH_SLACK)
    }

    /// With `w = 1` and a consistent heuristic, `f` never decreases along the expansion
    /// order, so the largest `f` expanded bounds every path to a goal from below; otherwise
    /// only `h(start)` is known. A bound on edges, so only for unit costs.
    fn lower_bound(&self) -> Option<u32> {
        if !self.unit {
            return None;
        }
        u32::try_from(self.cost_lower_bound()?.to_u64()).ok()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::search::{Budget, Termination};

    /// 0 -> a(1) -> b(2) -> c(3) -> goal(4), and the shortcut 0 -> x(5) -> c: the goal is 3
    /// edges away. `h` is admissible (x is 2 from the goal), so at weight 5 the long branch
    /// closes c first (at g 3) and x reaches it more cheaply afterwards.
    fn search(weight: f64, upper_bound: u32) -> (SearchEnd<u32>, bool) {
        let succ = |&n: &u32, _: u8| match n {
            0 => vec![1, 5],
            1 => vec![2],
            2 => vec![3],
            3 => vec![4],
            5 => vec![3],
            _ => vec![],
        };
        let h = |&n: &u32| u32::from(n == 5) * 2;
        let opts = BestFirstOptions {
            weight,
            upper_bound: Some(upper_bound),
        };
        let mut s = BestFirst::new(0u32, succ, h, |&n: &u32| n == 4, opts, Hashed);
        let term = Termination::start(Budget::default());
        let end = drive(&mut s, &term, &mut Stats::default());
        (end, s.exhaustion_proves_bound())
    }

    #[test]
    fn an_exhaustion_after_an_undercut_proves_nothing() {
        // Under the bound 4 the 3-edge path exists; weight 5 misses it and says so.
        let (end, proves) = search(5.0, 4);
        assert_eq!(end, SearchEnd::Exhausted { complete: false });
        assert!(!proves);
        // Weight 1 is no cure: h is inconsistent at x (2 > 1 + h(c)), the tie at f 3 goes
        // to c (the larger g), and x undercuts it again.
        let (end, proves) = search(1.0, 4);
        assert_eq!(end, SearchEnd::Exhausted { complete: false });
        assert!(!proves);
    }

    /// Nodes keyed by themselves: the index decides duplicates in its slots.
    struct Ids;

    impl Keys<u64> for Ids {
        fn key(&self, n: &u64) -> u64 {
            *n
        }
        fn bits(&self) -> u32 {
            18
        }
        fn identity(&self) -> bool {
            true
        }
    }

    /// The end and counts of a search of a scrambled graph on `2^18` nodes, keyed by
    /// `keys`: unit costs, or costs 1 to 200 estimated lazily as 1 (so that `g` outgrows
    /// the slot and lazy nodes are re-costed), at weight 1 or 3 (nodes reached more
    /// cheaply after their expansion).
    fn scrambled<K: Keys<u64>>(keys: K, costed: bool, weight: f64) -> (SearchEnd<u64>, Stats) {
        const M: u64 = 1 << 18;
        let succ = |&n: &u64, _: u8| {
            [
                (n * 3 + 1) % M,
                (n * 7 + 5) % M,
                n ^ 1,
                (n + 1000) % M,
                n / 2,
            ]
        };
        let h = |&n: &u64| u32::from(n % 3 == 0);
        let goal = |&n: &u64| n == 200_001;
        let term = Termination::start(Budget::default());
        let mut stats = Stats::default();
        let end = if costed {
            let cost = |a: &u64, b: &u64| 1 + (a ^ b) % 200;
            let costs = Lazy {
                estimate: |a: &u64, b: &u64| {
                    if (a + b).is_multiple_of(2) {
                        (1, false)
                    } else {
                        (cost(a, b), true)
                    }
                },
                exact: cost,
            };
            let h = |n: &u64| u64::from(h(n));
            let mut s = BestFirst::with_costs(1u64, succ, costs, h, goal, weight, None, keys);
            drive(&mut s, &term, &mut stats)
        } else {
            let opts = BestFirstOptions {
                weight,
                upper_bound: None,
            };
            let mut s = BestFirst::new(1u64, succ, h, goal, opts, keys);
            drive(&mut s, &term, &mut stats)
        };
        stats.seconds = 0.0;
        (end, stats)
    }

    #[test]
    fn partial_expansion_keeps_the_cost_and_stores_fewer_nodes() {
        const M: u64 = 1 << 14;
        let succ = |&n: &u64, _: u8| [(n * 3 + 1) % M, (n * 7 + 5) % M, n ^ 1, n / 2];
        // Consistent: 0 or 1, and every edge costs 1.
        let h = |&n: &u64| u32::from(n % 3 == 0);
        let opts = BestFirstOptions::default();
        let term = Termination::start(Budget::default());
        let mut stored = (0, 0);
        for goal in [2_001u64, 9_999, 12_345, 16_000] {
            let run = |partial: bool| {
                let mut s = BestFirst::new(1u64, succ, h, |&n: &u64| n == goal, opts, Ids);
                if !partial {
                    s = s.expand_fully();
                }
                let mut stats = Stats::default();
                let end = drive(&mut s, &term, &mut stats);
                (end, stats, s.cost_lower_bound())
            };
            let (end, stats, bound) = run(true);
            let (end0, stats0, bound0) = run(false);
            let (SearchEnd::Found(p), SearchEnd::Found(p0)) = (&end, &end0) else {
                panic!("{end:?} {end0:?}")
            };
            assert_eq!(p.len(), p0.len(), "goal {goal}");
            assert_eq!(bound, bound0);
            // Nodes may be expanded again, so expansions can only grow.
            assert!(stats.expanded >= stats0.expanded);
            assert!(stats.peak_visited <= stats0.peak_visited);
            stored.0 += stats.peak_visited;
            stored.1 += stats0.peak_visited;
        }
        assert!(stored.0 * 4 < stored.1 * 3, "{stored:?}");
        // An upper bound with no path under it: both exhaust, neither complete.
        let opts = BestFirstOptions {
            weight: 1.0,
            upper_bound: Some(3),
        };
        for partial in [true, false] {
            let mut s = BestFirst::new(1u64, succ, h, |&n: &u64| n == 16_000, opts, Ids);
            if !partial {
                s = s.expand_fully();
            }
            let end = drive(&mut s, &term, &mut Stats::default());
            assert_eq!(end, SearchEnd::Exhausted { complete: false });
            assert!(s.exhaustion_proves_bound());
        }
    }

    #[test]
    fn slots_that_decide_duplicates_alone_change_no_step() {
        for (costed, weight) in [(false, 1.0), (false, 3.0), (true, 1.0), (true, 3.0)] {
            let (end, stats) = scrambled(Ids, costed, weight);
            assert!(matches!(end, SearchEnd::Found(_)));
            assert!(stats.duplicates > stats.expanded, "{stats:?}");
            assert_eq!((end, stats), scrambled(Hashed, costed, weight));
        }
    }

    #[test]
    fn an_exhaustion_without_an_undercut_proves_the_bound() {
        // Nothing is shorter than 3: weight 5 under the bound 3 empties its list, and with
        // no expanded node reached more cheaply that is a proof.
        let (end, proves) = search(5.0, 3);
        assert_eq!(end, SearchEnd::Exhausted { complete: false });
        assert!(proves);
    }
}

//! Depth-first iterative deepening (Korf 1985): memory linear in the depth.

use super::{drive, vec_bytes, Progress, Search, SearchEnd};
use super::{Stats, Termination};

/// Iterative-deepening depth-first search from `start` for a node satisfying `success`:
/// depth-first searches to depth 1, 2, ... `max_depth`, each from scratch. Holds only the
/// current path and the successors of its nodes, so memory grows linearly with depth; a node
/// already on the current path is not revisited (cycle check), nothing else is remembered.
/// Returns a path with the fewest edges.
///
/// Unlike `pathfinding::directed::iddfs::iddfs`, it stops: at `max_depth`
/// (`Exhausted { complete: false }`), when an iteration cuts nothing off
/// (`Exhausted { complete: true }`: no goal is reachable), or when `term` says so.
///
/// ```
/// use reach_core::search::{Budget, Stats, Termination};
/// use reach_core::search::{iddfs, SearchEnd};
/// let term = Termination::start(Budget::default());
/// let mut stats = Stats::default();
/// let end = iddfs(1u64, |&n| vec![n + 1, 2 * n], |&n| n == 10, 20, &term, &mut stats);
/// assert_eq!(end, SearchEnd::Found(vec![1, 2, 4, 5, 10]));
/// // A finite graph without the goal: proved after the iteration that cuts nothing.
/// let mut stats = Stats::default();
/// let end = iddfs(0u8, |&n| if n < 3 { vec![n + 1] } else { vec![] }, |&n| n == 9, 20, &term, &mut stats);
/// assert_eq!(end, SearchEnd::Exhausted { complete: true });
/// ```
pub fn iddfs<N, FN, IN, FS>(
    start: N,
    successors: FN,
    success: FS,
    max_depth: u32,
    term: &Termination,
    stats: &mut Stats,
) -> SearchEnd<N>
where
    N: Eq + Clone,
    FN: FnMut(&N) -> IN,
    IN: IntoIterator<Item = N>,
    FS: FnMut(&N) -> bool,
{
    let mut search = Iddfs::new(start, successors, success, max_depth);
    drive(&mut search, term, stats)
}

/// One frame of the depth-first stack: the children of `path[depth]` are
/// `children[start..end]`, and `next` is the next one to try.
#[derive(Clone, Copy, Debug)]
struct Frame {
    start: usize,
    end: usize,
    next: usize,
}

/// The state machine behind [`iddfs`].
pub(crate) struct Iddfs<N, FN, FS> {
    start: N,
    path: Vec<N>,
    frames: Vec<Frame>,
    children: Vec<N>,
    limit: u32,
    max_depth: u32,
    cut: bool,
    started: bool,
    successors: FN,
    success: FS,
}

impl<N: Clone, FN, FS> Iddfs<N, FN, FS> {
    /// A search from `start` to at most `max_depth` edges.
    pub(crate) fn new(start: N, successors: FN, success: FS, max_depth: u32) -> Self {
        Self {
            start,
            path: Vec::new(),
            frames: Vec::new(),
            children: Vec::new(),
            limit: 0,
            max_depth,
            cut: false,
            started: false,
            successors,
            success,
        }
    }
}

impl<N, FN, IN, FS> Iddfs<N, FN, FS>
where
    N: Eq + Clone,
    FN: FnMut(&N) -> IN,
    IN: IntoIterator<Item = N>,
{
    /// Pushes `node` on the path and generates its children (one expansion).
    fn expand(&mut self, node: N, stats: &mut Stats) {
        stats.expanded += 1;
        stats.depth = stats.depth.max(self.path.len() as u32);
        let start = self.children.len();
        for child in (self.successors)(&node) {
            stats.generated += 1;
            if child == node || self.path.contains(&child) {
                stats.duplicates += 1;
                continue;
            }
            self.children.push(child);
        }
        let end = self.children.len();
        self.path.push(node);
        self.frames.push(Frame {
            start,
            end,
            next: start,
        });
        let held = (self.path.len() + self.children.len()) as u64;
        stats.peak_visited = stats.peak_visited.max(held);
    }
}

impl<N, FN, IN, FS> Search for Iddfs<N, FN, FS>
where
    N: Eq + Clone,
    FN: FnMut(&N) -> IN,
    IN: IntoIterator<Item = N>,
    FS: FnMut(&N) -> bool,
{
    type Node = N;

    fn step(&mut self, stats: &mut Stats) -> Progress<N> {
        if !self.started {
            self.started = true;
            if (self.success)(&self.start) {
                return Progress::Found(vec![self.start.clone()]);
            }
        }
        loop {
            let Some(top) = self.frames.last_mut() else {
                // Start the next iteration, or stop.
                if self.limit > 0 && !self.cut {
                    return Progress::Exhausted { complete: true };
                }
                if self.limit >= self.max_depth {
                    return Progress::Exhausted { complete: false };
                }
                self.limit += 1;
                self.cut = false;
                let start = self.start.clone();
                self.expand(start, stats);
                return Progress::Running;
            };
            if top.next == top.end {
                let start = top.start;
                self.frames.pop();
                self.path.pop();
                self.children.truncate(start);
                continue;
            }
            let child = self.children[top.next].clone();
            top.next += 1;
            if (self.success)(&child) {
                let mut path = self.path.clone();
                path.push(child);
                return Progress::Found(path);
            }
            if (self.path.len() as u32) < self.limit {
                self.expand(child, stats);
                return Progress::Running;
            }
            // The child sits at the depth limit: it is tested, not expanded.
            self.cut = true;
        }
    }

    fn memory_bytes(&self) -> u64 {
        let n = std::mem::size_of::<N>();
        vec_bytes(self.path.len(), self.path.capacity(), n, 0)
            + vec_bytes(self.children.len(), self.children.capacity(), n, 0)
            + vec_bytes(self.frames.len(), self.frames.capacity(), 24, 0)
    }

    /// The iteration to depth `limit` is running, so no goal lies within `limit - 1`.
    fn lower_bound(&self) -> Option<u32> {
        Some(self.limit.max(u32::from(self.started)))
    }
}

//! The breadth-first queue of [`bfs`](super::bfs) and [`bfs_tree`](super::bfs_tree): nodes
//! in the order they were generated, which doubles as the parent table, read layer by
//! layer.

use super::{trace, vec_bytes, Progress, Stats, GROWTH_SLACK};

/// Nodes in generation order with their parents' indices, and where the search stands in
/// them: the next node to expand, its depth and where its layer ends.
pub(crate) struct Layers<N> {
    nodes: Vec<N>,
    parents: Vec<u32>,
    head: usize,
    depth: u32,
    layer_end: usize,
    started: bool,
}

impl<N: Clone> Layers<N> {
    /// The queue holding `start` alone.
    pub(crate) fn new(start: N) -> Self {
        Self {
            nodes: vec![start],
            parents: vec![0],
            head: 0,
            depth: 0,
            layer_end: 1,
            started: false,
        }
    }

    /// At the first step only: tests the start itself (`Some(found)` when it succeeds).
    pub(crate) fn test_start(
        &mut self,
        success: &mut impl FnMut(&N) -> bool,
        stats: &mut Stats,
    ) -> Option<Progress<N>> {
        if self.started {
            return None;
        }
        self.started = true;
        stats.peak_visited = stats.peak_visited.max(1);
        success(&self.nodes[0]).then(|| Progress::Found(vec![self.nodes[0].clone()]))
    }

    /// Moves on to the next layer when this one is expanded; `false` when no node is left.
    pub(crate) fn next_node_exists(&mut self) -> bool {
        if self.head == self.layer_end {
            if self.head == self.nodes.len() {
                return false;
            }
            self.depth += 1;
            self.layer_end = self.nodes.len();
        }
        true
    }

    /// The next node to expand (after [`next_node_exists`](Self::next_node_exists)).
    pub(crate) fn peek(&self) -> &N {
        &self.nodes[self.head]
    }

    /// The depth of the next node to expand.
    pub(crate) fn depth(&self) -> u32 {
        self.depth
    }

    /// Whether the parent table, indexed by `u32`, is full (a memory budget stops searches
    /// long before).
    pub(crate) fn full(&self) -> bool {
        self.nodes.len() >= u32::MAX as usize - GROWTH_SLACK
    }

    /// Expands the next node: queues each successor that `keep` admits (it counts what it
    /// drops) and returns the path to the first that satisfies `success`.
    pub(crate) fn expand<I: IntoIterator<Item = N>>(
        &mut self,
        stats: &mut Stats,
        successors: impl FnOnce(&N) -> I,
        success: &mut impl FnMut(&N) -> bool,
        mut keep: impl FnMut(&N, &mut Stats) -> bool,
    ) -> Progress<N> {
        let idx = self.head;
        self.head += 1;
        stats.expanded += 1;
        stats.depth = stats.depth.max(self.depth);
        let node = self.nodes[idx].clone();
        for child in successors(&node) {
            stats.generated += 1;
            if !keep(&child, stats) {
                continue;
            }
            self.nodes.push(child);
            self.parents.push(idx as u32);
            if success(self.nodes.last().expect("just pushed")) {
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

    /// Bytes of the nodes and the parent table.
    pub(crate) fn memory_bytes(&self) -> u64 {
        let len = self.nodes.len();
        vec_bytes(
            len,
            self.nodes.capacity(),
            std::mem::size_of::<N>(),
            GROWTH_SLACK,
        ) + vec_bytes(len, self.parents.capacity(), 4, GROWTH_SLACK)
    }

    /// Every node of depth `d` (the depth of the next node to expand) has been generated and
    /// tested, so a goal is at least `d + 1` edges away.
    pub(crate) fn lower_bound(&self) -> Option<u32> {
        Some(if self.started { self.depth + 1 } else { 0 })
    }
}

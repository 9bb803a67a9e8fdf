//! The open list of best-first search: buckets by `(f, g)`.

use std::cmp::Reverse;
use std::collections::BTreeMap;

/// Node indices bucketed by priority `f` (smallest first), then `g` (largest first), last
/// in first out within a bucket. Searches here have few distinct `(f, g)` pairs and
/// millions of entries, so a map of stacks is smaller (4 bytes an entry) and faster than a
/// binary heap (16 bytes an entry, `log n` cache misses a pop). `G` is the cost type of
/// `g`: `u32` edges for unit costs, `u64` microseconds for execution time (many more
/// distinct values, so more buckets, each still a stack).
#[derive(Clone, Debug)]
pub struct OpenList<G = u32> {
    buckets: BTreeMap<(u64, Reverse<G>), Vec<u32>>,
    len: usize,
    cap: usize,
}

impl<G> Default for OpenList<G> {
    fn default() -> Self {
        Self {
            buckets: BTreeMap::new(),
            len: 0,
            cap: 0,
        }
    }
}

impl<G: Ord + Copy> OpenList<G> {
    /// Queues node `idx` with priority `f` and path cost `g`.
    pub fn push(&mut self, f: u64, g: G, idx: u32) {
        let b = self.buckets.entry((f, Reverse(g))).or_default();
        let before = b.capacity();
        b.push(idx);
        self.cap += b.capacity() - before;
        self.len += 1;
    }

    /// The first entry: `(g, idx)`.
    pub fn pop(&mut self) -> Option<(G, u32)> {
        let mut first = self.buckets.first_entry()?;
        let g = first.key().1 .0;
        let idx = first.get_mut().pop().expect("buckets are never left empty");
        if first.get().is_empty() {
            self.cap -= first.get().capacity();
            first.remove();
        }
        self.len -= 1;
        Some((g, idx))
    }

    /// Whether nothing is queued.
    #[cfg(test)]
    fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Bytes held (entry slots plus bucket overhead).
    pub fn bytes(&self) -> u64 {
        (self.cap * 4 + self.buckets.len() * 64) as u64
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn order_is_f_then_deeper_then_newest() {
        let mut o: OpenList = OpenList::default();
        o.push(5, 1, 10);
        o.push(4, 1, 11);
        o.push(4, 2, 12);
        o.push(4, 2, 13);
        let order: Vec<u32> = std::iter::from_fn(|| o.pop().map(|p| p.1)).collect();
        assert_eq!(order, [13, 12, 11, 10]);
        assert!(o.is_empty());
    }
}

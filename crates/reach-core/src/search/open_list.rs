//! The open list of best-first search: buckets by `(f, g)`.

use std::cmp::Reverse;
use std::collections::BTreeMap;
use std::hash::Hash;

/// Node indices bucketed by priority `f` (smallest first), then `g` (largest first), last
/// in first out within a bucket. Searches here have few distinct `(f, g)` pairs and
/// millions of entries, so a map of stacks is smaller (4 bytes an entry) and faster than a
/// binary heap (16 bytes an entry, `log n` cache misses a pop). `G` is the cost type of
/// `g`: `u32` edges for unit costs, `u64` microseconds for execution time (many more
/// distinct values, so more buckets, each still a stack).
///
/// The ordered map is walked only when a bucket is opened or emptied; a push finds its
/// bucket by one hash lookup (a search pushes a few dozen nodes an expansion into a handful
/// of buckets, and a walk of the ordered map cost about 180 instructions a push), or none
/// when it goes where the push before it went (most of one expansion's successors share
/// their `(f, g)`).
#[derive(Clone, Debug)]
pub struct OpenList<G = u32> {
    /// The non-empty buckets in pop order, each with its slot in `stacks`.
    order: BTreeMap<(u64, Reverse<G>), usize>,
    /// The slot of each non-empty bucket.
    slots: rustc_hash::FxHashMap<(u64, G), usize>,
    stacks: Vec<Vec<u32>>,
    /// Slots of emptied buckets, reused first.
    spare: Vec<usize>,
    /// The key and slot of the last push, while that bucket is open.
    last: Option<(u64, G, usize)>,
    len: usize,
    cap: usize,
}

impl<G> Default for OpenList<G> {
    fn default() -> Self {
        Self {
            order: BTreeMap::new(),
            slots: Default::default(),
            stacks: Vec::new(),
            spare: Vec::new(),
            last: None,
            len: 0,
            cap: 0,
        }
    }
}

impl<G: Ord + Copy + Hash> OpenList<G> {
    /// Queues node `idx` with priority `f` and path cost `g`.
    #[inline]
    pub fn push(&mut self, f: u64, g: G, idx: u32) {
        let slot = match self.last {
            Some((lf, lg, s)) if lf == f && lg == g => s,
            _ => {
                let s = match self.slots.get(&(f, g)) {
                    Some(&s) => s,
                    None => self.open_bucket(f, g),
                };
                self.last = Some((f, g, s));
                s
            }
        };
        let b = &mut self.stacks[slot];
        let before = b.capacity();
        b.push(idx);
        self.cap += b.capacity() - before;
        self.len += 1;
    }

    /// A new, empty bucket for `(f, g)`: its slot.
    fn open_bucket(&mut self, f: u64, g: G) -> usize {
        let slot = self.spare.pop().unwrap_or_else(|| {
            self.stacks.push(Vec::new());
            self.stacks.len() - 1
        });
        self.order.insert((f, Reverse(g)), slot);
        self.slots.insert((f, g), slot);
        slot
    }

    /// The first entry: `(f, g, idx)`.
    pub fn pop(&mut self) -> Option<(u64, G, u32)> {
        let first = self.order.first_entry()?;
        let ((f, Reverse(g)), slot) = (*first.key(), *first.get());
        let b = &mut self.stacks[slot];
        let idx = b.pop().expect("buckets are never left empty");
        if b.is_empty() {
            // Freed, as a map of stacks frees an emptied one.
            self.cap -= b.capacity();
            *b = Vec::new();
            first.remove();
            self.slots.remove(&(f, g));
            self.spare.push(slot);
            if self.last.is_some_and(|(_, _, s)| s == slot) {
                self.last = None;
            }
        }
        self.len -= 1;
        Some((f, g, idx))
    }

    /// Whether nothing is queued.
    #[cfg(test)]
    fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Bytes held (entry slots plus bucket overhead).
    pub fn bytes(&self) -> u64 {
        (self.cap * 4 + self.order.len() * 64) as u64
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
        let order: Vec<u32> = std::iter::from_fn(|| o.pop().map(|p| p.2)).collect();
        assert_eq!(order, [13, 12, 11, 10]);
        assert!(o.is_empty());
    }

    #[test]
    fn a_push_after_its_bucket_was_emptied_and_reused_opens_it_again() {
        let mut o: OpenList = OpenList::default();
        o.push(5, 1, 10);
        assert_eq!(o.pop(), Some((5, 1, 10)));
        // The emptied bucket's slot now holds (3, 1); the next (5, 1) must not land in it.
        o.push(3, 1, 11);
        o.push(5, 1, 12);
        let order: Vec<u32> = std::iter::from_fn(|| o.pop().map(|p| p.2)).collect();
        assert_eq!(order, [11, 12]);
    }
}

//! The visited set of best-first search: node indices in an open-addressing table.
//!
//! Why not a `HashMap<N, u32>`: on the large searches the lookups are cache misses (a
//! table of tens of millions of slots), one after another. This table's slot position is a
//! function of the hash alone, so a search can read the slots of all of one expansion's
//! successors first ([`NodeIndex::touch`]) and let the processor overlap those misses, and
//! a slot is 8 bytes (the hash's top 32 bits and the node's index) where the map's entry
//! of a packed configuration takes 17. The nodes themselves stay in the search's own
//! array, which the caller's equality test reads. The slot of a hash is a function of its
//! top 32 bits alone, so growing re-places the slots from the old table in one pass in
//! order, without the nodes or their hashes.

use std::hash::{Hash, Hasher};

/// Slot value of an empty slot; a full one is `(tag << 32) | (idx + 1)`, `tag` the top 32
/// bits of the node's hash.
const EMPTY: u64 = 0;
/// The table grows beyond this load (linear probing stays short below it).
const LOAD_NUM: usize = 3;
const LOAD_DEN: usize = 4;

/// The hash of a node: `rustc-hash`'s hasher (deterministic, no seed), then a
/// 64-bit finaliser (splitmix64's) so that the top bits, which pick the slot and are kept
/// as its tag, depend on every bit of the key.
#[inline]
pub(crate) fn hash_of<N: Hash>(node: &N) -> u64 {
    let mut h = rustc_hash::FxHasher::default();
    node.hash(&mut h);
    let mut x = h.finish();
    x ^= x >> 30;
    x = x.wrapping_mul(0xbf58_476d_1ce4_e5b9);
    x ^= x >> 27;
    x = x.wrapping_mul(0x94d0_49bb_1331_11eb);
    x ^ (x >> 31)
}

/// Node indices keyed by their nodes' hashes (linear probing, power-of-two size).
#[derive(Clone, Debug)]
pub(crate) struct NodeIndex {
    slots: Vec<u64>,
    len: usize,
    /// `32 - log2(slots.len())` (saturating): the slot of a tag is its top bits.
    shift: u32,
}

impl Default for NodeIndex {
    fn default() -> Self {
        Self {
            slots: vec![EMPTY; 16],
            len: 0,
            shift: 28,
        }
    }
}

impl NodeIndex {
    /// The home slot of a tag.
    #[inline]
    fn home(&self, tag: u32) -> usize {
        (tag >> self.shift) as usize
    }

    #[inline]
    fn pos(&self, hash: u64) -> usize {
        self.home((hash >> 32) as u32)
    }

    /// Number of indices held.
    #[cfg(test)]
    pub(crate) fn len(&self) -> usize {
        self.len
    }

    /// The index in the slot where a lookup of `hash` starts if that slot's tag is the
    /// hash's (`u32::MAX` otherwise, and for an empty slot), read without a branch: a batch
    /// of these before the batch's lookups lets their cache misses overlap (a mispredicted
    /// branch would cancel the loads after it). The index is only a guess of the node's; a
    /// slot of another tag names a node the lookup will not read, so it is not guessed.
    #[inline]
    pub(crate) fn touch(&self, hash: u64) -> u32 {
        let s = self.slots[self.pos(hash)];
        let other = u32::from((s >> 32) as u32 != (hash >> 32) as u32);
        (s as u32).wrapping_sub(1) | other.wrapping_neg()
    }

    /// The index stored under `hash` for which `is(idx)` holds, or the position of the
    /// empty slot where it would go ([`insert_at`](Self::insert_at), with no insertion in
    /// between).
    #[inline]
    pub(crate) fn find(&self, hash: u64, mut is: impl FnMut(u32) -> bool) -> Result<u32, usize> {
        let mask = self.slots.len() - 1;
        let tag = (hash >> 32) as u32;
        let mut p = self.home(tag);
        loop {
            let s = self.slots[p];
            if s == EMPTY {
                return Err(p);
            }
            if (s >> 32) as u32 == tag {
                let idx = s as u32 - 1;
                if is(idx) {
                    return Ok(idx);
                }
            }
            p = (p + 1) & mask;
        }
    }

    /// Whether slot `pos` is still empty.
    #[inline]
    pub(crate) fn vacant(&self, pos: usize) -> bool {
        self.slots[pos] == EMPTY
    }

    /// Stores `idx` (below `u32::MAX`) under `hash` at the empty slot `pos` that
    /// [`find`](Self::find) returned.
    #[inline]
    pub(crate) fn insert_at(&mut self, pos: usize, hash: u64, idx: u32) {
        // Checked in this crate's unit tests too, which CI builds in release.
        #[cfg(any(test, debug_assertions))]
        assert_eq!(self.slots[pos], EMPTY);
        self.slots[pos] = (hash & !0xffff_ffff) | u64::from(idx + 1);
        self.len += 1;
    }

    /// Whether `more` insertions fit without growing.
    #[inline]
    pub(crate) fn fits(&self, more: usize) -> bool {
        (self.len + more) * LOAD_DEN <= self.slots.len() * LOAD_NUM
    }

    /// Grows until `more` insertions fit, moving every slot to the larger table.
    pub(crate) fn grow(&mut self, more: usize) {
        let mut size = self.slots.len();
        while (self.len + more) * LOAD_DEN > size * LOAD_NUM {
            size *= 2;
        }
        let old = std::mem::take(&mut self.slots);
        self.slots = vec![EMPTY; size];
        self.shift = 32u32.saturating_sub(size.trailing_zeros());
        let mask = size - 1;
        // Slots in old order land in nearly ascending new positions: the writes stream.
        // A run that wraps around the old table's end is moved first from its start.
        let start = old.iter().position(|&s| s == EMPTY).unwrap_or(0);
        for k in 0..old.len() {
            let s = old[(start + k) % old.len()];
            if s == EMPTY {
                continue;
            }
            let mut p = self.home((s >> 32) as u32);
            while self.slots[p] != EMPTY {
                p = (p + 1) & mask;
            }
            self.slots[p] = s;
        }
    }

    /// Bytes held; while fewer than `slack` insertions fit, the grown table (held together
    /// with this one while it is filled) is counted too, so a limit is hit before it is
    /// allocated.
    pub(crate) fn bytes(&self, slack: usize) -> u64 {
        let now = self.slots.len() as u64 * 8;
        if self.fits(slack) {
            now
        } else {
            now * 3
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_what_was_inserted_across_growth() {
        let keys: Vec<u64> = (0..10_000u64).map(|i| i * 7919 % 100_003).collect();
        let mut t = NodeIndex::default();
        for (i, k) in keys.iter().enumerate() {
            if !t.fits(1) {
                t.grow(1);
            }
            let h = hash_of(k);
            let pos = t.find(h, |j| keys[j as usize] == *k).expect_err("new key");
            t.insert_at(pos, h, i as u32);
        }
        assert_eq!(t.len(), keys.len());
        for (i, k) in keys.iter().enumerate() {
            assert_eq!(t.find(hash_of(k), |j| keys[j as usize] == *k), Ok(i as u32));
        }
        assert!(t
            .find(hash_of(&200_000u64), |j| keys[j as usize] == 200_000)
            .is_err());
        assert!(t.bytes(0) >= keys.len() as u64 * 8 * 4 / 3);
    }
}

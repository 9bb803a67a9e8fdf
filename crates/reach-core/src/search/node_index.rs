//! The visited set of best-first search: node indices in an open-addressing table whose
//! slots, for the planners' packed configurations, decide a duplicate alone.
//!
//! Why not a `HashMap<N, u32>`: on the large searches the lookups are cache misses (a
//! table of tens of millions of slots), one after another. This table's slot position is a
//! function of the key alone, so a search can read the slots of all of one expansion's
//! successors first ([`NodeIndex::first`]) and let the processor overlap those misses.
//!
//! A slot is 8 bytes: the node's index, its expanded flag and its `g` while small (what a
//! duplicate test reads), the distance from the slot where its probe starts, and 20 bits
//! of its key's mixed value below the ones that pick that start. The mixed value is a
//! bijection of the key (of `bits` bits, 39 for cluttered's configurations), so once the
//! table has `2^(bits - 20)` slots or more, position and tag hold the whole key: when equal
//! keys mean equal nodes ([`Keys::identity`]) a slot then tells its node apart from every
//! other without reading the node, and a duplicate costs one cache miss, not two. Only a
//! cheaper way to a node (re-parenting), a lazy or large `g`, or a new node touches the
//! search's node records. For other keys (a hash of the node) a matching slot is confirmed
//! by comparing the nodes.

use std::hash::{Hash, Hasher};

/// How the kernel keys its nodes in the index.
pub(crate) trait Keys<N> {
    /// The node's key, below `2^bits()`.
    fn key(&self, node: &N) -> u64;
    /// Bits of the keys, at most 64.
    fn bits(&self) -> u32;
    /// Whether equal keys mean equal nodes (then the index decides duplicates alone).
    fn identity(&self) -> bool;
    /// The key fields (as masks) of the parts whose moves from a node do not depend on the
    /// part's own field there, when every edge costs 1: the kernel skips them where
    /// `search/fibers.rs` says they are all duplicates. None by default.
    fn fibers(&self) -> &[u64] {
        &[]
    }
}

/// Keys that are a hash of the node (`rustc-hash`'s, deterministic, no seed): any
/// `Hash` node, each match confirmed on the node itself.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Hashed;

impl<N: Hash> Keys<N> for Hashed {
    #[inline]
    fn key(&self, node: &N) -> u64 {
        let mut h = rustc_hash::FxHasher::default();
        node.hash(&mut h);
        h.finish()
    }

    fn bits(&self) -> u32 {
        64
    }

    fn identity(&self) -> bool {
        false
    }
}

/// Slot value of an empty slot (a full one holds an index plus one, never 0).
const EMPTY: u64 = 0;
/// The table grows beyond this load (linear probing stays short below it).
const LOAD_NUM: usize = 3;
const LOAD_DEN: usize = 4;

// Slot fields, low bits first: the node's index plus one; the expanded flag; `g` (or
// `G_UNKNOWN`); the displacement from the home slot (or `FAR`); the tag.
const IDX_BITS: u32 = 30;
const IDX_MASK: u64 = (1 << IDX_BITS) - 1;
const CLOSED: u64 = 1 << IDX_BITS;
const G_SHIFT: u32 = IDX_BITS + 1;
const G_BITS: u32 = 7;
/// The slot's `g` when the node's `g` is only a lower bound (lazy) or does not fit: the
/// record decides.
pub(crate) const G_UNKNOWN: u64 = (1 << G_BITS) - 1;
const D_SHIFT: u32 = G_SHIFT + G_BITS;
/// Displacements from this one on are stored as this (the home is then not known).
const FAR: u64 = (1 << 6) - 1;
const T_SHIFT: u32 = D_SHIFT + 6;
/// Bits of the tag.
const T_BITS: u32 = 64 - T_SHIFT;
/// Index, flag and `g`: what growing carries over.
const BODY: u64 = (1 << D_SHIFT) - 1;

/// What a slot holds about its node.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Hit(u64);

impl Hit {
    /// The node's index.
    #[inline]
    pub(crate) fn idx(self) -> u32 {
        (self.0 & IDX_MASK) as u32 - 1
    }

    /// Whether the node was expanded.
    #[inline]
    pub(crate) fn closed(self) -> bool {
        self.0 & CLOSED != 0
    }

    /// The node's exact `g`, when the slot holds it.
    #[inline]
    pub(crate) fn g(self) -> Option<u64> {
        let g = (self.0 >> G_SHIFT) & G_UNKNOWN;
        (g != G_UNKNOWN).then_some(g)
    }
}

/// The slot's form of a node's `g`: exact below [`G_UNKNOWN`], unknown for a lazy one.
#[inline]
pub(crate) fn slot_g(g: u64, lazy: bool) -> u64 {
    if lazy {
        G_UNKNOWN
    } else {
        g.min(G_UNKNOWN)
    }
}

/// Node indices keyed by their nodes' keys (linear probing, power-of-two size).
#[derive(Clone, Debug)]
pub(crate) struct NodeIndex {
    slots: Vec<u64>,
    len: usize,
    /// Width of the keys and their mixed values, 32 to 64 (narrower keys are widened, so
    /// that the position's bits never exceed the key's).
    width: u32,
    identity: bool,
    /// `width - log2(slots.len())`: the home slot of a mixed key is its top bits.
    pos_shift: u32,
    /// The tag of a mixed key is its bits from `tag_shift`, under `tag_mask`.
    tag_shift: u32,
    tag_mask: u64,
}

impl NodeIndex {
    /// An empty index of keys of `bits` bits; `identity`: equal keys mean equal nodes.
    pub(crate) fn new(bits: u32, identity: bool) -> Self {
        let mut t = Self {
            slots: vec![EMPTY; 16],
            len: 0,
            width: bits.clamp(32, 64),
            identity,
            pos_shift: 0,
            tag_shift: 0,
            tag_mask: 0,
        };
        t.size_fields();
        t
    }

    fn size_fields(&mut self) {
        self.pos_shift = self.width - self.slots.len().trailing_zeros();
        self.tag_shift = self.pos_shift.saturating_sub(T_BITS);
        self.tag_mask = (1u64 << (self.pos_shift - self.tag_shift)) - 1;
    }

    /// Whether position and tag hold the whole mixed key.
    #[inline]
    fn complete(&self) -> bool {
        self.tag_shift == 0
    }

    /// Whether a slot's match is its node without comparing nodes.
    #[inline]
    pub(crate) fn exact(&self) -> bool {
        self.identity && self.complete()
    }

    /// The mixed value of a key: a bijection of `width`-bit values (a multiplication by
    /// an odd constant modulo `2^width`, Fibonacci hashing) whose top bits, which pick the
    /// slot, depend on every bit of the key.
    #[inline]
    pub(crate) fn mix(&self, key: u64) -> u64 {
        key.wrapping_mul(0x9e37_79b9_7f4a_7c15) & (u64::MAX >> (64 - self.width))
    }

    #[inline]
    fn home(&self, h: u64) -> usize {
        (h >> self.pos_shift) as usize
    }

    #[inline]
    fn tag(&self, h: u64) -> u64 {
        (h >> self.tag_shift) & self.tag_mask
    }

    /// Number of indices held.
    #[cfg(test)]
    pub(crate) fn len(&self) -> usize {
        self.len
    }

    /// The slot where a lookup of `h` starts, read in few instructions (a loop of these
    /// keeps many cache misses in flight).
    #[inline]
    pub(crate) fn first(&self, h: u64) -> u64 {
        self.slots[self.home(h)]
    }

    /// The index in the slot where a lookup of `h` starts if that slot may be the key's and
    /// cannot decide a duplicate alone (`u32::MAX` otherwise, and for an empty slot), read
    /// without a branch: a batch of these before the batch's lookups lets their cache
    /// misses overlap (a mispredicted branch would cancel the loads after it), and the
    /// records named are the ones the lookups will read.
    #[inline]
    pub(crate) fn touch(&self, h: u64) -> u32 {
        let s = self.slots[self.home(h)];
        // 0 or 1 each, combined by `&` and `|` (`&&` and `||` may compile to branches).
        let mine = u32::from(s >> D_SHIFT == self.tag(h) << (T_SHIFT - D_SHIFT));
        let unknown = ((((s >> G_SHIFT) & G_UNKNOWN) + 1) >> G_BITS) as u32;
        let take = mine & (unknown | u32::from(!self.exact()));
        ((s & IDX_MASK) as u32).wrapping_sub(1) | take.wrapping_sub(1)
    }

    /// The slot of the node with mixed key `h` (`is(idx)` confirms a match when the slot
    /// cannot), or the empty slot where it would go ([`insert_at`](Self::insert_at), with
    /// no insertion in between).
    #[inline]
    pub(crate) fn find(&self, h: u64, mut is: impl FnMut(u32) -> bool) -> Result<usize, usize> {
        let mask = self.slots.len() - 1;
        let exact = self.exact();
        // A slot `d` after the home is a candidate when its tag and displacement are
        // `tag << 6 | min(d, FAR)`.
        let mut want = self.tag(h) << (T_SHIFT - D_SHIFT);
        let far = want | FAR;
        let mut p = self.home(h);
        loop {
            let s = self.slots[p];
            if s == EMPTY {
                return Err(p);
            }
            if s >> D_SHIFT == want && ((exact && want != far) || is(Hit(s).idx())) {
                return Ok(p);
            }
            p = (p + 1) & mask;
            want += u64::from(want != far);
        }
    }

    /// What full slot `pos` holds.
    #[inline]
    pub(crate) fn hit(&self, pos: usize) -> Hit {
        Hit(self.slots[pos])
    }

    /// The slot holding index `idx` under mixed key `h`.
    pub(crate) fn locate(&self, h: u64, idx: u32) -> Option<usize> {
        let mask = self.slots.len() - 1;
        let mut p = self.home(h);
        loop {
            let s = self.slots[p];
            if s == EMPTY {
                return None;
            }
            if s & IDX_MASK == u64::from(idx) + 1 {
                return Some(p);
            }
            p = (p + 1) & mask;
        }
    }

    /// Whether slot `pos` is still empty.
    #[inline]
    pub(crate) fn vacant(&self, pos: usize) -> bool {
        self.slots[pos] == EMPTY
    }

    /// Sets full slot `pos`'s expanded flag and `g` (in [`slot_g`]'s form).
    #[inline]
    pub(crate) fn set_state(&mut self, pos: usize, closed: bool, g: u64) {
        let s = self.slots[pos] & !(CLOSED | G_UNKNOWN << G_SHIFT);
        self.slots[pos] = s | if closed { CLOSED } else { 0 } | g << G_SHIFT;
    }

    /// The slot value of `h` at `pos` with the index, flag and `g` of `body`.
    #[inline]
    fn slot(&self, pos: usize, h: u64, body: u64) -> u64 {
        let d = (pos.wrapping_sub(self.home(h)) & (self.slots.len() - 1)) as u64;
        self.tag(h) << T_SHIFT | d.min(FAR) << D_SHIFT | body
    }

    /// Stores `idx` (below `2^30 - 1`), not expanded, with `g` in [`slot_g`]'s form, under
    /// mixed key `h` at the empty slot `pos` that [`find`](Self::find) returned.
    #[inline]
    pub(crate) fn insert_at(&mut self, pos: usize, h: u64, idx: u32, g: u64) {
        // Checked in this crate's unit tests too, which CI builds in release.
        #[cfg(any(test, debug_assertions))]
        assert!(self.slots[pos] == EMPTY && u64::from(idx) < IDX_MASK && g <= G_UNKNOWN);
        self.slots[pos] = self.slot(pos, h, g << G_SHIFT | (u64::from(idx) + 1));
        self.len += 1;
    }

    /// Whether `more` insertions fit without growing.
    #[inline]
    pub(crate) fn fits(&self, more: usize) -> bool {
        (self.len + more) * LOAD_DEN <= self.slots.len() * LOAD_NUM
    }

    /// Grows until `more` insertions fit, moving every slot to the larger table; `key_of`
    /// gives the key of an index whose slot does not hold it whole (a table below
    /// `2^(bits - 20)` slots, or a far slot).
    pub(crate) fn grow(&mut self, more: usize, mut key_of: impl FnMut(u32) -> u64) {
        let mut size = self.slots.len();
        while (self.len + more) * LOAD_DEN > size * LOAD_NUM {
            size *= 2;
        }
        let old = std::mem::take(&mut self.slots);
        let (old_complete, old_shift, old_mask) = (self.complete(), self.pos_shift, old.len() - 1);
        self.slots = vec![EMPTY; size];
        self.size_fields();
        let mask = size - 1;
        // Slots in old order land in nearly ascending new positions: the writes stream.
        // A run that wraps around the old table's end is moved first from its start.
        let start = old.iter().position(|&s| s == EMPTY).unwrap_or(0);
        for k in 0..old.len() {
            let op = (start + k) & old_mask;
            let s = old[op];
            if s == EMPTY {
                continue;
            }
            let d = (s >> D_SHIFT) & FAR;
            let h = if old_complete && d < FAR {
                let home = (op as u64).wrapping_sub(d) & old_mask as u64;
                home << old_shift | s >> T_SHIFT
            } else {
                self.mix(key_of(Hit(s).idx()))
            };
            let mut p = self.home(h);
            while self.slots[p] != EMPTY {
                p = (p + 1) & mask;
            }
            self.slots[p] = self.slot(p, h, s & BODY);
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

    /// Keys that are the nodes themselves, `bits` wide.
    struct Own(u32);

    impl Keys<u64> for Own {
        fn key(&self, n: &u64) -> u64 {
            *n
        }
        fn bits(&self) -> u32 {
            self.0
        }
        fn identity(&self) -> bool {
            true
        }
    }

    /// Inserts `keys` (node `i` is `keys[i]`) into an index keyed by `keys_of`, growing as
    /// needed, with `g` `i % 130` (so some do not fit the slot); returns the index and how
    /// many times a lookup compared nodes.
    fn fill(keys: &[u64], keys_of: &impl Keys<u64>) -> (NodeIndex, usize) {
        let mut t = NodeIndex::new(keys_of.bits(), keys_of.identity());
        let mut compared = 0;
        for (i, k) in keys.iter().enumerate() {
            if !t.fits(1) {
                t.grow(1, |j| keys_of.key(&keys[j as usize]));
            }
            let h = t.mix(keys_of.key(k));
            let found = t.find(h, |j| {
                compared += 1;
                keys[j as usize] == *k
            });
            let pos = found.expect_err("new key");
            t.insert_at(pos, h, i as u32, slot_g(i as u64 % 130, i % 7 == 0));
        }
        (t, compared)
    }

    /// Every node is found at a slot that names it with its flag and `g`.
    fn check(t: &NodeIndex, keys: &[u64], keys_of: &impl Keys<u64>) {
        assert_eq!(t.len(), keys.len());
        for (i, k) in keys.iter().enumerate() {
            let h = t.mix(keys_of.key(k));
            let pos = t.find(h, |j| keys[j as usize] == *k).expect("found");
            let hit = t.hit(pos);
            assert_eq!(hit.idx(), i as u32);
            assert_eq!(t.locate(h, i as u32), Some(pos));
            let g = i as u64 % 130;
            let want = (i % 7 != 0 && g < G_UNKNOWN).then_some(g);
            assert_eq!((hit.g(), hit.closed()), (want, i % 3 == 0), "node {i}");
        }
    }

    fn close_every_third(t: &mut NodeIndex, keys: &[u64], keys_of: &impl Keys<u64>) {
        for (i, k) in keys.iter().enumerate().filter(|(i, _)| i % 3 == 0) {
            let h = t.mix(keys_of.key(k));
            let pos = t.locate(h, i as u32).expect("held");
            let g = t.hit(pos).g().unwrap_or(G_UNKNOWN);
            t.set_state(pos, true, g);
        }
    }

    #[test]
    fn mixing_is_a_bijection_of_the_keys_bits() {
        for bits in [32, 39, 64] {
            let t = NodeIndex::new(bits, true);
            let mut seen: Vec<u64> = (0..1u64 << 16).map(|k| t.mix(k << (bits - 16))).collect();
            seen.extend((0..1u64 << 16).map(|k| t.mix(k)));
            assert!(seen.iter().all(|&h| bits == 64 || h >> bits == 0));
            seen.sort_unstable();
            seen.dedup();
            // Two ranges sharing only key 0.
            assert_eq!(seen.len(), (2 << 16) - 1, "{bits} bits");
        }
    }

    #[test]
    fn slots_round_trip_index_flag_and_g_across_growth() {
        let keys: Vec<u64> = (0..20_000u64).map(|i| i * 7919 % 100_003).collect();
        for keys_of in [Own(39), Own(17)] {
            let (mut t, _) = fill(&keys, &keys_of);
            close_every_third(&mut t, &keys, &keys_of);
            check(&t, &keys, &keys_of);
            // Growth carries the flags and `g` (and finds keys from slots or records).
            t.grow(t.slots.len(), |j| keys[j as usize]);
            check(&t, &keys, &keys_of);
            assert!(t.find(t.mix(200_000), |_| false).is_err());
            assert!(t.bytes(0) >= keys.len() as u64 * 8 * 4 / 3);
        }
    }

    /// How many of `keys` a lookup finds with every node comparison failing, and how
    /// many slots are far.
    fn blind(t: &NodeIndex, keys: &[u64]) -> (usize, usize) {
        let found = keys
            .iter()
            .filter(|k| t.find(t.mix(**k), |_| false).is_ok());
        let far = t
            .slots
            .iter()
            .filter(|&&s| s != EMPTY && (s >> D_SHIFT) & FAR == FAR);
        (found.count(), far.count())
    }

    #[test]
    fn complete_slots_tell_keys_apart_without_the_nodes() {
        // 39-bit keys: from 2^19 slots on, position and tag are the whole key, so every
        // node but those at far slots is found without a comparison.
        let keys: Vec<u64> = (0..600_000u64)
            .map(|i| i * 0x9e37_79b9 % (1 << 39))
            .collect();
        let (mut t, _) = fill(&keys, &Own(39));
        assert!(t.exact());
        close_every_third(&mut t, &keys, &Own(39));
        check(&t, &keys, &Own(39));
        let (found, far) = blind(&t, &keys);
        assert_eq!(found + far, keys.len());
        assert!(far < keys.len() / 1000, "{far} far slots");
        // Not so below 2^19 slots, nor for keys that are hashes.
        let few = &keys[..1000];
        assert_eq!(blind(&fill(few, &Own(39)).0, few), (0, 0));
        assert_eq!(blind(&fill(few, &Hashed).0, few).0, 0);
        // Keys of 32 bits or fewer are complete from 2^12 slots on.
        let small: Vec<u64> = (0..3000).collect();
        assert_eq!(blind(&fill(&small, &Own(20)).0, &small), (3000, 0));
    }

    #[test]
    fn hashed_keys_are_confirmed_on_the_node() {
        // Keys that collide: every node's key is its value modulo 1000, so slots match
        // for several nodes and only the comparison tells them apart.
        struct Coarse;
        impl Keys<u64> for Coarse {
            fn key(&self, n: &u64) -> u64 {
                n % 1000
            }
            fn bits(&self) -> u32 {
                64
            }
            fn identity(&self) -> bool {
                false
            }
        }
        let keys: Vec<u64> = (0..5_000u64).collect();
        let (mut t, compared) = fill(&keys, &Coarse);
        close_every_third(&mut t, &keys, &Coarse);
        check(&t, &keys, &Coarse);
        // Node n met the n / 1000 nodes before it with its key.
        assert_eq!(compared, 1000 * (1 + 2 + 3 + 4));
    }

    #[test]
    fn far_slots_are_found_and_moved() {
        // 100 keys with the same home in a complete 4096-slot table: the last 37 sit at
        // `FAR` or beyond, where the home is not known and the node is compared.
        let keys_of = Own(32);
        let mut t = NodeIndex::new(32, true);
        t.grow(3000, |_| unreachable!("empty"));
        assert!(t.slots.len() == 4096 && t.exact());
        let keys: Vec<u64> = (0u64..)
            .filter(|&k| t.mix(k) >> 20 == 5)
            .take(100)
            .collect();
        for (i, k) in keys.iter().enumerate() {
            let h = t.mix(*k);
            let pos = t.find(h, |j| keys[j as usize] == *k).expect_err("new");
            t.insert_at(pos, h, i as u32, slot_g(i as u64 % 130, i % 7 == 0));
        }
        close_every_third(&mut t, &keys, &keys_of);
        check(&t, &keys, &keys_of);
        assert_eq!(blind(&t, &keys), (63, 37));
        // Growing reads the keys of the far slots only.
        let mut read = 0;
        t.grow(1 << 20, |j| {
            read += 1;
            keys[j as usize]
        });
        assert_eq!(read, 37);
        check(&t, &keys, &keys_of);
        assert_eq!(blind(&t, &keys), (100, 0));
    }
}

//! Fibers of the best-first kernel: moves a node may skip because a node that differs from
//! it only in the moving part was expanded no later in `g`.
//!
//! A fiber of part `i` is the set of keys equal outside part `i`'s field (the key with that
//! field masked out). When the moves of part `i` do not depend on where part `i` stands
//! (the keys' owner says so by listing the field, see [`super::Keys::fibers`]), every
//! member of a fiber reaches the same configurations by a move of `i`: the other members
//! (minus itself) and nothing else. So once one member `s'` was expanded at `g(s')`, every
//! member is generated or expanded at `g(s') + 1` or less (`s'` generated them, or, where
//! `s'` skipped `i` itself, a member expanded before it did), and a member `s` expanded at
//! `g(s) >= g(s')` finds every `i`-successor a duplicate: skipping them changes no step
//! but the `generated` and `duplicates` counts. Only with unit edge costs: with costs that
//! depend on the move (execution time) a member's `i`-moves cost differently. Under
//! partial expansion (`search/astar.rs`) `s'` may store such a successor only when it is
//! expanded again, at that successor's `f`; the cost stays, but a tie between `s` and `s'`
//! at the same `g` then goes to `s'`, so the parent may differ.
//!
//! Per fiber part one map from fiber to the least `g` at which a member was expanded.

use super::{table_bytes, KeyMap};
use std::collections::hash_map::Entry;

/// The least `g` expanded per fiber, of each fiber part.
#[derive(Debug, Default)]
pub(crate) struct Fibers {
    /// Each part's field mask in the key.
    masks: Vec<u64>,
    /// Per part, fiber (the key without the part's field) to the least `g` expanded there.
    least_g: Vec<KeyMap<u64, u32>>,
}

impl Fibers {
    /// Fibers of the parts whose key fields are `masks` (at most 8).
    pub(crate) fn new(masks: &[u64]) -> Self {
        let masks = masks[..masks.len().min(8)].to_vec();
        let least_g = masks.iter().map(|_| KeyMap::default()).collect();
        Self { masks, least_g }
    }

    /// Whether there are no fiber parts.
    #[inline]
    pub(crate) fn is_empty(&self) -> bool {
        self.masks.is_empty()
    }

    /// Records the expansion of `key` at `g` and returns the parts (bit `i` for the `i`th
    /// mask) whose moves it may skip: those of whose fiber a member was expanded at `g`
    /// or less before.
    #[inline]
    pub(crate) fn expand(&mut self, key: u64, g: u64) -> u8 {
        let g = u32::try_from(g).unwrap_or(u32::MAX);
        let mut skip = 0;
        for (i, (&mask, map)) in self.masks.iter().zip(&mut self.least_g).enumerate() {
            match map.entry(key & !mask) {
                Entry::Occupied(e) if *e.get() <= g => skip |= 1 << i,
                Entry::Occupied(mut e) => {
                    e.insert(g);
                }
                Entry::Vacant(e) => {
                    e.insert(g);
                }
            }
        }
        skip
    }

    /// Bytes of the maps (see [`table_bytes`]; one entry per part per expansion at most).
    pub(crate) fn bytes(&self) -> u64 {
        let item = std::mem::size_of::<(u64, u32)>();
        self.least_g
            .iter()
            .map(|m| table_bytes(m.len(), m.capacity(), item, 1))
            .sum()
    }
}

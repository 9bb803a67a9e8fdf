//! Bit sets over the `(2R+1)^2` offsets of one reach: `u128` up to reach 5 (121 offsets,
//! the representation every reach-5 table has always used, so its code is unchanged) and
//! [`Wide`] words beyond. The shapes and the Dijkstra are generic over [`Mask`]; the choice
//! is made once per set of shapes ([`super::PatternShapes`]), never per state.

use std::fmt::Debug;
use std::ops::{BitAnd, BitAndAssign, BitOr, BitOrAssign};

/// A bit set over offset indices.
pub(super) trait Mask:
    Copy
    + Eq
    + Debug
    + Send
    + Sync
    + BitAnd<Output = Self>
    + BitOr<Output = Self>
    + BitAndAssign
    + BitOrAssign
{
    /// Bits the set holds.
    const BITS: usize;
    /// The empty set.
    const ZERO: Self;
    /// Every bit.
    const ALL: Self;
    /// `{o}`.
    fn bit(o: u32) -> Self;
    /// Whether `o` is in the set.
    fn has(self, o: u32) -> bool;
    /// Whether the set is empty.
    fn is_zero(self) -> bool;
    /// The bits of `self` not in `o`.
    fn and_not(self, o: Self) -> Self;
    /// The set's size.
    fn count(self) -> u32;
    /// Every index moved up by `k` (down for negative `k`); bits moved out are lost.
    fn shifted(self, k: i32) -> Self;
    /// The set bits, lowest first.
    fn bits(self) -> impl Iterator<Item = u32>;
    /// Bytes of one set.
    fn bytes() -> usize {
        std::mem::size_of::<Self>()
    }
}

impl Mask for u128 {
    const BITS: usize = 128;
    const ZERO: u128 = 0;
    const ALL: u128 = u128::MAX;
    #[inline(always)]
    fn bit(o: u32) -> u128 {
        1 << o
    }
    #[inline(always)]
    fn has(self, o: u32) -> bool {
        // One 64-bit word and a shift, not a 128-bit shift.
        let w = if o < 64 { self as u64 } else { (self >> 64) as u64 };
        w >> (o & 63) & 1 == 1
    }
    #[inline(always)]
    fn is_zero(self) -> bool {
        self == 0
    }
    #[inline(always)]
    fn and_not(self, o: u128) -> u128 {
        self & !o
    }
    #[inline(always)]
    fn count(self) -> u32 {
        self.count_ones()
    }
    #[inline(always)]
    fn shifted(self, k: i32) -> u128 {
        if k >= 0 {
            self << k
        } else {
            self >> -k
        }
    }
    #[inline(always)]
    fn bits(self) -> impl Iterator<Item = u32> {
        // Word by word: a 64-bit count and clear per bit (the hottest loop of a table
        // build), not their 128-bit forms.
        let (mut lo, mut hi) = (self as u64, (self >> 64) as u64);
        std::iter::from_fn(move || {
            if lo != 0 {
                let b = lo.trailing_zeros();
                lo &= lo - 1;
                Some(b)
            } else if hi != 0 {
                let b = hi.trailing_zeros();
                hi &= hi - 1;
                Some(64 + b)
            } else {
                None
            }
        })
    }
}

/// `W` words of 64 bits: the offsets of reach 6 and 7 (169 and 225) fit four.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) struct Wide<const W: usize>([u64; W]);

impl<const W: usize> BitAnd for Wide<W> {
    type Output = Self;
    #[inline(always)]
    fn bitand(self, o: Self) -> Self {
        Self(std::array::from_fn(|k| self.0[k] & o.0[k]))
    }
}

impl<const W: usize> BitOr for Wide<W> {
    type Output = Self;
    #[inline(always)]
    fn bitor(self, o: Self) -> Self {
        Self(std::array::from_fn(|k| self.0[k] | o.0[k]))
    }
}

impl<const W: usize> BitAndAssign for Wide<W> {
    #[inline(always)]
    fn bitand_assign(&mut self, o: Self) {
        *self = *self & o;
    }
}

impl<const W: usize> BitOrAssign for Wide<W> {
    #[inline(always)]
    fn bitor_assign(&mut self, o: Self) {
        *self = *self | o;
    }
}

impl<const W: usize> Mask for Wide<W> {
    const BITS: usize = 64 * W;
    const ZERO: Self = Self([0; W]);
    const ALL: Self = Self([u64::MAX; W]);
    #[inline(always)]
    fn bit(o: u32) -> Self {
        let mut m = Self::ZERO;
        m.0[o as usize / 64] = 1 << (o % 64);
        m
    }
    #[inline(always)]
    fn has(self, o: u32) -> bool {
        self.0[o as usize / 64] >> (o % 64) & 1 == 1
    }
    #[inline(always)]
    fn is_zero(self) -> bool {
        self.0.iter().all(|&w| w == 0)
    }
    #[inline(always)]
    fn and_not(self, o: Self) -> Self {
        Self(std::array::from_fn(|k| self.0[k] & !o.0[k]))
    }
    #[inline(always)]
    fn count(self) -> u32 {
        self.0.iter().map(|w| w.count_ones()).sum()
    }
    #[inline(always)]
    fn shifted(self, k: i32) -> Self {
        // Each word of the result from the two input words it straddles, as one u128
        // (branch-free in the bit offset; words outside the set are 0).
        let (words, bits) = (k.unsigned_abs() as usize / 64, k.unsigned_abs() % 64);
        let get = |i: usize| self.0.get(i).copied().map_or(0, u128::from);
        Self(std::array::from_fn(|t| {
            if k >= 0 {
                let hi = t.checked_sub(words).map_or(0, get);
                let lo = t.checked_sub(words + 1).map_or(0, get);
                ((hi << 64 | lo) << bits >> 64) as u64
            } else {
                let (lo, hi) = (get(t + words), get(t + words + 1));
                ((hi << 64 | lo) >> bits) as u64
            }
        }))
    }
    #[inline(always)]
    fn bits(self) -> impl Iterator<Item = u32> {
        let (mut k, mut m) = (0usize, self.0[0]);
        let words = self.0;
        std::iter::from_fn(move || loop {
            if m != 0 {
                let b = m.trailing_zeros();
                m &= m - 1;
                return Some(k as u32 * 64 + b);
            }
            k += 1;
            if k >= W {
                return None;
            }
            m = words[k];
        })
    }
}

/// `{0, .., n - 1}`.
pub(super) fn first<M: Mask>(n: usize) -> M {
    (0..n.min(M::BITS) as u32).fold(M::ZERO, |m, o| m | M::bit(o))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The wide sets agree with `u128` on every operation over the bits both hold, shifts
    /// included (word boundaries crossed both ways).
    #[test]
    fn wide_sets_agree_with_u128() {
        let mut seed = 0x9e37_79b9_7f4a_7c15u64;
        let mut next = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            seed
        };
        for _ in 0..500 {
            let x = u128::from(next()) << 64 | u128::from(next());
            let w = x.bits().fold(Wide::<4>::ZERO, |m, o| m | Wide::bit(o));
            assert_eq!(w.count(), x.count());
            assert_eq!(w.bits().collect::<Vec<_>>(), x.bits().collect::<Vec<_>>());
            for k in [-127, -100, -64, -63, -1, 0, 1, 5, 63, 64, 65, 127] {
                let got: Vec<u32> = w.shifted(k).bits().filter(|&b| b < 128).collect();
                assert_eq!(got, x.shifted(k).bits().collect::<Vec<_>>(), "shift {k}");
            }
            for o in 0..128 {
                assert_eq!(w.has(o), x.has(o));
            }
            let y = u128::from(next()) << 64 | u128::from(next());
            let v = y.bits().fold(Wide::<4>::ZERO, |m, o| m | Wide::bit(o));
            let got: Vec<u32> = w.and_not(v).bits().collect();
            assert_eq!(got, x.and_not(y).bits().collect::<Vec<_>>());
        }
        let top = Wide::<4>::bit(255);
        assert_eq!(top.shifted(-255), Wide::bit(0));
        assert_eq!(Wide::<4>::bit(0).shifted(255), top);
        assert!(top.shifted(1).is_zero());
        assert_eq!(first::<Wide<4>>(225).count(), 225);
    }
}

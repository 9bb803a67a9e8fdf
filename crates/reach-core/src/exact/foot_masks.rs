//! The paper fast path's foot moves as bit sets over foot offsets: one AND of a few words
//! per foot gives every cell it may move to.
//!
//! A foot move's rules (within reach, leg clear of the body, the sides the other three feet
//! leave uncovered, a free cell that no other foot holds, legs that do not cross) are each
//! a set of offsets, so the legal targets are the intersection of seven sets: per foot, the
//! offsets within reach whose leg clears the body; per set of sides, the offsets on all of
//! them; per other foot at its offset, the offsets whose leg does not cross its leg; the
//! offsets whose cells are free around the body (cut from bit rows of the padded grid once
//! per expansion). Tested against the candidate-by-candidate tests through the successor
//! generator's equivalence with `Profile::check_move`.
//!
//! A body move's translation-invariant reach rules are sets too ([`FootMasks::body_targets`]):
//! over foot 1's offset `e` after the move, foot `k` lands at `e` plus its offset from foot
//! 1, so "foot k stays within reach with its leg clear" is foot k's candidate set shifted by
//! that vector (a shift of the bit set, cut to the columns that stay in the square).

use super::offset_tables::ShapeTables;
use super::packing::Packing;
use crate::search::{Limit, Termination};

/// Most words of an offset set ([`super::offset_tables::MAX_OFFSETS`] bits).
pub(crate) const MAX_WORDS: usize = 64;

/// A set of offsets, `words` of them used.
pub(crate) type OffsetSet = [u64; MAX_WORDS];

/// The foot-move sets of one reach and one world.
#[derive(Clone, Debug)]
pub(crate) struct FootMasks {
    n: usize,
    words: usize,
    side: usize,
    /// Per foot, the offsets within reach whose leg clears the body.
    cands: Vec<u64>,
    /// Per set of sides (bit 0 left, 1 right, 2 below, 3 above), the offsets on all of them.
    covers: Vec<u64>,
    /// Per foot `i`, other foot `j` and offset `oj` of `j`: the offsets of `i` whose leg does
    /// not cross `j`'s.
    clear: Vec<u64>,
    /// Per column shift `dx` in `-2R..=2R` (at `dx + 2R`), the offsets whose column shifted
    /// by `dx` stays inside the offset square.
    cols: Vec<u64>,
    /// The cells a foot may stand on, one bit row per row of the padded grid (a spare
    /// word at the end of each, so that a cut never reads past it).
    rows: Vec<u64>,
    row_words: usize,
}

impl FootMasks {
    /// Bytes of the sets for `n` offsets on a padded grid of `pad_w` x `pad_h` cells.
    pub(crate) fn bytes_for(n: usize, pad_w: usize, pad_h: usize) -> u64 {
        let words = n.div_ceil(64);
        let shifts = 2 * (n as f64).sqrt().round() as usize - 1;
        ((4 + 16 + 16 * n + shifts) * words + pad_h * (pad_w / 64 + 2)) as u64 * 8
    }

    /// The sets of `t` (for the offsets of `pk`), over the padded grid `padded_foot`
    /// (`pad_w` cells a row, free where a foot may stand); the clock is checked per foot
    /// pair.
    pub(crate) fn new(
        t: &ShapeTables,
        pk: &Packing,
        padded_foot: &[bool],
        pad_w: usize,
        term: &Termination,
    ) -> Result<Self, Limit> {
        let n = t.n;
        let words = n.div_ceil(64);
        let side = pk.side() as usize;
        let mut cands = vec![0u64; 4 * words];
        for (i, c) in t.foot_cands.iter().enumerate() {
            for &o in c {
                set(&mut cands[i * words..], o as usize);
            }
        }
        let mut covers = vec![0u64; 16 * words];
        for need in 0..16u8 {
            for o in 0..n {
                if t.dirs[o] & need == need {
                    set(&mut covers[need as usize * words..], o);
                }
            }
        }
        let mut clear = vec![0u64; 16 * n * words];
        for i in 0..4 {
            for j in (0..4).filter(|&j| j != i) {
                if let Some(limit) = term.exceeded(0, 0) {
                    return Err(limit);
                }
                for &oj in &t.disc {
                    let at = ((i * 4 + j) * n + oj as usize) * words;
                    for &o in &t.disc {
                        if !t.crosses(i, o, j, oj) {
                            set(&mut clear[at..], o as usize);
                        }
                    }
                }
            }
        }
        let r = (side - 1) / 2;
        let mut cols = vec![0u64; (4 * r + 1) * words];
        for (k, dx) in (-2 * r as isize..=2 * r as isize).enumerate() {
            for o in 0..n {
                let x = (o % side) as isize + dx;
                if (0..side as isize).contains(&x) {
                    set(&mut cols[k * words..], o);
                }
            }
        }
        let row_words = pad_w / 64 + 2;
        let pad_h = padded_foot.len() / pad_w.max(1);
        let mut rows = vec![0u64; pad_h * row_words];
        for (k, &free) in padded_foot.iter().enumerate() {
            if free {
                set(&mut rows[(k / pad_w) * row_words..], k % pad_w);
            }
        }
        Ok(Self {
            n,
            words,
            side,
            cands,
            covers,
            clear,
            cols,
            rows,
            row_words,
        })
    }

    /// Words of a set.
    #[inline]
    pub(crate) fn words(&self) -> usize {
        self.words
    }

    /// The offsets around a body whose offset square starts at padded cell `(x0, y0)` (the
    /// body's padded cell minus the reach) where a foot may stand.
    #[inline]
    pub(crate) fn free_around(&self, x0: usize, y0: usize, out: &mut OffsetSet) {
        let side = self.side;
        let low = if side == 64 { !0 } else { (1u64 << side) - 1 };
        let (w0, b0) = (x0 / 64, x0 % 64);
        out[..self.words].fill(0);
        for row in 0..side {
            let r = &self.rows[(y0 + row) * self.row_words + w0..];
            let mut v = r[0] >> b0;
            if b0 != 0 {
                v |= r[1] << (64 - b0);
            }
            v &= low;
            let q = row * side;
            let (w, b) = (q / 64, q % 64);
            out[w] |= v << b;
            if b != 0 && b + side > 64 {
                out[w + 1] |= v >> (64 - b);
            }
        }
    }

    /// Word `w` of the targets of foot `i`: its candidates on every side in `need`, in
    /// `free`, clear of the other feet at `offs`, none of the four feet's own offsets.
    #[inline]
    pub(crate) fn targets(
        &self,
        i: usize,
        need: u8,
        offs: &[u32; 4],
        free: &OffsetSet,
        w: usize,
    ) -> u64 {
        let words = self.words;
        let mut m = self.cands[i * words + w] & self.covers[need as usize * words + w] & free[w];
        for (j, &oj) in offs.iter().enumerate() {
            if j != i {
                m &= self.clear[((i * 4 + j) * self.n + oj as usize) * words + w];
            }
        }
        for &o in offs {
            if o as usize / 64 == w {
                m &= !(1u64 << (o % 64));
            }
        }
        m
    }
}

impl FootMasks {
    /// The offsets `e` that foot 1 may take in a body move from feet at offsets `offs`
    /// (`rel` their `(dx, dy)`), as far as the translation-invariant reach rules go: every
    /// foot within reach of the new body with its leg clear of the body's centre lines
    /// (foot `k` lands at offset `e + offs[k] - offs[0]`), the body moving (`e` is not
    /// `offs[0]`). Into `out`'s first [`words`](Self::words).
    #[inline]
    pub(crate) fn body_targets(&self, offs: &[u32; 4], rel: &[(i32, i32); 4], out: &mut OffsetSet) {
        let words = self.words;
        let r = (self.side - 1) / 2;
        out[..words].copy_from_slice(&self.cands[..words]);
        for k in 1..4 {
            let dx = rel[k].0 - rel[0].0;
            let shift = offs[k] as isize - offs[0] as isize;
            let cols = &self.cols[(dx + 2 * r as i32) as usize * words..];
            let cands = &self.cands[k * words..(k + 1) * words];
            for (w, o) in out[..words].iter_mut().enumerate() {
                *o &= bits_at(cands, (w * 64) as isize + shift) & cols[w];
            }
        }
        out[offs[0] as usize / 64] &= !(1u64 << (offs[0] % 64));
    }
}

/// The 64 bits of `words` from bit `start` on (zeros outside).
#[inline]
fn bits_at(words: &[u64], start: isize) -> u64 {
    let word = |i: isize| {
        usize::try_from(i)
            .ok()
            .and_then(|i| words.get(i))
            .copied()
            .unwrap_or(0)
    };
    let (w, b) = (start.div_euclid(64), start.rem_euclid(64) as u32);
    if b == 0 {
        word(w)
    } else {
        (word(w) >> b) | (word(w + 1) << (64 - b))
    }
}

fn set(words: &mut [u64], bit: usize) {
    words[bit / 64] |= 1 << (bit % 64);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::exact::moves::moved_offsets;
    use crate::search::Budget;
    use crate::{Env, Robot, World};

    /// The body-move sets are exactly the translations `moved_offsets` accepts one at a
    /// time, at reaches whose offset sets take one word, two, and several (shifts across
    /// word boundaries in both directions).
    #[test]
    fn body_targets_are_the_translations_moved_offsets_accepts() {
        let term = Termination::start(Budget::default());
        for reach in [2.5, 5.0, 7.0, 12.0] {
            let env = Env::new(World::empty(40, 40), Robot::new(reach));
            let pk = Packing::new(&env).expect("packs");
            let t = ShapeTables::budgeted(pk, env.reach_sq(), &term)
                .expect("fits")
                .expect("small enough");
            let pad = 40 + 4 * pk.reach_cells() as usize;
            let masks = FootMasks::new(&t, &pk, &vec![true; pad * pad], pad, &term).expect("fits");
            let mut seed = 12345u64;
            let mut pick = || {
                seed = seed
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                t.disc[(seed >> 33) as usize % t.disc.len()]
            };
            let mut accepted = 0;
            for _ in 0..300 {
                let offs = [pick(), pick(), pick(), pick()];
                let rel = offs.map(|o| t.dxy(o));
                let mut got = [0u64; MAX_WORDS];
                masks.body_targets(&offs, &rel, &mut got);
                for o in 0..masks.n {
                    let (ex, ey) = t.dxy(o as u32);
                    let d = (rel[0].0 - ex, rel[0].1 - ey);
                    let want = t.in_reach(o as u32)
                        && d != (0, 0)
                        && moved_offsets(&pk, &t, &rel, o as u32, d).is_some();
                    assert_eq!(
                        got[o / 64] >> (o % 64) & 1 == 1,
                        want,
                        "reach {reach} {offs:?} {o}"
                    );
                    accepted += usize::from(want);
                }
            }
            assert!(accepted > 0, "reach {reach}: some translations pass");
        }
    }
}

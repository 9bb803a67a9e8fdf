//! The world-independent part of the projections for one reach and tension rule.

use super::mask::{first, Mask, Wide};
use super::tables::CellMask;
use super::{Tension, NONE};
use crate::exact::moves::MoveGen;
use crate::exact::offset_tables::{ShapeTables, PAIRS};
use crate::exact::packing::Packing;
use crate::model::geometry::P2;
use crate::model::CORNER_OFFSETS;
use crate::rules::load::{unit, F2};
use crate::search::{Budget, Limit, Reservation, Termination};
use std::sync::OnceLock;

/// A doubled leg direction (exact).
type Dir = [i128; 2];

/// The cross product of two directions.
fn dir_cross(a: Dir, b: Dir) -> i128 {
    a[0] * b[1] - a[1] * b[0]
}

#[derive(Clone, Copy, Debug)]
pub(super) struct BodyMove {
    pub(super) dx: i8,
    pub(super) dy: i8,
    pub(super) pid2: u32,
}

#[derive(Debug)]
pub(super) struct ShapePattern<M> {
    pub(super) i: usize,
    pub(super) j: usize,
    /// Pair id of `(oi, oj)` (index `oi * n + oj`), or `NONE`.
    pub(super) pid: Vec<u32>,
    pub(super) pairs: Vec<(u32, u32)>,
    /// `comp[pid * n + ok]`: the `ol` completing `(oi, oj, ok)`.
    pub(super) comp: Vec<M>,
    /// Per pair, the `ok` with some completion.
    pub(super) nonempty: Vec<M>,
    pub(super) moves_start: Vec<u32>,
    pub(super) moves: Vec<BodyMove>,
    /// Per pair, its listed body moves as one set: the target's offset of foot `i`
    /// (`oi - d`). A body move keeps both feet's cells, so the target is named by it.
    pub(super) move_mask: Vec<M>,
    /// Per pair and listed target (`p * n + oi2`, `oi2` as in `move_mask`), one completion
    /// `[ok, ol]` legal at both ends of the move, the first the scan finds: in a cell
    /// whose free offsets hold both, the move's edge holds without a scan
    /// ([`Shapes::edge_to`]).
    pub(super) witness: Vec<[u8; 2]>,
    /// The foot moves' targets: `[of]`, the `oi` with `(oi, of)` a pair (foot `i`
    /// moving), and `[n + of]`, the `oj` with `(of, oj)` a pair (foot `j` moving).
    pub(super) foot_sets: Vec<M>,
}

impl<M: Mask> ShapePattern<M> {
    fn bytes(&self) -> u64 {
        (self.pid.len() * 4
            + self.pairs.len() * 8
            + (self.comp.len() + self.nonempty.len() + self.move_mask.len() + self.foot_sets.len())
                * M::bytes()
            + self.moves_start.len() * 4
            + self.witness.len() * 2
            + self.moves.len() * std::mem::size_of::<BodyMove>()) as u64
    }
}

/// Precomputed masks for the tension rules.
struct TensionAux<M> {
    /// Sides (bit 0 left, 1 right, 2 below, 3 above) of each offset.
    sides: Vec<u8>,
    /// Per set of sides the other three feet cover (bits as in `sides`), the offsets of
    /// the fourth that cover the rest (the box rule as one mask).
    box_rest: [M; 16],
    /// `pos[(f * n + o) * 4 + l]`: offsets `ol` of foot `l` with `cross(u_f(o), u_l(ol)) > 0`.
    pos: Vec<M>,
    neg: Vec<M>,
    /// Doubled leg directions per foot and offset.
    dirs: Vec<Dir>,
    /// Their unit vectors (`rules::load::unit`, as the load rules compute them).
    units: Vec<F2>,
}

impl<M: Mask> TensionAux<M> {
    fn new(pk: &Packing, disc: &[u32]) -> Self {
        let n = pk.offsets();
        let sides: Vec<u8> = (0..n as u32)
            .map(|o| {
                let (dx, dy) = pk.offset(o);
                u8::from(dx < 0)
                    | u8::from(dx > 0) << 1
                    | u8::from(dy < 0) << 2
                    | u8::from(dy > 0) << 3
            })
            .collect();
        let mut side = [M::ZERO; 4];
        for &o in disc {
            for (s, m) in side.iter_mut().enumerate() {
                if sides[o as usize] >> s & 1 == 1 {
                    *m |= M::bit(o);
                }
            }
        }
        let box_rest = std::array::from_fn(|have: usize| {
            (0..4)
                .filter(|s| have >> s & 1 == 0)
                .fold(M::ALL, |m, s| m & side[s])
        });
        let dirs: Vec<Dir> = (0..4)
            .flat_map(|f| (0..n as u32).map(move |o| (f, o)))
            .map(|(f, o)| leg_dir(f, pk.offset(o)))
            .collect();
        let mut pos = vec![M::ZERO; 4 * n * 4];
        let mut neg = vec![M::ZERO; 4 * n * 4];
        for f in 0..4 {
            for &o in disc {
                let a = dirs[f * n + o as usize];
                for l in 0..4 {
                    for &ol in disc {
                        let b = dirs[l * n + ol as usize];
                        let c = dir_cross(a, b);
                        if c > 0 {
                            pos[(f * n + o as usize) * 4 + l] |= M::bit(ol);
                        } else if c < 0 {
                            neg[(f * n + o as usize) * 4 + l] |= M::bit(ol);
                        }
                    }
                }
            }
        }
        let units = dirs
            .iter()
            .map(|&[x, y]| unit(P2::new(x as i64, y as i64)))
            .collect();
        Self {
            sides,
            box_rest,
            pos,
            neg,
            dirs,
            units,
        }
    }

    fn cross(&self, fa: usize, oa: u32, fb: usize, ob: u32, n: usize) -> i128 {
        dir_cross(
            self.dirs[fa * n + oa as usize],
            self.dirs[fb * n + ob as usize],
        )
    }
}
/// Everything about the six projections that depends only on the reach and the tension
/// rule: which offset pairs of two feet some placement of the other two completes, those
/// completions as bit masks, and the body moves some completion allows at both ends. Built
/// once per reach and rule (a [`TableCache`](crate::exact::TableCache) keeps them) and
/// shared by every table built from them. The masks are `u128` up to reach 5 and four
/// 64-bit words at reach 6 and 7 (`mask.rs`).
#[derive(Debug)]
pub struct PatternShapes {
    pub(super) of: AnyShapes,
}

/// The shapes at one mask width.
#[derive(Debug)]
pub(super) enum AnyShapes {
    /// Up to 128 offsets (reach 5).
    Narrow(Shapes<u128>),
    /// Up to 256 offsets (reach 7).
    Wide(Shapes<Wide<4>>),
}

/// The shapes over masks `M`.
#[derive(Debug)]
pub(super) struct Shapes<M> {
    pub(super) n: usize,
    pub(super) r: i32,
    side: i32,
    /// `cm[(a * n + oa) * 4 + b]`: offsets of foot b compatible with foot a at `oa`.
    cm: Vec<M>,
    colmask: Vec<M>,
    pub(super) disc: Vec<u32>,
    pub(super) disc_mask: M,
    /// The six projections in the order of `PAIRS`, each built at its first use
    /// ([`Shapes::ensure`]): `astar` and `auto` never use the diagonal pairing's two.
    pub(super) pats: Vec<OnceLock<ShapePattern<M>>>,
    pk: Packing,
    tension: Tension,
}

/// Projections built on one thread (index into `PAIRS`, masks) and their reservation.
type Built<M> = (Vec<(usize, ShapePattern<M>)>, Reservation);

/// Doubled direction of foot `f`'s leg at offset `(dx, dy)` from the body.
fn leg_dir(f: usize, (dx, dy): (i32, i32)) -> Dir {
    let (cx, cy) = CORNER_OFFSETS[f];
    [
        i128::from(2 * dx + 1 - 2 * cx),
        i128::from(2 * dy + 1 - 2 * cy),
    ]
}

/// Most offsets the shapes cover: 256, the reach of 7 cells (`(2R+1)^2 = 225`).
pub const MAX_OFFSETS: usize = 256;

impl PatternShapes {
    /// The shapes for a problem's moves (the tension rule of its profile), or `None` where
    /// no table is admissible ([`Tension::of`]) or the reach is above 7 cells (more than
    /// [`MAX_OFFSETS`] offsets).
    pub fn new(moves: &MoveGen<'_>) -> Option<Self> {
        let tension = Tension::of(&moves.problem().profile, &moves.problem().env)?;
        Self::with_tension(&moves.packing(), moves.reach_sq(), tension)
    }

    /// The shapes for a packing's reach and a tension rule, or `None` when the reach is
    /// above 7 cells.
    pub fn with_tension(pk: &Packing, reach_sq: i64, tension: Tension) -> Option<Self> {
        let unlimited = Termination::start(Budget::default());
        let s = Self::budgeted(pk, reach_sq, tension, &unlimited)
            .ok()
            .flatten()?
            .0;
        let all: Vec<usize> = (0..PAIRS.len()).collect();
        s.ensure(&all, build_threads(), &unlimited).ok()?;
        Some(s)
    }

    /// The shared masks of [`with_tension`](Self::with_tension) within a solve's budget,
    /// reserved in the memory ledger before they are built and returned with the
    /// reservation; the projections are built by [`ensure`](Self::ensure) when a table
    /// first needs them.
    pub fn budgeted(
        pk: &Packing,
        reach_sq: i64,
        tension: Tension,
        term: &Termination,
    ) -> Result<Option<(Self, Reservation)>, Limit> {
        let n = pk.offsets();
        let of = if n <= 128 {
            Shapes::budgeted(pk, reach_sq, tension, term)?.map(|(s, h)| (AnyShapes::Narrow(s), h))
        } else if n <= MAX_OFFSETS {
            Shapes::budgeted(pk, reach_sq, tension, term)?.map(|(s, h)| (AnyShapes::Wide(s), h))
        } else {
            None
        };
        Ok(of.map(|(of, h)| (Self { of }, h)))
    }

    /// The tension rule the completions obey.
    pub fn tension(&self) -> Tension {
        match &self.of {
            AnyShapes::Narrow(s) => s.tension,
            AnyShapes::Wide(s) => s.tension,
        }
    }

    /// Builds the projections among `projections` (indices into the six of `PAIRS`) not
    /// built yet, on up to `threads` threads (the result does not depend on it): each
    /// projection's masks are reserved in `term`'s ledger before they are allocated (in
    /// steps of at most 1 MiB), so the build never holds more than the ledger allows, and
    /// the clock is checked for every offset of a projection's first foot and every 64 of
    /// its pairs' body moves (a projection at reach 7 takes some 0.3 s, which ran a 0.2 s
    /// budget past its end when the clock was read between projections only). Returns the
    /// reservation of what it built
    /// (empty when everything was built already).
    pub fn ensure(
        &self,
        projections: &[usize],
        threads: usize,
        term: &Termination,
    ) -> Result<Reservation, Limit> {
        match &self.of {
            AnyShapes::Narrow(s) => s.ensure(projections, threads, term),
            AnyShapes::Wide(s) => s.ensure(projections, threads, term),
        }
    }

    /// Bytes the shapes hold (the projections built so far).
    pub fn bytes(&self) -> u64 {
        match &self.of {
            AnyShapes::Narrow(s) => s.bytes(),
            AnyShapes::Wide(s) => s.bytes(),
        }
    }

    /// The number of configurations of the world whose shape the completions accept,
    /// from the completion masks of the first projection (body, foot1, foot2): per free
    /// body cell, per pair of free offsets, per free `o3`, the free `o4` completing them.
    /// Under `paper` (box rule) these are exactly the legal configurations: a third way to
    /// count them (the tests also count with the constraint checks and with the moves).
    pub fn count_legal(&self, moves: &MoveGen<'_>) -> u64 {
        match &self.of {
            AnyShapes::Narrow(s) => s.count_legal(moves),
            AnyShapes::Wide(s) => s.count_legal(moves),
        }
    }

    /// Valid `(oi, oj)` pairs of each of the six projections (the size of a table is this
    /// times the window's cells); 0 for a projection not built yet ([`Self::ensure`]).
    pub fn pair_counts(&self) -> [usize; 6] {
        let pats = |k: usize| match &self.of {
            AnyShapes::Narrow(s) => s.pats[k].get().map_or(0, |p| p.pairs.len()),
            AnyShapes::Wide(s) => s.pats[k].get().map_or(0, |p| p.pairs.len()),
        };
        std::array::from_fn(pats)
    }

    /// Offsets of the packing the shapes index (`(2R+1)^2`).
    pub(super) fn n(&self) -> usize {
        match &self.of {
            AnyShapes::Narrow(s) => s.n,
            AnyShapes::Wide(s) => s.n,
        }
    }
}

impl<M> Shapes<M> {
    /// Projection `k` (of `PAIRS`); `ensure` has built it.
    #[inline(always)]
    pub(super) fn pat(&self, k: usize) -> &ShapePattern<M> {
        self.pats[k]
            .get()
            .expect("the projections a table uses are ensured before it is built")
    }
}

impl<M: Mask> Shapes<M> {
    /// See [`PatternShapes::budgeted`]; `None` when `M` holds too few bits.
    pub(super) fn budgeted(
        pk: &Packing,
        reach_sq: i64,
        tension: Tension,
        term: &Termination,
    ) -> Result<Option<(Self, Reservation)>, Limit> {
        let n = pk.offsets();
        if n > M::BITS {
            return Ok(None);
        }
        let held = term.reserve((4 * n * 4 * M::bytes() + 2 * n * 4) as u64)?;
        let Some(t) = ShapeTables::new(*pk, reach_sq) else {
            return Ok(None);
        };
        let (r, side) = (pk.reach_cells(), pk.side());
        let mut cm = vec![M::ZERO; 4 * n * 4];
        for a in 0..4 {
            for &oa in &t.disc {
                for b in (0..4).filter(|&b| b != a) {
                    cm[(a * n + oa as usize) * 4 + b] = t
                        .disc
                        .iter()
                        .filter(|&&ob| t.pair_ok(a, oa, b, ob))
                        .fold(M::ZERO, |m, &ob| m | M::bit(ob));
                }
            }
        }
        let all: M = first(n);
        let colmask = (-2 * r..=2 * r)
            .map(|ddx| {
                (0..n as u32)
                    .filter(|&o| (pk.offset(o).0 - ddx).abs() <= r)
                    .fold(M::ZERO, |m, o| m | M::bit(o))
                    & all
            })
            .collect();
        let disc_mask = t.disc.iter().fold(M::ZERO, |m, &o| m | M::bit(o));
        let s = Self {
            n,
            r,
            side,
            cm,
            colmask,
            disc: t.disc.clone(),
            disc_mask,
            pats: PAIRS.iter().map(|_| OnceLock::new()).collect(),
            pk: *pk,
            tension,
        };
        Ok(Some((s, held)))
    }

    /// See [`PatternShapes::ensure`].
    pub(super) fn ensure(
        &self,
        projections: &[usize],
        threads: usize,
        term: &Termination,
    ) -> Result<Reservation, Limit> {
        let mut held = term.reserve(0)?;
        let mut missing: Vec<usize> = projections
            .iter()
            .copied()
            .filter(|&k| k < PAIRS.len() && self.pats[k].get().is_none())
            .collect();
        missing.sort_unstable();
        missing.dedup();
        if missing.is_empty() {
            return Ok(held);
        }
        let aux = TensionAux::new(&self.pk, &self.disc);
        // Under a load every projection tests the same stances with the four-boom test (the
        // shapes' main cost), and once projection 0 is built the others read its
        // completions instead (`tension_filter`). With more projections to build than
        // threads it is built first; with as many (auto's first pairing) testing them side
        // by side ends sooner.
        let derive = matches!(self.tension, Tension::Load(_))
            && self.pats[0].get().is_none()
            && missing.contains(&0)
            && missing.len() > threads.max(1);
        if derive {
            let mut first = term.reserve(0)?;
            let before = first.bytes();
            let p = self.shape_pattern(&self.pk, &aux, 0, 1, &mut first, term)?;
            first.grow(p.bytes().saturating_sub(first.bytes() - before))?;
            let _ = self.pats[0].set(p);
            held.absorb(first);
            missing.retain(|&k| k != 0);
            if missing.is_empty() {
                return Ok(held);
            }
        }
        // Projections `part` of `missing`, one after another, in one reservation.
        let build = |part: &[usize]| -> Result<Built<M>, Limit> {
            let mut held = term.reserve(0)?;
            let mut out = Vec::with_capacity(part.len());
            for &k in part {
                let (i, j) = PAIRS[k];
                let before = held.bytes();
                let p = self.shape_pattern(&self.pk, &aux, i, j, &mut held, term)?;
                // The rest of the projection (pairs, moves) beyond what was reserved while
                // its masks grew.
                held.grow(p.bytes().saturating_sub(held.bytes() - before))?;
                out.push((k, p));
            }
            Ok((out, held))
        };
        let threads = threads.clamp(1, missing.len());
        let parts: Vec<Vec<usize>> = (0..threads)
            .map(|t| missing.iter().copied().skip(t).step_by(threads).collect())
            .collect();
        let results: Vec<Result<_, Limit>> = if threads > 1 {
            std::thread::scope(|scope| {
                let handles: Vec<_> = parts
                    .iter()
                    .map(|part| scope.spawn(|| build(part)))
                    .collect();
                handles
                    .into_iter()
                    .map(|h| h.join().unwrap_or(Err(Limit::Memory)))
                    .collect()
            })
        } else {
            parts.iter().map(|part| build(part)).collect()
        };
        for r in results {
            let (built, part_held) = r?;
            for (k, p) in built {
                // Another solve sharing these shapes may have built it meanwhile: the same
                // masks, either copy serves.
                let _ = self.pats[k].set(p);
            }
            held.absorb(part_held);
        }
        Ok(held)
    }


    fn bytes(&self) -> u64 {
        ((self.cm.len() + self.colmask.len()) * M::bytes() + self.disc.len() * 4) as u64
            + self
                .pats
                .iter()
                .filter_map(OnceLock::get)
                .map(ShapePattern::bytes)
                .sum::<u64>()
    }

    fn count_legal(&self, moves: &MoveGen<'_>) -> u64 {
        let (cells, pk) = (CellMask::new(moves), moves.packing());
        let unlimited = Termination::start(Budget::default());
        if self.ensure(&[0], 1, &unlimited).is_err() {
            return 0;
        }
        let sp = self.pat(0);
        let mut total = 0u64;
        for bi in 0..pk.cells() as u32 {
            let mb = cells.offsets_free(self, &pk, pk.cell(bi));
            for (p, &(oi, oj)) in sp.pairs.iter().enumerate() {
                if !mb.has(oi) || !mb.has(oj) {
                    continue;
                }
                for ok in (sp.nonempty[p] & mb).bits() {
                    total += u64::from((sp.comp[p * self.n + ok as usize] & mb).count());
                }
            }
        }
        total
    }

    #[inline(always)]
    pub(super) fn cm(&self, a: usize, oa: u32, b: usize) -> M {
        self.cm[(a * self.n + oa as usize) * 4 + b]
    }

    #[inline(always)]
    pub(super) fn shift(&self, x: M, dx: i32, dy: i32) -> M {
        x.shifted(dy * self.side + dx) & self.colmask[(dx + 2 * self.r) as usize]
    }

    /// Whether some completion `(ok, ol)` with cells free (`mb`, offsets from `b`) is legal
    /// with pair `p1` at `b` and with pair `p2` at `b + d`.
    pub(super) fn edge(
        &self,
        sp: &ShapePattern<M>,
        p1: usize,
        p2: usize,
        dx: i32,
        dy: i32,
        mb: M,
    ) -> bool {
        let n = self.n;
        let ks = sp.nonempty[p1] & mb & self.shift(sp.nonempty[p2], dx, dy);
        let didx = dy * self.side + dx;
        ks.bits().any(|ok| {
            let other = sp.comp[p2 * n + (ok as i32 - didx) as usize];
            !(sp.comp[p1 * n + ok as usize] & mb & self.shift(other, dx, dy)).is_zero()
        })
    }

    /// [`Self::edge`] of the listed move of pair `p1` to pair `p2` whose target has foot
    /// `i` at offset `oi2`: true at once when the move's witness lies in `mb` (it is a
    /// completion legal at both ends), else the scan: the scan's verdict either way.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    pub(super) fn edge_to(
        &self,
        sp: &ShapePattern<M>,
        p1: usize,
        p2: usize,
        oi2: u32,
        dx: i32,
        dy: i32,
        mb: M,
    ) -> bool {
        let [wk, wl] = sp.witness[p1 * self.n + oi2 as usize];
        (mb.has(u32::from(wk)) && mb.has(u32::from(wl))) || self.edge(sp, p1, p2, dx, dy, mb)
    }

    /// [`Self::edge`] on an open world with the completion that makes it hold (the first
    /// found, as the scan finds it: choosing the one nearest the body cost more in the
    /// shapes than it saved in the tables, reach 7).
    fn edge_witness(
        &self,
        sp: &ShapePattern<M>,
        (p1, p2): (usize, usize),
        (dx, dy): (i32, i32),
    ) -> Option<[u32; 2]> {
        let n = self.n;
        let ks = sp.nonempty[p1] & self.shift(sp.nonempty[p2], dx, dy);
        let didx = dy * self.side + dx;
        ks.bits().find_map(|ok| {
            let other = sp.comp[p2 * n + (ok as i32 - didx) as usize];
            let m = sp.comp[p1 * n + ok as usize] & self.shift(other, dx, dy);
            m.bits().next().map(|ol| [ok, ol])
        })
    }

    /// The `ol` completing `(oi, oj, ok)` (feet `i, j, k`; `l` the fourth) under the
    /// tension rule, given the pairwise-compatible candidates `ml`. Mask operations only:
    /// `box_rest[have]` holds the offsets covering the sides `have` lacks (box rule); `pos`/`neg` the
    /// offsets of foot `l` whose leg turns left/right of a given leg (spanning rule).
    #[allow(clippy::too_many_arguments)]
    fn tension_filter(
        &self,
        aux: &TensionAux<M>,
        (i, oi): (usize, u32),
        (j, oj): (usize, u32),
        (k, ok): (usize, u32),
        l: usize,
        mut ml: M,
    ) -> M {
        match self.tension {
            Tension::Free => ml,
            Tension::Box => {
                let have = aux.sides[oi as usize] | aux.sides[oj as usize] | aux.sides[ok as usize];
                ml & aux.box_rest[usize::from(have)]
            }
            Tension::Spanning => {
                let v = [(i, oi), (j, oj), (k, ok)];
                let n = self.n;
                let pos = |f: usize, o: u32| aux.pos[(f * n + o as usize) * 4 + l];
                let neg = |f: usize, o: u32| aux.neg[(f * n + o as usize) * 4 + l];
                let (mut any_pos, mut any_neg) = (M::ZERO, M::ZERO);
                for (a, &(fa, oa)) in v.iter().enumerate() {
                    // Vector a needs a vector on each side; the other two may provide them.
                    let (mut left, mut right) = (false, false);
                    for (b, &(fb, ob)) in v.iter().enumerate() {
                        if a != b {
                            let c = aux.cross(fa, oa, fb, ob, n);
                            left |= c > 0;
                            right |= c < 0;
                        }
                    }
                    if !left {
                        ml &= pos(fa, oa);
                    }
                    if !right {
                        ml &= neg(fa, oa);
                    }
                    any_pos |= pos(fa, oa);
                    any_neg |= neg(fa, oa);
                }
                // The fourth vector needs one of the three on each side of it too.
                ml & any_pos & any_neg
            }
            Tension::Load(load) => {
                let n = self.n;
                if let Some(p0) = self.pats[0].get().filter(|_| (i, j) != (0, 1)) {
                    return Self::held_in(p0, n, [(i, oi), (j, oj), (k, ok)], l, ml);
                }
                let mut u = [[0.0; 2]; 4];
                for (f, o) in [(i, oi), (j, oj), (k, ok)] {
                    u[f] = aux.units[f * n + o as usize];
                }
                let mut held = M::ZERO;
                for ol in ml.bits() {
                    u[l] = aux.units[l * n + ol as usize];
                    if load.holds_units(&u) {
                        held |= M::bit(ol);
                    }
                }
                held
            }
        }
    }

    /// The offsets of foot `l` in `ml` that complete the three feet `fixed` to a stance
    /// projection 0 (feet 0 and 1) holds: its completions are those the load's test
    /// accepts, so this is that test's verdict, read instead of computed.
    fn held_in(p0: &ShapePattern<M>, n: usize, fixed: [(usize, u32); 3], l: usize, ml: M) -> M {
        let mut offs = [0u32; 4];
        for (f, o) in fixed {
            offs[f] = o;
        }
        let row = |offs: &[u32; 4]| {
            let pid = p0.pid[offs[0] as usize * n + offs[1] as usize];
            (pid != NONE).then(|| p0.comp[pid as usize * n + offs[2] as usize])
        };
        if l == 3 {
            return row(&offs).map_or(M::ZERO, |r| r & ml);
        }
        let mut held = M::ZERO;
        for ol in ml.bits() {
            offs[l] = ol;
            if row(&offs).is_some_and(|r| r.has(offs[3])) {
                held |= M::bit(ol);
            }
        }
        held
    }

    /// Projection `(i, j)`; its completion masks are reserved in `held` before they are
    /// allocated, and `term` is asked for every offset of foot `i` and every 64 pairs'
    /// body moves.
    fn shape_pattern(
        &self,
        pk: &Packing,
        aux: &TensionAux<M>,
        i: usize,
        j: usize,
        held: &mut Reservation,
        term: &Termination,
    ) -> Result<ShapePattern<M>, Limit> {
        let check = || term.exceeded(0, 0).map_or(Ok(()), Err);
        const STEP: u64 = 1 << 20;
        let n = self.n;
        let mut rest = (0..4).filter(|&f| f != i && f != j);
        let (k, l) = (
            rest.next().expect("two left"),
            rest.next().expect("two left"),
        );
        let mut sp = ShapePattern {
            i,
            j,
            pid: vec![NONE; n * n],
            pairs: Vec::new(),
            comp: Vec::new(),
            nonempty: Vec::new(),
            moves_start: Vec::new(),
            moves: Vec::new(),
            move_mask: Vec::new(),
            witness: Vec::new(),
            foot_sets: vec![M::ZERO; 2 * n],
        };
        let row_bytes = (n * M::bytes()) as u64;
        let mut ahead = 0u64;
        let mut row = vec![M::ZERO; n];
        for &oi in &self.disc {
            check()?;
            for oj in self.cm(i, oi, j).bits() {
                let mut ne = M::ZERO;
                row.fill(M::ZERO);
                for ok in (self.cm(i, oi, k) & self.cm(j, oj, k)).bits() {
                    let ml = self.cm(i, oi, l) & self.cm(j, oj, l) & self.cm(k, ok, l);
                    let ml = self.tension_filter(aux, (i, oi), (j, oj), (k, ok), l, ml);
                    if !ml.is_zero() {
                        row[ok as usize] = ml;
                        ne |= M::bit(ok);
                    }
                }
                if !ne.is_zero() {
                    if ahead < row_bytes {
                        held.grow(STEP)?;
                        ahead += STEP;
                    }
                    ahead -= row_bytes;
                    sp.pid[oi as usize * n + oj as usize] = sp.pairs.len() as u32;
                    sp.pairs.push((oi, oj));
                    sp.comp.extend_from_slice(&row);
                    sp.nonempty.push(ne);
                }
            }
        }
        for &(oi, oj) in &sp.pairs {
            sp.foot_sets[oj as usize] |= M::bit(oi);
            sp.foot_sets[n + oi as usize] |= M::bit(oj);
        }
        // The witnesses: a byte per offset, so at most 256 offsets (MAX_OFFSETS).
        held.grow((sp.pairs.len() * n * 2) as u64)?;
        sp.witness = vec![[0; 2]; sp.pairs.len() * n];
        for p1 in 0..sp.pairs.len() {
            if p1 % 64 == 0 {
                check()?;
            }
            sp.moves_start.push(sp.moves.len() as u32);
            let (oi, oj) = sp.pairs[p1];
            let ((ix, iy), (jx, jy)) = (pk.offset(oi), pk.offset(oj));
            // The body steps that keep both feet in the square: `|ix - dx| <= r` and
            // `|jx - dx| <= r` (and the same in y).
            let r = self.r;
            let mut targets = M::ZERO;
            for dy in iy.max(jy) - r..=iy.min(jy) + r {
                for dx in ix.max(jx) - r..=ix.min(jx) + r {
                    if (dx, dy) == (0, 0) {
                        continue;
                    }
                    let q = pk.offset_index(ix - dx, iy - dy) as usize * n
                        + pk.offset_index(jx - dx, jy - dy) as usize;
                    let p2 = sp.pid[q];
                    if p2 == NONE {
                        continue;
                    }
                    if let Some([ok, ol]) =
                        self.edge_witness(&sp, (p1, p2 as usize), (dx, dy))
                    {
                        sp.moves.push(BodyMove {
                            dx: dx as i8,
                            dy: dy as i8,
                            pid2: p2,
                        });
                        let oi2 = pk.offset_index(ix - dx, iy - dy);
                        targets |= M::bit(oi2);
                        sp.witness[p1 * n + oi2 as usize] = [ok as u8, ol as u8];
                    }
                }
            }
            sp.move_mask.push(targets);
        }
        sp.moves_start.push(sp.moves.len() as u32);
        Ok(sp)
    }
}

/// Threads a build uses when its caller does not say: up to two.
pub(super) fn build_threads() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get().min(2))
}

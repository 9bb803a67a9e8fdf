//! What a projected move costs: one action level per move (foot moves 2, body moves 1, in
//! doubled units), or execution time, lower bounds on the action durations of the motion
//! model in whole [`TimeWeights::unit_us`] units.
//!
//! **Time weights are admissible.** A foot move's duration depends on that foot's offsets
//! alone (release, retract, swivel, extend and grasp of its own boom), so the projection
//! holding the foot gets all of it, rounded down, and the other projection of the pairing
//! nothing. A body move is at least as long as its own speed-and-acceleration ramp over its
//! length and, its booms being at rest at both ends, as each boom's length and angle ramps
//! (the swept angle is at least the angle between the boom's two directions): the projection
//! of feet `i, j` takes the largest of the body's ramp and the ramps of booms `i` and `j`,
//! halved and rounded down, so the two projections of a pairing never add up to more than
//! the larger of their two bounds. A pairing's sum is then at most a path's time.

use crate::exact::packing::Packing;
use crate::exact::time::{foot_duration, micros_down};
use crate::motion::{body_lower_bound, boom, Limits, Ramp};
use crate::{Cell, Config, Limb};
use std::hash::{Hash, Hasher};
use std::sync::Arc;

/// The cost of the projected moves.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum TableCost {
    /// Action levels: the exact action bound (`u8` distances).
    Actions,
    /// Execution time (`u16` distances in units of `unit_us`).
    Time(Arc<TimeWeights>),
}

impl TableCost {
    /// Execution time under `lim`, for offsets packed by `pk`.
    pub fn time(lim: Limits, pk: &Packing) -> Self {
        TableCost::Time(Arc::new(TimeWeights::new(lim, pk)))
    }
}

/// Time weights for one reach and motion model.
#[derive(Clone, Debug)]
pub struct TimeWeights {
    /// Microseconds per stored unit.
    pub unit_us: u64,
    lim: Limits,
    /// Foot-move costs in units by `[foot][from offset][to offset]`.
    foot: Vec<u16>,
    /// The limits the weights read, as bits (what they are keyed by).
    bits: [u64; 8],
}

impl PartialEq for TimeWeights {
    fn eq(&self, o: &Self) -> bool {
        self.unit_us == o.unit_us && self.bits == o.bits && self.foot.len() == o.foot.len()
    }
}

impl Eq for TimeWeights {}

impl Hash for TimeWeights {
    fn hash<H: Hasher>(&self, h: &mut H) {
        (self.unit_us, self.bits, self.foot.len()).hash(h);
    }
}

/// Units to whole microseconds: 50 ms, below 0.5% of the shortest action at the defaults
/// (a foot move takes at least 3 s), and up to 3,276 s per projection in a `u16`.
pub const TIME_UNIT_US: u64 = 50_000;

impl TimeWeights {
    /// The weights under `lim` for offsets packed by `pk`.
    pub fn new(lim: Limits, pk: &Packing) -> Self {
        let n = pk.offsets();
        let mut foot = Vec::with_capacity(4 * n * n);
        for i in 0..4 {
            for a in 0..n as u32 {
                for b in 0..n as u32 {
                    let d = foot_duration(&lim, pk, i, a, b);
                    foot.push(Self::units(micros_down(d), TIME_UNIT_US));
                }
            }
        }
        let bits = [
            lim.boom_min,
            lim.extend_speed,
            lim.extend_accel,
            lim.swivel_rate,
            lim.swivel_accel,
            lim.body_speed,
            lim.body_accel,
            lim.release_s + lim.grasp_s,
        ]
        .map(f64::to_bits);
        Self {
            unit_us: TIME_UNIT_US,
            lim,
            foot,
            bits,
        }
    }

    fn units(us: u64, unit: u64) -> u16 {
        (us / unit).min(u64::from(u16::MAX - 2)) as u16
    }

    /// Foot `i` from offset `a` to `b`, in units.
    pub(super) fn foot(&self, n: usize, i: usize, a: u32, b: u32) -> u16 {
        self.foot[(i * n + a as usize) * n + b as usize]
    }

    /// The share of projection `(i, j)` of a body move by `(dx, dy)` with feet `i, j` on
    /// offsets `oi, oj` before it, in units.
    pub(super) fn body(
        &self,
        pk: &Packing,
        (i, j): (usize, usize),
        (oi, oj): (u32, u32),
        (dx, dy): (i32, i32),
    ) -> u16 {
        let lim = &self.lim;
        let at = |o: u32| {
            let (x, y) = pk.offset(o);
            Cell::new(x, y)
        };
        let mut feet = Config::default_stance(Cell::new(0, 0)).feet;
        feet[i] = at(oi);
        feet[j] = at(oj);
        let from = Config::new(feet, Cell::new(0, 0));
        let to = from.with(Limb::Body, Cell::new(dx, dy));
        let length = f64::from(dx * dx + dy * dy).sqrt();
        let mut t = body_lower_bound(lim, length);
        for k in [i, j] {
            let (a, b) = (boom(&from, k), boom(&to, k));
            let stretch = Ramp::new(
                (a.length - b.length).abs(),
                lim.extend_speed,
                lim.extend_accel,
            );
            let mut turn = (a.angle - b.angle).abs();
            if turn > std::f64::consts::PI {
                turn = 2.0 * std::f64::consts::PI - turn;
            }
            let swivel = Ramp::new(turn, lim.swivel_rate, lim.swivel_accel);
            t = t.max(stretch.duration()).max(swivel.duration());
        }
        Self::units(micros_down(t) / 2, self.unit_us)
    }
}

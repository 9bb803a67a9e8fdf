//! Risk as the cost of the exact searches: each action costs `-ln` of the probability
//! that the grasps it loads hold ([`crate::motion::action_ln_hold`], the very term of
//! [`Trajectory::ln_success`](crate::motion::Trajectory::ln_success)), so a plan's cost is
//! `-ln` of its success probability less the start stance's constant term, and the least
//! cost is the most likely plan (docs/motion.md, "Success probability").
//!
//! **Units.** Whole units of `1e-8` nats rounded down ([`risk_units`]): never more than the real
//! `-ln p`, so a bound on costs is a bound on `-ln p` and `--min-success` prunes nothing
//! that reaches its threshold. Ties are broken by fewer actions: an action costs
//! `units * TIE + 1` ([`action_cost`]), lexicographic for plans of fewer than [`TIE`]
//! actions. A plan the search calls optimal has `-ln p` within `1e-8` per action of the
//! least (in probability, a factor `1 - 1e-8` per action), among plans whose every action
//! holds with probability at least `e^-100` ([`CAP_NATS`]).
//!
//! **The heuristic** (consistent): every action ends in a stance of four gripping booms
//! that balances the body's load `W`, so the four tensions sum to at least
//! `max(|W|, 4 tension_min)` (`|W| = |sum t_i u_i| <= sum t_i`) and each is at least
//! `tension_min`. `-ln Phi((mu - t) / sd)` is convex and increasing in `t`, so with one
//! strength for every cell the action costs at least `4 (-ln Phi((mu - t*) / sd))` with
//! `t* = max(tension_min, |W| / 4)` (Jensen); with per-cell strengths, at least four
//! times the least `-ln Phi((mu_c - tension_min) / sd_c)` over the cells. `h` is the action
//! heuristic times that least action cost: consistent, since each action lowers the action
//! heuristic by at most 1 and costs at least as much.

use super::packing::Packing;
use crate::model::GraspTable;
use crate::motion::{action_ln_hold, stance_ln_hold, Limits, Trajectory};
use crate::search::KeyMap;
use crate::{Config, Env};
use std::cell::RefCell;

/// Cost units per nat.
pub const UNITS_PER_NAT: f64 = 1e8;

/// The tie-break factor: an action costs `risk units * TIE + 1`.
pub const TIE: u64 = 4096;

/// `-ln p` of one action above this counts as this (an action that almost surely fails:
/// its plan succeeds with probability below `e^-100`, 4e-44). It keeps sums of costs far
/// from the search's `u64` range.
pub const CAP_NATS: f64 = 100.0;

/// `-ln p` in whole units, rounded down (a lower bound), capped at [`CAP_NATS`].
pub fn risk_units(ln_p: f64) -> u64 {
    let x = -ln_p;
    let x = if x < CAP_NATS { x.max(0.0) } else { CAP_NATS };
    (x * UNITS_PER_NAT).floor() as u64
}

/// The search cost of an action of `ln p`: its units, then one for the action.
pub fn action_cost(ln_p: f64) -> u64 {
    risk_units(ln_p) * TIE + 1
}

/// Action costs under one world's motion limits and grasp strengths.
pub struct RiskCosts {
    lim: Limits,
    grasp: GraspTable,
    pk: Packing,
    min_action: u64,
    /// With one strength for every cell an action's cost depends on its shape alone
    /// (computed in the body's frame): costs by (the four foot offsets, the move).
    shapes: Option<RefCell<KeyMap<(u64, u32), u64>>>,
}

/// Action costs remembered, at most (each about 24 bytes); later ones are computed each
/// time (the same values).
const MAX_CACHE: usize = 1 << 21;

impl RiskCosts {
    /// Costs under `lim` and the world's grasps of `env`, for configurations packed by `pk`.
    pub fn new(lim: Limits, env: &Env, pk: Packing) -> Self {
        let grasp = grasps(&lim, env);
        let min_action = min_action_cost(&lim, &grasp);
        let shapes = (!grasp.has_overrides()).then(|| RefCell::new(KeyMap::default()));
        Self {
            lim,
            grasp,
            pk,
            min_action,
            shapes,
        }
    }

    /// `ln` of the probability that the grasps of the action `from` to `to` hold; `-inf`
    /// when it is not one action or no tensions hold the body.
    pub fn ln_hold(&self, from: &Config, to: &Config) -> f64 {
        ln_hold(&self.lim, &self.grasp, from, to)
    }

    /// The cost of the action between two packed keys.
    pub fn cost(&self, from: u64, to: u64) -> u64 {
        let compute = || action_cost(self.ln_hold(&self.pk.decode(from), &self.pk.decode(to)));
        let Some(cache) = &self.shapes else {
            return compute();
        };
        let k = self.shape_key(from, to);
        if let Some(&c) = cache.borrow().get(&k) {
            return c;
        }
        let c = compute();
        let mut m = cache.borrow_mut();
        if m.len() < MAX_CACHE {
            m.insert(k, c);
        }
        c
    }

    /// The shape of the action between two keys: its four foot offsets, then the body's
    /// move or (top bit set) the foot that moves and its new offset.
    fn shape_key(&self, from: u64, to: u64) -> (u64, u32) {
        let (b0, o0) = self.pk.unpack(from);
        let (b1, o1) = self.pk.unpack(to);
        // Offsets are below 2^16 (reach at most 64: 129^2 of them).
        let feet = o0
            .iter()
            .enumerate()
            .fold(0u64, |k, (i, &o)| k | u64::from(o) << (16 * i));
        if b0 == b1 {
            let i = (0..4).find(|&i| o0[i] != o1[i]).unwrap_or(0);
            return (feet, 1 << 31 | (i as u32) << 16 | o1[i]);
        }
        let (c0, c1) = (self.pk.cell(b0), self.pk.cell(b1));
        let r2 = 2 * self.pk.reach_cells();
        let side = 2 * r2 + 1;
        (feet, ((c1.y - c0.y + r2) * side + c1.x - c0.x + r2) as u32)
    }

    /// A lower bound on any action's cost, never exact (the search costs exactly only the
    /// edges it expands or compares).
    pub fn estimate(&self, _from: u64, _to: u64) -> (u64, bool) {
        (self.min_action, false)
    }

    /// The least cost of any action (module notes).
    pub fn min_action(&self) -> u64 {
        self.min_action
    }

    /// The admissible, consistent heuristic from the action heuristic's value `actions`
    /// ([`crate::search::DEAD_END`] where no plan exists).
    pub fn h(&self, actions: u32) -> u64 {
        if actions == crate::search::DEAD_END {
            return u64::MAX;
        }
        u64::from(actions).saturating_mul(self.min_action)
    }

    /// Under `--min-success p` from `start`: the largest cost of a plan of success at least
    /// `p`, plus one (nodes whose `g + h` reaches it are dropped), `None` for `p = 0`. The
    /// plan's success is the start stance's term times `e^-(its actions' -ln p)`, so its
    /// actions have `-ln p' <= ln s0 - ln p`, at most `floor` of that in units (costs are
    /// rounded down), and fewer than [`TIE`] actions add less than one unit's worth.
    pub fn bound_for(&self, p: f64, start: &Config) -> Option<u64> {
        if p <= 0.0 {
            return None;
        }
        let nats = stance_ln_hold(&self.lim, &self.grasp, start) - p.ln();
        // `as` saturates: a budget beyond u64 prunes nothing.
        let units = (nats.max(0.0) * UNITS_PER_NAT).floor() as u64;
        Some(units.saturating_add(1).saturating_mul(TIE))
    }
}

/// `ln` of the probability that the grasps of the action `from` to `to` hold under `lim`
/// and `grasp` ([`action_ln_hold`]); `-inf` when it is not one action.
fn ln_hold(lim: &Limits, grasp: &GraspTable, from: &Config, to: &Config) -> f64 {
    action_ln_hold(lim, grasp, from, to)
}

/// The world's grasp strengths for booms of `lim`.
fn grasps(lim: &Limits, env: &Env) -> GraspTable {
    GraspTable::new(env.world().grasp.as_ref(), lim.tension_max)
}

/// The search cost of the plan through `states` (one after each action) from `start`: the
/// sum of its actions' costs.
pub fn plan_risk_cost(lim: &Limits, env: &Env, start: Config, states: &[Config]) -> u64 {
    let grasp = grasps(lim, env);
    let mut cur = start;
    states.iter().fold(0u64, |sum, s| {
        let c = action_cost(ln_hold(lim, &grasp, &cur, s));
        cur = *s;
        sum.saturating_add(c)
    })
}

/// The success probability of the plan through `states` from `start` under `lim` and the
/// world's grasps: its trajectory's [`Trajectory::success`] (0 for states that are not one
/// action apart).
pub fn plan_success(lim: &Limits, env: &Env, start: Config, states: &[Config]) -> f64 {
    Trajectory::with_grasp(*lim, grasps(lim, env), start, states).map_or(0.0, |t| t.success())
}

/// The least cost of an action under `lim` and `grasp` (module notes), scaled down by
/// `1e-9` before rounding so that floating point never lets it exceed a real cost.
fn min_action_cost(lim: &Limits, grasp: &GraspTable) -> u64 {
    let neg_ln = |g: crate::model::physical::GraspStrength, t: f64| {
        -crate::motion::ln_hold_probability(g, t)
    };
    let lo = lim.tension_min.max(0.0);
    let per_boom = if grasp.has_overrides() {
        grasp
            .strengths()
            .map(|g| neg_ln(g, lo))
            .fold(f64::INFINITY, f64::min)
    } else {
        let w = lim.body_load();
        let t = lo.max((w[0] * w[0] + w[1] * w[1]).sqrt() / 4.0);
        neg_ln(grasp.at(crate::Cell::new(0, 0)), t)
    };
    let nats = 4.0 * per_boom * (1.0 - 1e-9);
    if !nats.is_finite() || nats <= 0.0 {
        return 1;
    }
    risk_units(-nats) * TIE + 1
}

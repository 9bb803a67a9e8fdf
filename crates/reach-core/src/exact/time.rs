//! Execution time as the cost of the exact searches: each action's duration under the
//! motion model in whole microseconds ([`TimeCosts`]), and an admissible, consistent
//! heuristic in the same unit (`TimeHeuristic`, crate-internal).
//!
//! **Why whole microseconds, rounded up.** Durations are `f64`s computed from `+ - * /
//! sqrt` (deterministic on every IEEE-754 machine), but a sum of `f64`s depends on its
//! order, so two paths of equal time could compare unequal, and a heuristic that is
//! consistent in real numbers could fail by an ulp. Whole numbers add exactly. An action
//! costs `ceil(duration * 1e6)`: never less than its duration, so a plan's cost is its
//! execution time rounded up by less than 1 us per action, and the plan the search returns
//! is time-optimal to within that rounding (its time is at most the optimum plus 1 us per
//! action of the optimal plan). Durations are computed in the body's own frame (the body
//! cell at the origin), so an action's cost depends on the feet's offsets and the move
//! only, not on where in the world it happens.
//!
//! **The heuristic** (`docs/search.md` has the proof): the larger of
//! - the action heuristic (pattern tables or per-part bound) times the least duration of
//!   any action, and
//! - per foot, the fewest actions its distance to its goal cell needs times the least
//!   duration of a foot move; plus, for the body, the larger of its fewest actions times
//!   the least body move and its own speed-and-acceleration ramp over the straight
//!   distance to its goal.
//!
//! Every constant is a lower bound scaled down by [`MARGIN`] before it is rounded down, so
//! the last bits of floating point can never make it exceed a true duration.

use super::cache::HeldTables;
use super::heuristic::{actions_for, Heuristic, Recalls};
use super::packing::Packing;
use super::patterns::{PatternGoal, Recall};
use crate::motion::{action_duration, body_lower_bound, foot_move_lower_bound, Limits};
use crate::search::KeyMap;
use crate::{Cell, Config, Env, Limb};
use std::cell::RefCell;

/// Relative slack of the heuristic's constants: far above the relative rounding error of
/// the few `f64` operations behind a duration (below 1e-14), far below anything that
/// weakens the bound (1.5 us on a 1500 s plan).
pub const MARGIN: f64 = 1e-9;

/// Whole microseconds, rounded up: an action's cost.
pub fn micros_up(seconds: f64) -> u64 {
    (seconds * 1e6).ceil() as u64
}

/// A lower bound in whole microseconds, scaled by `1 - MARGIN` and rounded down.
pub(crate) fn micros_down(seconds: f64) -> u64 {
    (seconds * 1e6 * (1.0 - MARGIN)).floor().max(0.0) as u64
}

/// Offsets up to which foot-move costs are tabulated (reach 10: 441 offsets, 6 MB).
const MAX_TABLE_OFFSETS: usize = 441;

/// Body-move costs remembered, at most (each about 24 bytes): the cache stops growing
/// there and later body moves are computed each time (the same values).
const MAX_BODY_CACHE: usize = 1 << 20;

/// Action costs in whole microseconds for one world's packing, from the motion limits.
pub struct TimeCosts {
    lim: Limits,
    pk: Packing,
    /// Foot-move costs by `[foot][from offset][to offset]` (empty for long reaches).
    foot: Vec<u64>,
    /// Body-move costs by (the four foot offsets, the move's offset).
    body: RefCell<KeyMap<(u64, u32), u64>>,
}

/// The duration (s) of foot `i`'s move from offset `a` to offset `b` of the body: it
/// depends on that foot alone (its own boom's release, retract, swivel, extend, grasp).
pub(crate) fn foot_duration(lim: &Limits, pk: &Packing, i: usize, a: u32, b: u32) -> f64 {
    let at = |o: u32| {
        let (x, y) = pk.offset(o);
        Cell::new(x, y)
    };
    let mut feet = Config::default_stance(Cell::new(0, 0)).feet;
    feet[i] = at(a);
    let from = Config::new(feet, Cell::new(0, 0));
    action_duration(lim, &from, Limb::FEET[i], at(b))
}

/// The configuration of `key` in the body's own frame: the body on the origin.
fn local(pk: &Packing, key: u64) -> Config {
    let (_, offs) = pk.unpack(key);
    let f = |i: usize| {
        let (dx, dy) = pk.offset(offs[i]);
        Cell::new(dx, dy)
    };
    Config::new([f(0), f(1), f(2), f(3)], Cell::new(0, 0))
}

impl TimeCosts {
    /// Costs under `lim` for configurations packed by `pk`.
    pub fn new(lim: Limits, pk: Packing) -> Self {
        let n = pk.offsets();
        let mut foot = Vec::new();
        if n <= MAX_TABLE_OFFSETS {
            foot.reserve(4 * n * n);
            for i in 0..4 {
                for a in 0..n as u32 {
                    for b in 0..n as u32 {
                        foot.push(micros_up(foot_duration(&lim, &pk, i, a, b)));
                    }
                }
            }
        }
        Self {
            lim,
            pk,
            foot,
            body: RefCell::new(KeyMap::default()),
        }
    }

    /// The limits the costs are computed under.
    pub fn limits(&self) -> &Limits {
        &self.lim
    }

    /// The cost of the action from `from` to `to`, `(cost, true)`, when it is at hand (a
    /// foot move, a body move costed before); else `(lower bound, false)`: the body's own
    /// ramp over the move's length, which costs no path parameterisation.
    pub fn estimate(&self, from: u64, to: u64) -> (u64, bool) {
        let (b0, o0) = self.pk.unpack(from);
        let (b1, _) = self.pk.unpack(to);
        if b0 == b1 {
            return (self.cost(from, to), true);
        }
        let k = self.body_key(b0, b1, o0);
        if let Some(&c) = self.body.borrow().get(&k) {
            return (c, true);
        }
        let (c0, c1) = (self.pk.cell(b0), self.pk.cell(b1));
        let length = (c0.dist_sq(c1) as f64).sqrt();
        (micros_down(body_lower_bound(&self.lim, length)), false)
    }

    /// The key of a body move in the cache: the four foot offsets and the move's offset.
    fn body_key(&self, b0: u32, b1: u32, offs: [u32; 4]) -> (u64, u32) {
        let (c0, c1) = (self.pk.cell(b0), self.pk.cell(b1));
        let (dx, dy) = (c1.x - c0.x, c1.y - c0.y);
        // A body move reaches at most 2R cells in each direction.
        let r2 = 2 * self.pk.reach_cells();
        let side = 2 * r2 + 1;
        let delta = ((dy + r2) * side + dx + r2) as u32;
        // Offsets are below 2^16 (reach at most 64: 129^2 of them).
        let feet = offs
            .iter()
            .enumerate()
            .fold(0u64, |k, (i, &o)| k | u64::from(o) << (16 * i));
        (feet, delta)
    }

    /// The cost of the action from `from` to `to` (packed keys one move apart).
    pub fn cost(&self, from: u64, to: u64) -> u64 {
        let (b0, o0) = self.pk.unpack(from);
        let (b1, o1) = self.pk.unpack(to);
        if b0 == b1 {
            let Some(i) = (0..4).find(|&i| o0[i] != o1[i]) else {
                return 0;
            };
            if !self.foot.is_empty() {
                let n = self.pk.offsets();
                return self.foot[(i * n + o0[i] as usize) * n + o1[i] as usize];
            }
            let (dx, dy) = self.pk.offset(o1[i]);
            let d = action_duration(
                &self.lim,
                &local(&self.pk, from),
                Limb::FEET[i],
                Cell::new(dx, dy),
            );
            return micros_up(d);
        }
        let (c0, c1) = (self.pk.cell(b0), self.pk.cell(b1));
        let (dx, dy) = (c1.x - c0.x, c1.y - c0.y);
        let k = self.body_key(b0, b1, o0);
        if let Some(&c) = self.body.borrow().get(&k) {
            return c;
        }
        let d = action_duration(
            &self.lim,
            &local(&self.pk, from),
            Limb::Body,
            Cell::new(dx, dy),
        );
        let c = micros_up(d);
        let mut cache = self.body.borrow_mut();
        if cache.len() < MAX_BODY_CACHE {
            cache.insert(k, c);
        }
        c
    }

    /// The plan cost of a sequence of configurations (the start first).
    pub fn path_cost(&self, keys: impl IntoIterator<Item = u64>) -> u64 {
        let mut it = keys.into_iter();
        let Some(mut prev) = it.next() else { return 0 };
        let mut total = 0u64;
        for k in it {
            total = total.saturating_add(self.cost(prev, k));
            prev = k;
        }
        total
    }
}

/// The cost of one action of a plan in whole microseconds (what the time searches add up),
/// computed in the body's own frame as [`TimeCosts`] does.
pub fn action_cost(lim: &Limits, from: &Config, limb: Limb, to: Cell) -> u64 {
    let b = from.body;
    let rel = |c: Cell| Cell::new(c.x - b.x, c.y - b.y);
    let local = Config::new(from.feet.map(rel), Cell::new(0, 0));
    micros_up(action_duration(lim, &local, limb, rel(to)))
}

/// What [`TimeHeuristic::h_near`] remembers between calls.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct TimeRecalls {
    actions: Recalls,
    timed: Recall,
}

/// The execution-time heuristic in whole microseconds (see the module notes).
pub(crate) struct TimeHeuristic {
    actions: Heuristic,
    /// Pattern tables weighted by action durations toward the same goal, when built.
    timed: Option<HeldTables>,
    goal: PatternGoal,
    /// The least cost of any action.
    min_action: u64,
    /// The least cost of a foot move.
    foot: u64,
    /// The least cost of a body move (one cell at least).
    body_step: u64,
    /// Whether [`Self::one_move`] is subadditive under these limits (see there).
    one_move_subadditive: bool,
    lim: Limits,
    reach_sq: i64,
}

impl TimeHeuristic {
    /// The heuristic toward `goal` from the action heuristic `actions` (built toward the
    /// same goal), under `lim`.
    pub(crate) fn new(actions: Heuristic, goal: PatternGoal, lim: Limits, env: &Env) -> Self {
        let foot = micros_down(foot_move_lower_bound(&lim));
        let body_step = micros_down(body_lower_bound(&lim, 1.0));
        let ramp =
            |d: f64| crate::motion::Ramp::new(d, lim.extend_speed, lim.extend_accel).duration();
        let s0 = crate::motion::SHORTEST_LEG - lim.boom_min;
        let c = 2.0 * lim.boom_min + s0;
        let fixed = lim.release_s + lim.grasp_s + ramp(s0);
        Self {
            actions,
            timed: None,
            goal,
            min_action: foot.min(body_step),
            foot,
            body_step,
            one_move_subadditive: ramp(c) <= fixed,
            lim,
            reach_sq: env.reach_sq(),
        }
    }

    /// Adds time-weighted pattern tables toward the same goal: the bound becomes the larger
    /// of theirs and the rest (`docs/search.md`, "Time-weighted tables").
    pub(crate) fn with_tables(mut self, timed: Option<HeldTables>) -> Self {
        self.timed = timed;
        self
    }

    /// The least time (s) of one foot move that carries a foot by `dist` cells. With `S`
    /// the shoulder and `A`, `B` the old and new foot centres, the move retracts by
    /// `x = |SA| - boom_min` and extends by `y = |SB| - boom_min`, both at least
    /// `s0 = sqrt(2)/2 - boom_min`, and `x + y >= |AB| - 2 boom_min` (triangle inequality).
    /// The ramp time `T` is concave, so `T(x) + T(y)` is least at an end of that range:
    /// `T(s0) + T(max(s0, dist - 2 boom_min - s0))`; release and grasp add their times and
    /// the swivel at least 0. It is subadditive (`g(a + b) <= g(a) + g(b)`, so a foot's
    /// term drops by no more than a move costs) when `T(2 boom_min + s0)` is at most the
    /// constant part, which [`Self::new`] checks (true of the defaults).
    fn one_move(&self, dist: f64) -> f64 {
        let lim = &self.lim;
        let ramp =
            |d: f64| crate::motion::Ramp::new(d, lim.extend_speed, lim.extend_accel).duration();
        let s0 = crate::motion::SHORTEST_LEG - lim.boom_min;
        let c = 2.0 * lim.boom_min + s0;
        lim.release_s + lim.grasp_s + ramp(s0) + ramp(s0.max(dist - c))
    }

    /// `h` of a key in microseconds; `u64::MAX` where no plan exists.
    pub(crate) fn h(&self, env: &Env, pk: &Packing, key: u64) -> u64 {
        self.h_near(env, pk, key, &mut TimeRecalls::default())
    }

    /// [`Self::h`], reading again only the pattern tables whose parts differ from the key
    /// `recalls` was last given (see [`Heuristic::h_near`]).
    pub(crate) fn h_near(&self, env: &Env, pk: &Packing, key: u64, recalls: &mut TimeRecalls) -> u64 {
        let a = self.actions.h_near(env, pk, key, &mut recalls.actions);
        if a == crate::search::DEAD_END {
            return u64::MAX;
        }
        let by_actions = u64::from(a) * self.min_action;
        let timed = match &self.timed {
            Some(t) => match t.tables.time_us_recalled(pk, key, &mut recalls.timed) {
                Some(v) => v,
                None => return u64::MAX,
            },
            None => 0,
        };
        by_actions.max(timed).max(self.parts(&pk.decode(key)))
    }

    /// The per-part time bound of a configuration.
    pub(crate) fn parts(&self, c: &Config) -> u64 {
        let (goal_body, feet) = match &self.goal {
            PatternGoal::Config(g) => {
                let f: u64 = (0..4)
                    .map(|i| {
                        let dsq = c.feet[i].dist_sq(g.feet[i]);
                        let by_moves = u64::from(actions_for(dsq, self.reach_sq)) * self.foot;
                        if dsq == 0 || !self.one_move_subadditive {
                            return by_moves;
                        }
                        by_moves.max(micros_down(self.one_move((dsq as f64).sqrt())))
                    })
                    .sum();
                (g.body, f)
            }
            PatternGoal::Body(b) => (*b, 0),
        };
        let dsq = c.body.dist_sq(goal_body);
        let moves = u64::from(actions_for(dsq, self.reach_sq)) * self.body_step;
        let ramp = micros_down(body_lower_bound(&self.lim, (dsq as f64).sqrt()));
        feet + moves.max(ramp)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::exact::heuristic::HeuristicKind;
    use crate::exact::moves::MoveGen;
    use crate::exact::patterns::{TableCost, TableSpec, ALL_PAIRINGS};
    use crate::exact::TableCache;
    use crate::planner::Problem;
    use crate::search::{Budget, Termination};
    use crate::{Profile, Rect, Robot, World};
    use std::cmp::Reverse;
    use std::collections::{BinaryHeap, HashMap};

    /// The legal moves into `c` (its predecessors `p`, with `p -> c` legal), each with the
    /// cost of the action from `p`: every cell within reach is tried, `check_move` decides.
    fn into(env: &Env, rules: &Profile, lim: &Limits, c: &Config) -> Vec<(Config, u64)> {
        let mut out = Vec::new();
        for limb in Limb::ALL {
            let around = if limb == Limb::Body {
                c.feet[0]
            } else {
                c.body
            };
            for from in env.cells_within_reach(around) {
                if from == c.get(limb) {
                    continue;
                }
                let p = c.with(limb, from);
                if !rules.is_legal(env, &p) || rules.check_move(env, &p, limb, c.get(limb)).is_err()
                {
                    continue;
                }
                let b = p.body;
                let rel = |x: Cell| Cell::new(x.x - b.x, x.y - b.y);
                let local = Config::new(p.feet.map(rel), Cell::new(0, 0));
                let d = action_duration(lim, &local, limb, rel(c.get(limb)));
                out.push((p, (d * 1e6).ceil() as u64));
            }
        }
        out
    }

    /// Exact time-to-go to `goal` of every configuration within `cap` microseconds of it:
    /// Dijkstra backwards over all legal configurations, independent of the packing, the
    /// move tables and the search kernel.
    fn time_to_go(
        env: &Env,
        rules: &Profile,
        lim: &Limits,
        goal: Config,
        cap: u64,
    ) -> HashMap<Config, u64> {
        let mut d = HashMap::from([(goal, 0u64)]);
        let mut heap = BinaryHeap::from([Reverse((0u64, goal))]);
        while let Some(Reverse((dc, c))) = heap.pop() {
            if d[&c] < dc {
                continue;
            }
            for (p, cost) in into(env, rules, lim, &c) {
                let dp = dc + cost;
                if dp <= cap && d.get(&p).is_none_or(|&old| dp < old) {
                    d.insert(p, dp);
                    heap.push(Reverse((dp, p)));
                }
            }
        }
        d
    }

    /// `h(s) <= time-to-go(s)` for every configuration within the cap of the goal, and
    /// `h(p) <= cost(p, c) + h(c)` along every legal move between them, for both
    /// heuristics the time searches build on and both profiles.
    #[test]
    fn time_heuristic_is_admissible_and_consistent_on_small_worlds() {
        let worlds = [
            (World::empty(5, 5), 2.0, Cell::new(2, 2)),
            (
                World {
                    width: 6,
                    height: 5,
                    obstacles: vec![Rect::new(Cell::new(3, 2), Cell::new(4, 3))],
                    anchors: None,
                    stations: Vec::new(),
                    grasp: None,
                },
                2.0,
                Cell::new(1, 1),
            ),
        ];
        let mut checked = 0usize;
        let mut tight = 0usize;
        // Per world and profile: whether the time tables were built, and how many
        // configurations they bring within 10% of their time-to-go.
        let mut timed_tight = Vec::new();
        for (world, reach, body) in worlds {
            let env = Env::new(world, Robot::new(reach));
            let lim = Limits::defaults(env.robot());
            for name in [crate::ProfileName::Paper, crate::ProfileName::Strict] {
                let rules = Profile::new(name);
                let goal = Config::default_stance(body);
                assert!(rules.is_legal(&env, &goal));
                let cap = 120_000_000; // 120 s: every configuration within several actions
                let d = time_to_go(&env, &rules, &lim, goal, cap);
                let p = Problem::new(env.clone(), Profile::new(name), goal, goal);
                let pk = Packing::new(&env).unwrap();
                let moves = MoveGen::new(&p, pk);
                let cache = TableCache::new();
                let term = Termination::start(Budget::default());
                for kind in [HeuristicKind::Parts, HeuristicKind::Patterns] {
                    let g = PatternGoal::Config(goal);
                    let window = (
                        Cell::new(0, 0),
                        Cell::new(env.world().width - 1, env.world().height - 1),
                    );
                    let spec = TableSpec::new(g, window, ALL_PAIRINGS);
                    let tables = || {
                        let Some((shapes, _)) = cache.shapes(&moves, &term)? else {
                            return Ok(None);
                        };
                        cache.tables(&moves, &shapes, &spec, 1, None, &term)
                    };
                    let a = Heuristic::build(kind, tables, g).unwrap();
                    let th = TimeHeuristic::new(a, g, lim, &env);
                    // Under the pattern kind, with the time-weighted tables too (every
                    // pairing, so each is checked).
                    let th = match kind {
                        HeuristicKind::Parts => th,
                        HeuristicKind::Patterns => {
                            let spec = TableSpec {
                                cost: TableCost::time(lim, &pk),
                                ..spec.clone()
                            };
                            let (shapes, _) = cache.shapes(&moves, &term).unwrap().unwrap();
                            let t = cache.tables(&moves, &shapes, &spec, 1, None, &term);
                            timed_tight.push((t.as_ref().unwrap().is_some(), 0));
                            th.with_tables(t.unwrap())
                        }
                    };
                    for (c, &dc) in &d {
                        let h = th.h(&env, &pk, pk.encode(c).unwrap());
                        assert!(h <= dc, "{c}: h {h} > time-to-go {dc}");
                        tight += usize::from(h * 2 >= dc);
                        if let (HeuristicKind::Patterns, Some(last)) =
                            (kind, timed_tight.last_mut())
                        {
                            last.1 += usize::from(h * 10 >= dc * 9);
                        }
                        for (q, cost) in into(&env, &rules, &lim, c) {
                            if d.contains_key(&q) {
                                let hq = th.h(&env, &pk, pk.encode(&q).unwrap());
                                assert!(hq <= cost + h, "{q} -> {c}: {hq} > {cost} + {h}");
                            }
                        }
                        checked += 1;
                    }
                }
            }
        }
        // The check covers many configurations, and the bound is not vacuous.
        assert!(checked > 1000 && tight > checked / 10, "{checked} {tight}");
        assert!(
            timed_tight.len() == 4 && timed_tight.iter().all(|&(built, t)| built && t > 0),
            "{timed_tight:?}"
        );
    }

    #[test]
    fn costs_round_up_and_bounds_round_down() {
        assert_eq!(micros_up(1.0), 1_000_000);
        assert_eq!(micros_up(1.000_000_1), 1_000_001);
        assert_eq!(micros_down(1.0), 999_999);
        let env = Env::new(World::empty(10, 10), Robot::new(3.0));
        let pk = Packing::new(&env).unwrap();
        let lim = Limits::defaults(env.robot());
        let costs = TimeCosts::new(lim, pk);
        // A foot move and a body move, from the table and the cache, equal the model's
        // durations rounded up, wherever they happen.
        let a = Config::default_stance(Cell::new(4, 4));
        for (limb, to) in [
            (Limb::Foot1, Cell::new(3, 6)),
            (Limb::Body, Cell::new(5, 4)),
        ] {
            let b = a.with(limb, to);
            let d = action_duration(&lim, &a, limb, to);
            let c = costs.cost(pk.encode(&a).unwrap(), pk.encode(&b).unwrap());
            assert_eq!(c, action_cost(&lim, &a, limb, to));
            assert!((c as f64 - d * 1e6).abs() <= 1.0, "{c} {d}");
        }
    }
}

//! A plan's whole timed trajectory: its actions back to back, the state at any time, and
//! the places where the physical model is broken.

use super::action::{ActionMotion, Kinematics, NotOneMove, Phase};
use super::kinematics::{body_point, boom, unit, V2};
use super::success::{hold_probability, ln_hold_probability, most_likely_hold_memo};
use super::tension::{hold, TensionBounds, TensionLimit};
use crate::model::physical::Limits;
use crate::model::GraspTable;
use crate::{Cell, Config, Limb};
use std::fmt;

/// Which physical limit an action breaks.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum MotionLimit {
    /// A boom would have to be shorter than `boom_min`.
    BoomMin,
    /// A boom would have to be longer than `boom_max`.
    BoomMax,
    /// No tensions hold the body (which tension limit leaves none).
    Tension(TensionLimit),
}

impl MotionLimit {
    /// The name used in files and messages (the model field, or `equilibrium`).
    pub fn name(self) -> &'static str {
        match self {
            MotionLimit::BoomMin => "boom_min",
            MotionLimit::BoomMax => "boom_max",
            MotionLimit::Tension(t) => t.name(),
        }
    }
}

/// A place where the plan cannot be executed within the physical model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MotionViolation {
    /// Step (1-based; 0 is the start stance).
    pub step: usize,
    /// The part the step moves (`None` for the start stance).
    pub limb: Option<Limb>,
    /// When it first happens in that step (s from the start of the plan).
    pub t_s: f64,
    /// The limit.
    pub limit: MotionLimit,
    /// The boom concerned (0..4), when one.
    pub boom: Option<usize>,
}

impl fmt::Display for MotionViolation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.step == 0 {
            write!(f, "start")?;
        } else {
            write!(f, "step {}", self.step)?;
        }
        if let Some(l) = self.limb {
            write!(f, " ({l})")?;
        }
        write!(f, " at {:.3} s: ", self.t_s)?;
        let boom = |b: Option<usize>| b.map_or(String::new(), |b| format!("boom {} ", b + 1));
        match self.limit {
            MotionLimit::BoomMin => write!(f, "{}would be shorter than boom_min", boom(self.boom)),
            MotionLimit::BoomMax => write!(f, "{}would be longer than boom_max", boom(self.boom)),
            MotionLimit::Tension(TensionLimit::Equilibrium) => write!(
                f,
                "no pulling tensions of the gripping booms balance the load (limit `equilibrium`)"
            ),
            MotionLimit::Tension(TensionLimit::Min) => write!(
                f,
                "the gripping booms hold the body only with a boom below its minimum tension (limit `tension_min`)"
            ),
            MotionLimit::Tension(TensionLimit::Max) => write!(
                f,
                "keeping every gripping boom above its minimum tension needs one above its maximum (limit `tension_max`)"
            ),
        }
    }
}

/// The robot's full state at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RobotState {
    /// Time (s from the start of the plan).
    pub t: f64,
    /// The step in progress (1-based).
    pub step: usize,
    /// Positions, rates and accelerations.
    pub kin: Kinematics,
    /// Boom tensions (N; 0 for a boom not gripping, and for all when none hold the body).
    pub tensions: [f64; 4],
    /// When no tensions hold the body: the limit that leaves none.
    pub unheld: Option<TensionLimit>,
    /// The probability that every gripping boom's grasp holds its tension now
    /// (independent grasps; 0 when no tensions hold the body).
    pub hold_p: f64,
}

impl RobotState {
    /// The phase.
    pub fn phase(&self) -> Phase {
        self.kin.phase
    }
}

/// A plan's timed trajectory under one physical model.
#[derive(Clone, Debug, PartialEq)]
pub struct Trajectory {
    /// The limits it obeys.
    pub limits: Limits,
    /// The start configuration.
    pub start: Config,
    /// The actions in order, back to back from time 0.
    pub actions: Vec<ActionMotion>,
    /// Every place the plan breaks the physical model, by step and then limit, each at
    /// the first time it happens in that step.
    pub violations: Vec<MotionViolation>,
    /// The pull-out strength of every cell.
    pub grasp: GraspTable,
}

/// Which tension bounds apply with `gripping` booms holding.
fn bounds(lim: &Limits, gripping: usize) -> TensionBounds {
    TensionBounds {
        lo: if gripping == 4 {
            lim.tension_min
        } else {
            lim.tension_min_stepping
        },
        hi: lim.tension_max,
        total: lim.tension_min,
    }
}

/// Tensions of the gripping booms (`feet[i]` for boom `i` when `grip[i]`) with the body at
/// `body` accelerating at `accel`: the most likely to hold when `likely` (grasps from
/// `grasp`), otherwise the least-effort ones.
#[allow(clippy::too_many_arguments)]
fn tensions_at(
    lim: &Limits,
    grasp: &GraspTable,
    likely: bool,
    body: V2,
    accel: V2,
    feet: &[Cell; 4],
    grip: [bool; 4],
) -> Result<[f64; 4], TensionLimit> {
    let mut dirs = [[0.0; 2]; 4];
    let mut strengths = [grasp.at(feet[0]); 4];
    let mut idx = [0usize; 4];
    let mut k = 0;
    for i in 0..4 {
        if grip[i] {
            dirs[k] = unit(body, feet[i], i);
            if likely {
                strengths[k] = grasp.at(feet[i]);
            }
            idx[k] = i;
            k += 1;
        }
    }
    let load = lim.load_accelerating(accel);
    let t = if likely {
        most_likely_hold_memo(&dirs[..k], load, bounds(lim, k), &strengths[..k])?.tensions
    } else {
        hold(&dirs[..k], load, bounds(lim, k))?
    };
    let mut out = [0.0; 4];
    for j in 0..k {
        out[idx[j]] = t[j];
    }
    Ok(out)
}

/// The tensions with which the booms `grip` (the others let go) hold the body of `c` still,
/// under the bounds a trajectory uses for that many gripping booms; otherwise the limit that
/// leaves none (the simulator's test of whether the robot holds after a grasp slips).
pub fn stance_tensions(
    lim: &Limits,
    c: &Config,
    grip: [bool; 4],
) -> Result<[f64; 4], TensionLimit> {
    // At rest, with the least-squares tensions and the default grasps (after merging
    // physics' signature: the simulator judges holding, not likelihood).
    let grasp = GraspTable::defaults(lim.tension_max);
    tensions_at(
        lim,
        &grasp,
        false,
        body_point(c.body),
        [0.0, 0.0],
        &c.feet,
        grip,
    )
}

/// Whether tensions are the most likely to hold (rather than the least-effort ones) under
/// `lim` and `grasp`: [`Trajectory::most_likely`].
pub fn most_likely_tensions(lim: &Limits, grasp: &GraspTable) -> bool {
    let w = lim.body_load();
    grasp.declared() || lim.mass != 0.0 || w[0] != 0.0 || w[1] != 0.0
}

/// Each boom's cell and the tension its grasp carries in the stance `c`, all four gripping
/// (the start of a plan).
pub fn start_peaks(
    lim: &Limits,
    grasp: &GraspTable,
    c: &Config,
) -> Result<[(Cell, f64); 4], TensionLimit> {
    let all = [true; 4];
    let likely = most_likely_tensions(lim, grasp);
    let t = tensions_at(
        lim,
        grasp,
        likely,
        body_point(c.body),
        [0.0; 2],
        &c.feet,
        all,
    )?;
    Ok([0, 1, 2, 3].map(|i| (c.feet[i], t[i])))
}

/// The largest tension each boom's grasp carries during action `a` (a foot move: the three
/// gripping booms from release to grasp, then the end stance; a body move: the nodes and
/// midpoints of its path parametrisation, with the inertial term, then the end stance),
/// with the cell it grips (`a.to`'s feet); the limit that leaves no tensions at the first
/// instant where none hold the body. Depends on the action alone, not on its place in a
/// plan, so the `risk` objective can cost it as the trajectory does.
pub fn action_peaks(
    lim: &Limits,
    grasp: &GraspTable,
    a: &ActionMotion,
) -> Result<[(Cell, f64); 4], TensionLimit> {
    let likely = most_likely_tensions(lim, grasp);
    let mut peak = [0.0f64; 4];
    let mut note = |t: [f64; 4]| {
        for (p, t) in peak.iter_mut().zip(t) {
            *p = p.max(t);
        }
    };
    let all = [true; 4];
    let feet = &a.from.feet;
    match a.moving_boom() {
        Some(i) => {
            let mut grip = [true; 4];
            grip[i] = false;
            let body = body_point(a.from.body);
            note(tensions_at(lim, grasp, likely, body, [0.0; 2], feet, grip)?);
        }
        None => {
            let p = a.body_path().expect("a body move has a path");
            let nodes = p.node_times();
            for j in 0..nodes.len() - 1 {
                let u = p.interval_accel(j);
                let accel = [p.dir[0] * u, p.dir[1] * u];
                let mid = 0.5 * (nodes[j] + nodes[j + 1]);
                for t in [nodes[j], mid, nodes[j + 1]] {
                    let at = p.point(p.at(t).0);
                    note(tensions_at(lim, grasp, likely, at, accel, feet, all)?);
                }
            }
        }
    }
    let c = &a.to;
    note(tensions_at(
        lim,
        grasp,
        likely,
        body_point(c.body),
        [0.0; 2],
        &c.feet,
        all,
    )?);
    Ok([0, 1, 2, 3].map(|i| (c.feet[i], peak[i])))
}

/// `c` moved by `-o`.
fn shifted(c: &Config, o: Cell) -> Config {
    let f = |x: Cell| Cell::new(x.x - o.x, x.y - o.y);
    Config::new(c.feet.map(f), f(c.body))
}

/// [`action_peaks`] of the action `from` to `to` computed in the body's own frame (`from`'s
/// body cell at the origin, each boom keeping its cell's strength), so that its value
/// depends on the action's shape and the grasps alone, not on the floating point of where it
/// happens: what [`Trajectory::ln_success`] and the `risk` objective both cost. `Err(None)`
/// when `from` to `to` is not one action.
pub fn local_action_peaks(
    lim: &Limits,
    grasp: &GraspTable,
    from: &Config,
    to: &Config,
) -> Result<[(Cell, f64); 4], Option<TensionLimit>> {
    let o = from.body;
    let (lf, lt) = (shifted(from, o), shifted(to, o));
    let g = grasp.moved([0, 1, 2, 3].map(|i| (lt.feet[i], to.feet[i])));
    let a = ActionMotion::new(lim, 1, lf, lt, 0.0).map_err(|_| None)?;
    let p = action_peaks(lim, &g, &a).map_err(Some)?;
    Ok([0, 1, 2, 3].map(|i| (to.feet[i], p[i].1)))
}

/// `ln` of the probability that every grasp of the action `from` to `to` holds its peak
/// tension ([`local_action_peaks`]); `-inf` when it is not one action or at some instant
/// no tensions hold the body. A plan's [`Trajectory::ln_success`] is the start stance's
/// [`stance_ln_hold`] plus the sum of these.
pub fn action_ln_hold(lim: &Limits, grasp: &GraspTable, from: &Config, to: &Config) -> f64 {
    match local_action_peaks(lim, grasp, from, to) {
        Ok(held) => ln_hold_all(grasp, held),
        Err(_) => f64::NEG_INFINITY,
    }
}

/// `sum ln Phi((mean - t) / sd)` over `held` (cells and tensions; every boom grips).
fn ln_hold_all(grasp: &GraspTable, held: [(Cell, f64); 4]) -> f64 {
    held.iter()
        .map(|&(c, t)| ln_hold_probability(grasp.at(c), t))
        .sum()
}

/// `ln` of the probability that every grasp of the stance `c` holds (the start's term of
/// [`Trajectory::ln_success`]); `-inf` when no tensions hold it.
pub fn stance_ln_hold(lim: &Limits, grasp: &GraspTable, c: &Config) -> f64 {
    let l = shifted(c, c.body);
    let g = grasp.moved([0, 1, 2, 3].map(|i| (l.feet[i], c.feet[i])));
    match start_peaks(lim, &g, &l) {
        Ok(held) => ln_hold_all(&g, held),
        Err(_) => f64::NEG_INFINITY,
    }
}

/// `ln` of the success probability of the plan from `start` through `states` (one
/// configuration after each action): the start stance's [`stance_ln_hold`] plus every
/// action's [`action_ln_hold`]; `-inf` when at some instant no tensions hold the body or two
/// states are not one action apart. [`Trajectory::ln_success`] of that plan, bit for bit,
/// without timing the plan or looking for its violations (which the success does not use).
pub fn plan_ln_success(lim: &Limits, grasp: &GraspTable, start: &Config, states: &[Config]) -> f64 {
    let mut prev = start;
    states
        .iter()
        .fold(stance_ln_hold(lim, grasp, start), |s, next| {
            let s = s + action_ln_hold(lim, grasp, prev, next);
            prev = next;
            s
        })
}

impl Trajectory {
    /// The trajectory of the plan that starts at `start` and passes through `states` (one
    /// configuration after each action, as plan files list them).
    pub fn new(limits: Limits, start: Config, states: &[Config]) -> Result<Self, NotOneMove> {
        let grasp = GraspTable::defaults(limits.tension_max);
        Self::with_grasp(limits, grasp, start, states)
    }

    /// [`new`](Self::new) with the grasp strengths of the world (`GraspTable::new` of its
    /// `grasp`).
    pub fn with_grasp(
        limits: Limits,
        grasp: GraspTable,
        start: Config,
        states: &[Config],
    ) -> Result<Self, NotOneMove> {
        let mut actions = Vec::with_capacity(states.len());
        let mut t = 0.0;
        let mut prev = start;
        for (k, &next) in states.iter().enumerate() {
            let a = ActionMotion::new(&limits, k + 1, prev, next, t)?;
            t = a.end_s();
            actions.push(a);
            prev = next;
        }
        let mut traj = Self {
            limits,
            start,
            actions,
            violations: Vec::new(),
            grasp,
        };
        traj.violations = traj.find_violations();
        Ok(traj)
    }

    /// Whether tensions are the most likely to hold (rather than the least-effort ones):
    /// whenever there is a load to carry (weight, inertia or an external load) or the
    /// world declares grasp strengths. Without either the tensions carry only the preload,
    /// and the least-effort ones keep the files of earlier versions byte for byte.
    pub fn most_likely(&self) -> bool {
        most_likely_tensions(&self.limits, &self.grasp)
    }

    /// The tensions of `grip` at `body` (accelerating at `accel`), by [`tensions_at`].
    fn tensions(
        &self,
        body: V2,
        accel: V2,
        feet: &[Cell; 4],
        grip: [bool; 4],
    ) -> Result<[f64; 4], TensionLimit> {
        tensions_at(
            &self.limits,
            &self.grasp,
            self.most_likely(),
            body,
            accel,
            feet,
            grip,
        )
    }

    /// Whether the booms `grip` hold the body at `body` (accelerating at `accel`), or the
    /// limit that leaves no tensions. The least-effort and the most likely tensions have the
    /// same feasible set, and [`most_likely_hold`](super::most_likely_hold) classifies an
    /// infeasible problem by the very [`hold`] call made here, so the violations need only
    /// this (the likelihood's Newton solve is left to the tensions that are reported).
    fn held(
        &self,
        body: V2,
        accel: V2,
        feet: &[Cell; 4],
        grip: [bool; 4],
    ) -> Result<(), TensionLimit> {
        tensions_at(&self.limits, &self.grasp, false, body, accel, feet, grip).map(|_| ())
    }

    fn find_violations(&self) -> Vec<MotionViolation> {
        let lim = &self.limits;
        let mut out: Vec<MotionViolation> = Vec::new();
        let mut add = |v: MotionViolation| {
            // One per step and limit: the earliest.
            if !out.iter().any(|o| o.step == v.step && o.limit == v.limit) {
                out.push(v);
            }
        };
        let stance = |step: usize,
                      limb: Option<Limb>,
                      t_s: f64,
                      c: &Config,
                      add: &mut dyn FnMut(MotionViolation)| {
            for i in 0..4 {
                let l = boom(c, i).length;
                let limit = if l < lim.boom_min {
                    Some(MotionLimit::BoomMin)
                } else if l > lim.boom_max {
                    Some(MotionLimit::BoomMax)
                } else {
                    None
                };
                if let Some(limit) = limit {
                    add(MotionViolation {
                        step,
                        limb,
                        t_s,
                        limit,
                        boom: Some(i),
                    });
                }
            }
            if let Err(e) = self.held(body_point(c.body), [0.0; 2], &c.feet, [true; 4]) {
                add(MotionViolation {
                    step,
                    limb,
                    t_s,
                    limit: MotionLimit::Tension(e),
                    boom: None,
                });
            }
        };
        stance(0, None, 0.0, &self.start, &mut add);
        for a in &self.actions {
            let limb = Some(a.limb);
            match a.moving_boom() {
                Some(i) => {
                    let mut grip = [true; 4];
                    grip[i] = false;
                    if let Err(e) = self.held(body_point(a.from.body), [0.0; 2], &a.from.feet, grip)
                    {
                        add(MotionViolation {
                            step: a.step,
                            limb,
                            t_s: a.start_s,
                            limit: MotionLimit::Tension(e),
                            boom: None,
                        });
                    }
                }
                None => {
                    let p = a.body_path().expect("a body move has a path");
                    if let Some((i, s, _)) = p.too_short {
                        // The first node at or past the closest approach.
                        let k = p
                            .node_times()
                            .iter()
                            .position(|&t| p.at(t).0 >= s)
                            .unwrap_or(0);
                        add(MotionViolation {
                            step: a.step,
                            limb,
                            t_s: a.start_s + p.node_times()[k],
                            limit: MotionLimit::BoomMin,
                            boom: Some(i),
                        });
                    }
                    // The nodes, with the accelerations on both sides (with mass: at the
                    // ends the body starts and stops, so the stances are checked again
                    // under the inertial load).
                    let nodes = p.node_times();
                    let n = nodes.len() - 1;
                    for (k, &t) in nodes.iter().enumerate() {
                        // Without mass the acceleration does not matter: one side will do.
                        let left = k.checked_sub(1).filter(|_| lim.mass != 0.0 || k == n);
                        let sides = [left, (k < n).then_some(k)];
                        for j in sides.into_iter().flatten() {
                            if (k == 0 || k == n) && lim.mass == 0.0 {
                                continue;
                            }
                            let u = p.interval_accel(j);
                            let accel = [p.dir[0] * u, p.dir[1] * u];
                            let at = p.point(p.at(t).0);
                            if let Err(e) = self.held(at, accel, &a.from.feet, [true; 4]) {
                                add(MotionViolation {
                                    step: a.step,
                                    limb,
                                    t_s: a.start_s + t,
                                    limit: MotionLimit::Tension(e),
                                    boom: None,
                                });
                            }
                        }
                    }
                }
            }
            stance(a.step, limb, a.end_s(), &a.to, &mut add);
        }
        out.sort_by_key(|a| (a.step, a.limit));
        out
    }

    /// The largest tension each gripped cell carries over the whole plan (the start
    /// stance and every action's [`local_action_peaks`]), by cell; the limit that leaves no
    /// tensions at the first instant where none hold the body.
    pub fn peak_tensions(&self) -> Result<Vec<(Cell, f64)>, TensionLimit> {
        let mut peak: std::collections::BTreeMap<Cell, f64> = Default::default();
        let mut note = |held: [(Cell, f64); 4]| {
            for (c, t) in held {
                let e = peak.entry(c).or_insert(0.0);
                *e = e.max(t);
            }
        };
        note(start_peaks(&self.limits, &self.grasp, &self.start)?);
        for a in &self.actions {
            note(
                local_action_peaks(&self.limits, &self.grasp, &a.from, &a.to)
                    .map_err(|e| e.expect("a trajectory's actions are one move each"))?,
            );
        }
        Ok(peak.into_iter().collect())
    }

    /// `ln` of [`success`](Self::success): [`plan_ln_success`] of its start and actions.
    pub fn ln_success(&self) -> f64 {
        let states: Vec<Config> = self.actions.iter().map(|a| a.to).collect();
        plan_ln_success(&self.limits, &self.grasp, &self.start, &states)
    }

    /// The probability that every grasp holds through the whole plan, each action taken as
    /// its own test of the grasps it loads (docs/motion.md, "Success probability"): the
    /// product over the start stance and the actions of `Phi((mean - peak) / sd)` for each
    /// boom gripping during it, `peak` being the largest tension the boom carries in it
    /// ([`action_peaks`]). Grasps and actions are taken as independent and a grasp fails
    /// only by pulling out; a cell loaded in several actions is tested in each, so this
    /// is at most the probability with one strength per cell for the whole plan, and it
    /// is a product over actions, the cost the `risk` objective adds up
    /// (`exact/risk.rs`). 0 when at some instant no tensions hold the body.
    pub fn success(&self) -> f64 {
        super::normal::exp(self.ln_success())
    }

    /// Total execution time (s).
    pub fn total_s(&self) -> f64 {
        self.actions.last().map_or(0.0, ActionMotion::end_s)
    }

    /// The action in progress at time `t`: the last one started at or before `t` (the
    /// first before 0, the last after the end). `None` for a plan without actions.
    pub fn action_at(&self, t: f64) -> Option<&ActionMotion> {
        let k = self.actions.partition_point(|a| a.start_s <= t);
        self.actions.get(k.saturating_sub(1))
    }

    /// The state at time `t` (clamped to the plan), tensions included.
    pub fn state_at(&self, t: f64) -> RobotState {
        match self.action_at(t) {
            Some(a) => self.state_in(a, t),
            None => {
                let c = self.start;
                let booms = [0, 1, 2, 3].map(|i| {
                    let p = boom(&c, i);
                    super::action::BoomState {
                        length: p.length,
                        angle: p.angle,
                        rate: 0.0,
                        accel: 0.0,
                        swivel_rate: 0.0,
                        swivel_accel: 0.0,
                        contact: true,
                    }
                });
                let kin = Kinematics {
                    body: body_point(c.body),
                    body_rate: [0.0; 2],
                    body_accel: [0.0; 2],
                    booms,
                    phase: Phase::Grasp,
                };
                self.with_tensions(0.0, 0, kin, &c.feet)
            }
        }
    }

    /// The state at time `t` within action `a` (clamped to it).
    pub fn state_in(&self, a: &ActionMotion, t: f64) -> RobotState {
        let t = t.clamp(a.start_s, a.end_s());
        let kin = a.kinematics(t);
        let mut feet = a.from.feet;
        if let Some(i) = a.moving_boom() {
            feet[i] = a.to.feet[i];
        }
        self.with_tensions(t, a.step, kin, &feet)
    }

    fn with_tensions(
        &self,
        t: f64,
        step: usize,
        kin: Kinematics,
        feet: &[crate::Cell; 4],
    ) -> RobotState {
        let grip = kin.booms.map(|b| b.contact);
        let (tensions, unheld) = match self.tensions(kin.body, kin.body_accel, feet, grip) {
            Ok(t) => (t, None),
            Err(e) => ([0.0; 4], Some(e)),
        };
        let hold_p = if unheld.is_some() {
            0.0
        } else {
            (0..4)
                .filter(|&i| grip[i])
                .map(|i| hold_probability(self.grasp.at(feet[i]), tensions[i]))
                .product()
        };
        RobotState {
            t,
            step,
            kin,
            tensions,
            unheld,
            hold_p,
        }
    }

    /// Every time at which some acceleration switches, in order.
    pub fn switch_times(&self) -> Vec<f64> {
        self.actions
            .iter()
            .flat_map(ActionMotion::switch_times)
            .collect()
    }

    /// Start time and duration of every step (s), for plan files.
    pub fn step_times(&self) -> Vec<(f64, f64)> {
        self.actions
            .iter()
            .map(|a| (a.start_s, a.duration_s))
            .collect()
    }
}

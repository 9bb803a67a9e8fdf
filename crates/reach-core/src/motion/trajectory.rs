//! A plan's whole timed trajectory: its actions back to back, the state at any time, and
//! the places where the physical model is broken.

use super::action::{ActionMotion, Kinematics, NotOneMove, Phase};
use super::kinematics::{body_point, boom, unit, V2};
use super::success::{hold_probability, most_likely_hold};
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
        most_likely_hold(&dirs[..k], load, bounds(lim, k), &strengths[..k])?.tensions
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
        let w = self.limits.body_load();
        self.grasp.declared() || self.limits.mass != 0.0 || w[0] != 0.0 || w[1] != 0.0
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
            if let Err(e) = self.tensions(body_point(c.body), [0.0; 2], &c.feet, [true; 4]) {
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
                    if let Err(e) =
                        self.tensions(body_point(a.from.body), [0.0; 2], &a.from.feet, grip)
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
                            if let Err(e) = self.tensions(at, accel, &a.from.feet, [true; 4]) {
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

    /// The largest tension each gripped cell carries over the plan, by cell, or the first
    /// limit that leaves no tensions. Foot moves are exact (the body is still, so the
    /// tensions are constant while the foot is in the air); body moves are evaluated at
    /// every node of the path with the accelerations on both sides and at the middle of
    /// every interval.
    pub fn peak_tensions(&self) -> Result<Vec<(Cell, f64)>, TensionLimit> {
        let mut peak: std::collections::BTreeMap<Cell, f64> = Default::default();
        let mut note = |feet: &[Cell; 4], grip: [bool; 4], t: [f64; 4]| {
            for i in (0..4).filter(|&i| grip[i]) {
                let e = peak.entry(feet[i]).or_insert(0.0);
                *e = e.max(t[i]);
            }
        };
        let all = [true; 4];
        let c = &self.start;
        note(
            &c.feet,
            all,
            self.tensions(body_point(c.body), [0.0; 2], &c.feet, all)?,
        );
        for a in &self.actions {
            match a.moving_boom() {
                Some(i) => {
                    let mut grip = [true; 4];
                    grip[i] = false;
                    let body = body_point(a.from.body);
                    note(
                        &a.from.feet,
                        grip,
                        self.tensions(body, [0.0; 2], &a.from.feet, grip)?,
                    );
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
                            note(
                                &a.from.feet,
                                all,
                                self.tensions(at, accel, &a.from.feet, all)?,
                            );
                        }
                    }
                }
            }
            let c = &a.to;
            note(
                &c.feet,
                all,
                self.tensions(body_point(c.body), [0.0; 2], &c.feet, all)?,
            );
        }
        Ok(peak.into_iter().collect())
    }

    /// The probability that every grasp holds through the whole plan: the product over the
    /// gripped cells of `Phi((mean - peak) / sd)`, `peak` being the largest tension the cell
    /// carries ([`peak_tensions`](Self::peak_tensions)). It assumes that cells' strengths
    /// are independent, that a cell's strength does not change over the plan (a cell
    /// gripped twice holds both times exactly when it holds the larger tension), and that
    /// a grasp fails only by pulling out. 0 when at some instant no tensions hold the body.
    pub fn success(&self) -> f64 {
        match self.peak_tensions() {
            Ok(peaks) => peaks
                .iter()
                .map(|&(c, t)| hold_probability(self.grasp.at(c), t))
                .product(),
            Err(_) => 0.0,
        }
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

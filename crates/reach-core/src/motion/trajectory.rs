//! A plan's whole timed trajectory: its actions back to back, the state at any time, and
//! the places where the physical model is broken.

use super::action::{ActionMotion, Kinematics, NotOneMove, Phase};
use super::kinematics::{body_point, boom, unit, V2};
use super::tension::{hold, TensionBounds, TensionLimit};
use crate::model::physical::Limits;
use crate::{Config, Limb};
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
/// `body`.
fn tensions_at(
    lim: &Limits,
    body: V2,
    feet: &[crate::Cell; 4],
    grip: [bool; 4],
) -> Result<[f64; 4], TensionLimit> {
    let mut dirs = [[0.0; 2]; 4];
    let mut idx = [0usize; 4];
    let mut k = 0;
    for i in 0..4 {
        if grip[i] {
            dirs[k] = unit(body, feet[i], i);
            idx[k] = i;
            k += 1;
        }
    }
    let t = hold(&dirs[..k], lim.load, bounds(lim, k))?;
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
    tensions_at(lim, body_point(c.body), &c.feet, grip)
}

impl Trajectory {
    /// The trajectory of the plan that starts at `start` and passes through `states` (one
    /// configuration after each action, as plan files list them).
    pub fn new(limits: Limits, start: Config, states: &[Config]) -> Result<Self, NotOneMove> {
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
        };
        traj.violations = traj.find_violations();
        Ok(traj)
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
            if let Err(e) = tensions_at(lim, body_point(c.body), &c.feet, [true; 4]) {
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
                    if let Err(e) = tensions_at(lim, body_point(a.from.body), &a.from.feet, grip) {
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
                    // The interior nodes: the ends are the stances before and after.
                    let nodes = p.node_times();
                    for &t in &nodes[1..nodes.len() - 1] {
                        let (s, _, _) = p.at(t);
                        if let Err(e) = tensions_at(lim, p.point(s), &a.from.feet, [true; 4]) {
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
            stance(a.step, limb, a.end_s(), &a.to, &mut add);
        }
        out.sort_by_key(|a| (a.step, a.limit));
        out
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
        let (tensions, unheld) = match tensions_at(&self.limits, kin.body, feet, grip) {
            Ok(t) => (t, None),
            Err(e) => ([0.0; 4], Some(e)),
        };
        RobotState {
            t,
            step,
            kin,
            tensions,
            unheld,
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

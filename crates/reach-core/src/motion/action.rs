//! The timed motion of one action: a foot move's five phases or a body translation.

use super::kinematics::{body_point, boom, foot_point, shoulder, swivel, turned, Polar, V2};
use super::path::BodyPath;
use super::ramp::Ramp;
use crate::model::physical::Limits;
use crate::{Config, Limb};
use serde::{Deserialize, Serialize};
use std::fmt;

/// What the robot is doing during a stretch of an action.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Phase {
    /// The moving foot's gripper lets go.
    Release,
    /// Its boom retracts to the minimum length.
    Retract,
    /// The retracted boom swivels at its body corner to the new direction.
    Swivel,
    /// The boom extends to the new foot cell.
    Extend,
    /// The gripper grasps there.
    Grasp,
    /// The body translates with all four feet gripping.
    Translate,
}

impl Phase {
    /// The name used in files.
    pub fn name(self) -> &'static str {
        match self {
            Phase::Release => "release",
            Phase::Retract => "retract",
            Phase::Swivel => "swivel",
            Phase::Extend => "extend",
            Phase::Grasp => "grasp",
            Phase::Translate => "translate",
        }
    }
}

impl fmt::Display for Phase {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// One phase of an action, in absolute time.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PhaseSpan {
    /// The phase.
    pub phase: Phase,
    /// Start (s from the start of the plan).
    pub start_s: f64,
    /// Duration (s).
    pub duration_s: f64,
}

/// The continuous state of one boom.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BoomState {
    /// Length (cells), shoulder to tip.
    pub length: f64,
    /// Angle at the shoulder (rad, counter-clockwise from +x, in `(-pi, pi]`).
    pub angle: f64,
    /// Length rate (cells/s).
    pub rate: f64,
    /// Length acceleration (cells/s^2).
    pub accel: f64,
    /// Swivel rate (rad/s).
    pub swivel_rate: f64,
    /// Swivel acceleration (rad/s^2).
    pub swivel_accel: f64,
    /// Whether its gripper holds the wall (and the boom takes tension).
    pub contact: bool,
}

impl BoomState {
    fn at_rest(p: Polar, contact: bool) -> Self {
        Self {
            length: p.length,
            angle: p.angle,
            rate: 0.0,
            accel: 0.0,
            swivel_rate: 0.0,
            swivel_accel: 0.0,
            contact,
        }
    }
}

/// The robot's kinematic state at one instant (tensions are computed on demand:
/// [`Trajectory::state_at`](super::Trajectory::state_at)).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Kinematics {
    /// Body position (cells; the body cell's lower-left corner).
    pub body: V2,
    /// Body velocity (cells/s).
    pub body_rate: V2,
    /// Body acceleration (cells/s^2).
    pub body_accel: V2,
    /// The four booms.
    pub booms: [BoomState; 4],
    /// The phase.
    pub phase: Phase,
}

#[derive(Clone, Debug, PartialEq)]
enum Kind {
    Foot {
        boom: usize,
        from: Polar,
        to: Polar,
        swivel: f64,
        ramps: [Ramp; 3],
        retracted: f64,
    },
    Body(BodyPath),
}

/// The timed motion of one action.
#[derive(Clone, Debug, PartialEq)]
pub struct ActionMotion {
    /// Step number (1-based, as in plan files).
    pub step: usize,
    /// The part that moves.
    pub limb: Limb,
    /// The configuration before.
    pub from: Config,
    /// The configuration after.
    pub to: Config,
    /// Start time (s from the start of the plan).
    pub start_s: f64,
    /// Duration (s).
    pub duration_s: f64,
    /// The phases in order.
    pub phases: Vec<PhaseSpan>,
    kind: Kind,
}

/// Why a list of configurations is not a plan.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("step {step}: {moved} parts move between consecutive configurations; an action moves exactly one")]
pub struct NotOneMove {
    /// The step (1-based).
    pub step: usize,
    /// How many parts moved.
    pub moved: usize,
}

impl ActionMotion {
    /// The time-optimal motion from `from` to `to` (exactly one part moved), starting at
    /// `start_s`.
    pub fn new(
        lim: &Limits,
        step: usize,
        from: Config,
        to: Config,
        start_s: f64,
    ) -> Result<Self, NotOneMove> {
        let moved = from.diff(&to);
        if moved.len() != 1 {
            return Err(NotOneMove {
                step,
                moved: moved.len(),
            });
        }
        let limb = moved[0];
        let (kind, spans): (Kind, Vec<(Phase, f64)>) = match limb.foot_index() {
            Some(i) => {
                let a = boom(&from, i);
                let b = boom(&to, i);
                let sw = swivel(i, a.angle, b.angle);
                let ramps = [
                    Ramp::new(a.length - lim.boom_min, lim.extend_speed, lim.extend_accel),
                    Ramp::new(sw.abs(), lim.swivel_rate, lim.swivel_accel),
                    Ramp::new(b.length - lim.boom_min, lim.extend_speed, lim.extend_accel),
                ];
                let spans = vec![
                    (Phase::Release, lim.release_s),
                    (Phase::Retract, ramps[0].duration()),
                    (Phase::Swivel, ramps[1].duration()),
                    (Phase::Extend, ramps[2].duration()),
                    (Phase::Grasp, lim.grasp_s),
                ];
                (
                    Kind::Foot {
                        boom: i,
                        from: a,
                        to: b,
                        swivel: sw,
                        ramps,
                        retracted: lim.boom_min,
                    },
                    spans,
                )
            }
            None => {
                let p = BodyPath::new(lim, &from.feet, from.body, to.body);
                let d = p.duration();
                (Kind::Body(p), vec![(Phase::Translate, d)])
            }
        };
        let mut t = start_s;
        let phases: Vec<PhaseSpan> = spans
            .into_iter()
            .map(|(phase, duration_s)| {
                let s = PhaseSpan {
                    phase,
                    start_s: t,
                    duration_s,
                };
                t += duration_s;
                s
            })
            .collect();
        Ok(Self {
            step,
            limb,
            from,
            to,
            start_s,
            duration_s: t - start_s,
            phases,
            kind,
        })
    }

    /// End time (s from the start of the plan).
    pub fn end_s(&self) -> f64 {
        self.start_s + self.duration_s
    }

    /// The body path of a body move.
    pub fn body_path(&self) -> Option<&BodyPath> {
        match &self.kind {
            Kind::Body(p) => Some(p),
            Kind::Foot { .. } => None,
        }
    }

    /// The moving boom of a foot move.
    pub fn moving_boom(&self) -> Option<usize> {
        match self.kind {
            Kind::Foot { boom, .. } => Some(boom),
            Kind::Body(_) => None,
        }
    }

    /// Every time at which some acceleration switches (phase boundaries, ramp switching
    /// times, path grid nodes), absolute.
    pub fn switch_times(&self) -> Vec<f64> {
        let mut out: Vec<f64> = self.phases.iter().map(|p| p.start_s).collect();
        match &self.kind {
            Kind::Foot { ramps, .. } => {
                for (k, r) in ramps.iter().enumerate() {
                    let s = self.phases[k + 1].start_s;
                    out.extend(r.switch_times().iter().map(|t| s + t));
                }
            }
            Kind::Body(p) => out.extend(p.node_times().iter().map(|t| self.start_s + t)),
        }
        out.push(self.end_s());
        out
    }

    /// The phase at absolute time `t` (the last phase at the action's end).
    pub fn phase_at(&self, t: f64) -> PhaseSpan {
        *self
            .phases
            .iter()
            .rev()
            .find(|p| p.start_s <= t && p.duration_s > 0.0)
            .or_else(|| self.phases.iter().find(|p| p.duration_s > 0.0))
            .unwrap_or(&self.phases[0])
    }

    /// The kinematic state at absolute time `t` (clamped to the action).
    pub fn kinematics(&self, t: f64) -> Kinematics {
        let t = t.clamp(self.start_s, self.end_s());
        let span = self.phase_at(t);
        match &self.kind {
            Kind::Foot {
                boom: i,
                from,
                to,
                swivel,
                ramps,
                retracted,
            } => {
                let mut booms = [0, 1, 2, 3].map(|j| BoomState::at_rest(boom(&self.from, j), true));
                let rel = t - span.start_s;
                let m = &mut booms[*i];
                m.contact = false;
                let dir = if *swivel < 0.0 { -1.0 } else { 1.0 };
                let lmin = *retracted;
                match span.phase {
                    Phase::Release => *m = BoomState::at_rest(*from, false),
                    Phase::Retract => {
                        let (x, v, a) = ramps[0].at(rel);
                        m.length = from.length - x;
                        m.rate = -v;
                        m.accel = -a;
                    }
                    Phase::Swivel => {
                        let (x, v, a) = ramps[1].at(rel);
                        m.length = lmin;
                        m.angle = turned(from.angle, dir * x);
                        m.swivel_rate = dir * v;
                        m.swivel_accel = dir * a;
                    }
                    Phase::Extend => {
                        let (x, v, a) = ramps[2].at(rel);
                        m.length = lmin + x;
                        m.angle = to.angle;
                        m.rate = v;
                        m.accel = a;
                    }
                    Phase::Grasp | Phase::Translate => *m = BoomState::at_rest(*to, false),
                }
                // At the very end the foot holds again.
                m.contact = t >= self.end_s();
                Kinematics {
                    body: body_point(self.from.body),
                    body_rate: [0.0, 0.0],
                    body_accel: [0.0, 0.0],
                    booms,
                    phase: span.phase,
                }
            }
            Kind::Body(p) => {
                let (s, sd, sdd) = p.at(t - self.start_s);
                let body = p.point(s);
                let e = p.dir;
                let booms = [0, 1, 2, 3].map(|i| {
                    let sh = shoulder(body, i);
                    let f = foot_point(self.from.feet[i]);
                    let w = [f[0] - sh[0], f[1] - sh[1]];
                    let l = (w[0] * w[0] + w[1] * w[1]).sqrt();
                    let r = e[0] * w[0] + e[1] * w[1];
                    let beta = -w[0] * e[1] + w[1] * e[0];
                    let (lp, lpp) = (-r / l, beta * beta / (l * l * l));
                    let (tp, tpp) = (beta / (l * l), 2.0 * beta * r / (l * l * l * l));
                    BoomState {
                        length: l,
                        angle: super::angle::atan2(w[1], w[0]),
                        rate: lp * sd,
                        accel: lpp * sd * sd + lp * sdd,
                        swivel_rate: tp * sd,
                        swivel_accel: tpp * sd * sd + tp * sdd,
                        contact: true,
                    }
                });
                Kinematics {
                    body,
                    body_rate: [e[0] * sd, e[1] * sd],
                    body_accel: [e[0] * sdd, e[1] * sdd],
                    booms,
                    phase: Phase::Translate,
                }
            }
        }
    }
}

/// The duration of the time-optimal motion of one action, for planners that minimise
/// execution time. A foot move costs a few square roots; a body move solves its path
/// parameterisation (microseconds; it depends only on the feet's offsets from the body and
/// the move, so a planner may cache it by those).
pub fn action_duration(lim: &Limits, from: &Config, limb: Limb, to: crate::Cell) -> f64 {
    match limb.foot_index() {
        Some(i) => {
            let a = boom(from, i);
            let b = boom(&from.with(limb, to), i);
            let sw = swivel(i, a.angle, b.angle);
            lim.release_s
                + lim.grasp_s
                + Ramp::new(a.length - lim.boom_min, lim.extend_speed, lim.extend_accel).duration()
                + Ramp::new(sw.abs(), lim.swivel_rate, lim.swivel_accel).duration()
                + Ramp::new(b.length - lim.boom_min, lim.extend_speed, lim.extend_accel).duration()
        }
        None => BodyPath::new(lim, &from.feet, from.body, to).duration(),
    }
}

/// The least time any foot move can take: release, grasp, and retracting from and
/// extending to the shortest leg a configuration can have.
pub fn foot_move_lower_bound(lim: &Limits) -> f64 {
    let ramp = Ramp::new(
        crate::model::physical::SHORTEST_LEG - lim.boom_min,
        lim.extend_speed,
        lim.extend_accel,
    );
    lim.release_s + lim.grasp_s + 2.0 * ramp.duration()
}

/// An admissible lower bound on the time from `from` to `goal`: every foot off its goal
/// cell moves at least once ([`foot_move_lower_bound`] each), and the body covers the
/// straight distance to its goal at best on its own speed and acceleration limits (a rest-
/// to-rest ramp over the whole distance is never slower than several that cover it).
pub fn time_to_go_lower_bound(lim: &Limits, from: &Config, goal: &Config) -> f64 {
    let feet = (0..4).filter(|&i| from.feet[i] != goal.feet[i]).count();
    let d = (from.body.dist_sq(goal.body) as f64).sqrt();
    feet as f64 * foot_move_lower_bound(lim) + super::path::body_lower_bound(lim, d)
}

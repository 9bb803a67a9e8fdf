//! The trajectory checker: every limit on the samples of a trajectory file, and every
//! action ending where it should. Independent of the generator: it trusts nothing in the
//! file but the limits and the plan's configurations, and derives rates and accelerations
//! from the samples themselves.
//!
//! Rates are bounded by difference quotients: by the mean value theorem, `|dq / dt|` over
//! two samples is a value the derivative took in between, so it can never exceed a limit
//! the motion obeys; the same for the quotients of the rates (accelerations). A trajectory
//! replayed faster than the limits allow breaks one of them. The only slack allowed is the
//! files' rounding to 1e-6, spread over the time between the two samples.

use super::action::Phase;
use super::angle::wrap;
use super::file::{Sample, TrajectoryFile};
use super::kinematics::{body_point, boom};
use crate::model::physical::MotionModel;
use crate::{Config, Robot};
use std::fmt;

/// What a successful check saw.
#[derive(Clone, Debug, PartialEq)]
pub struct TrajectoryReport {
    /// Samples checked.
    pub samples: usize,
    /// Steps checked.
    pub steps: usize,
    /// Total execution time (s).
    pub total_s: f64,
}

/// The first thing wrong with a trajectory file.
#[derive(Clone, Debug, PartialEq)]
pub struct TrajectoryViolation {
    /// The sample (0-based index), when one.
    pub sample: Option<usize>,
    /// The boom (1..4), when one.
    pub boom: Option<usize>,
    /// The limit or rule (a model field such as `extend_speed`, or `step`, `time`, `end`,
    /// `robot`, `balance`, `held`, `contact`).
    pub limit: &'static str,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for TrajectoryViolation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if let Some(s) = self.sample {
            write!(f, "sample {s}")?;
            if let Some(b) = self.boom {
                write!(f, ", boom {b}")?;
            }
            write!(f, ": ")?;
        }
        write!(f, "{} (limit `{}`)", self.message, self.limit)
    }
}

/// Rounding unit of the files.
const Q: f64 = 1e-6;
/// Relative slack on a limit for floating-point rounding in the generator.
const REL: f64 = 1e-9;

fn fail(
    sample: Option<usize>,
    boom: Option<usize>,
    limit: &'static str,
    message: String,
) -> TrajectoryViolation {
    TrajectoryViolation {
        sample,
        boom,
        limit,
        message,
    }
}

/// `|value| <= max` for a difference quotient over `dt`, with the slack of the files'
/// rounding: each value is off by at most `Q / 2` (so their difference by `Q`) and each
/// time too (so `dt` by `Q`, which scales the quotient by up to `Q / dt`).
fn within(value: f64, max: f64, dt: f64) -> bool {
    value.abs() <= max * (1.0 + REL) + (2.0 * Q + value.abs() * 2.0 * Q) / dt
}

/// Checks every sample of `file` against its limits and its steps.
pub fn verify_trajectory(file: &TrajectoryFile) -> Result<TrajectoryReport, TrajectoryViolation> {
    let lim = file.robot;
    // The limits must be a valid model for their reach (so no file can declare a boom too
    // short for its own configurations, or non-positive limits).
    let model = MotionModel {
        boom_min: Some(lim.boom_min),
        boom_max: Some(lim.boom_max),
        extend_speed: Some(lim.extend_speed),
        extend_accel: Some(lim.extend_accel),
        swivel_rate: Some(lim.swivel_rate),
        swivel_accel: Some(lim.swivel_accel),
        body_speed: Some(lim.body_speed),
        body_accel: Some(lim.body_accel),
        grasp_s: Some(lim.grasp_s),
        release_s: Some(lim.release_s),
        tension_min: Some(lim.tension_min),
        tension_min_stepping: Some(lim.tension_min_stepping),
        tension_max: Some(lim.tension_max),
        load: Some(lim.load),
        mass: Some(lim.mass),
        gravity: Some(lim.gravity),
    };
    if !(lim.max_reach.is_finite() && lim.max_reach > 0.0 && lim.max_reach <= 64.0) {
        return Err(fail(
            None,
            None,
            "robot",
            format!("max_reach {} is out of range", lim.max_reach),
        ));
    }
    model
        .limits(&Robot::new(lim.max_reach))
        .map_err(|e| fail(None, None, "robot", e.to_string()))?;

    // Steps: one part each, back to back.
    let mut prev: Config = file.start;
    let mut t_end = 0.0;
    for (k, s) in file.steps.iter().enumerate() {
        let moved = prev.diff(&s.state);
        if s.step != k + 1 || moved != vec![s.limb] || s.state.get(s.limb) != s.to {
            return Err(fail(
                None,
                None,
                "step",
                format!(
                    "step {} does not move exactly {} to {}",
                    k + 1,
                    s.limb,
                    s.to
                ),
            ));
        }
        if (s.start_s - t_end).abs() > 4.0 * Q || s.duration_s.is_nan() || s.duration_s < 0.0 {
            return Err(fail(
                None,
                None,
                "time",
                format!(
                    "step {} starts at {} s, not where step {} ends ({t_end} s)",
                    k + 1,
                    s.start_s,
                    k
                ),
            ));
        }
        t_end = s.start_s + s.duration_s;
        prev = s.state;
    }
    if (file.total_s - t_end).abs() > 2.0 * Q * (1.0 + file.steps.len() as f64) {
        return Err(fail(
            None,
            None,
            "time",
            format!(
                "total_s {} is not the end of the last step ({t_end} s)",
                file.total_s
            ),
        ));
    }

    let n = file.samples.len();
    let mut seen_end = vec![false; file.steps.len()];
    for (i, s) in file.samples.iter().enumerate() {
        let Some(step) = file.steps.get(s.action.wrapping_sub(1)) else {
            return Err(fail(
                Some(i),
                None,
                "step",
                format!("action {} is not a step of the plan", s.action),
            ));
        };
        if i > 0 {
            let p = &file.samples[i - 1];
            if s.t < p.t || s.action < p.action {
                return Err(fail(
                    Some(i),
                    None,
                    "time",
                    format!(
                        "t = {} s comes before the previous sample (t = {} s, action {})",
                        s.t, p.t, p.action
                    ),
                ));
            }
        }
        if s.t < step.start_s - 4.0 * Q || s.t > step.start_s + step.duration_s + 4.0 * Q {
            return Err(fail(
                Some(i),
                None,
                "time",
                format!(
                    "t = {} s lies outside step {} ({} s to {} s)",
                    s.t,
                    s.action,
                    step.start_s,
                    step.start_s + step.duration_s
                ),
            ));
        }
        check_sample(file, i, s)?;
        // Quotients against the previous sample of the same step.
        if i > 0 && file.samples[i - 1].action == s.action {
            check_rates(file, i, &file.samples[i - 1], s)?;
        }
        // The first and last samples of a step sit on the configurations it joins.
        let first = i == 0 || file.samples[i - 1].action != s.action;
        let last = i + 1 == n || file.samples[i + 1].action != s.action;
        let from = if s.action == 1 {
            file.start
        } else {
            file.steps[s.action - 2].state
        };
        if first {
            at_config(i, s, &from, step.start_s, "start")?;
        }
        if last {
            at_config(i, s, &step.state, step.start_s + step.duration_s, "end")?;
            seen_end[s.action - 1] = true;
        }
    }
    if let Some(k) = seen_end.iter().position(|&b| !b) {
        return Err(fail(
            None,
            None,
            "end",
            format!("no sample ends step {}", k + 1),
        ));
    }
    Ok(TrajectoryReport {
        samples: n,
        steps: file.steps.len(),
        total_s: file.total_s,
    })
}

/// The sample sits at `t` on configuration `c` (at rest).
fn at_config(
    i: usize,
    s: &Sample,
    c: &Config,
    t: f64,
    which: &str,
) -> Result<(), TrajectoryViolation> {
    if (s.t - t).abs() > 4.0 * Q {
        return Err(fail(
            Some(i),
            None,
            "end",
            format!(
                "the {which} of step {} is at {t} s, the sample at {} s",
                s.action, s.t
            ),
        ));
    }
    let b = body_point(c.body);
    if (s.body[0] - b[0]).abs() > 2.0 * Q || (s.body[1] - b[1]).abs() > 2.0 * Q {
        return Err(fail(
            Some(i),
            None,
            "end",
            format!(
                "the body is at [{}, {}] at the {which} of step {}, not at the body cell {}",
                s.body[0], s.body[1], s.action, c.body
            ),
        ));
    }
    for (k, bs) in s.booms.iter().enumerate() {
        let p = boom(c, k);
        if (bs.length - p.length).abs() > 4.0 * Q || wrap(bs.angle - p.angle).abs() > 4.0 * Q {
            return Err(fail(Some(i), Some(k + 1), "end", format!("length {} and angle {} at the {which} of step {} do not reach foot cell {} (length {:.6}, angle {:.6})", bs.length, bs.angle, s.action, c.feet[k], p.length, p.angle)));
        }
        if bs.rate.abs() > Q || bs.swivel_rate.abs() > Q {
            return Err(fail(
                Some(i),
                Some(k + 1),
                "end",
                format!("the boom still moves at the {which} of step {}", s.action),
            ));
        }
    }
    if s.body_rate[0].abs() > Q || s.body_rate[1].abs() > Q {
        return Err(fail(
            Some(i),
            None,
            "end",
            format!("the body still moves at the {which} of step {}", s.action),
        ));
    }
    Ok(())
}

fn check_sample(file: &TrajectoryFile, i: usize, s: &Sample) -> Result<(), TrajectoryViolation> {
    let lim = &file.robot;
    let speed = s.body_rate[0].hypot_det(s.body_rate[1]);
    if speed > lim.body_speed * (1.0 + REL) + 2.0 * Q {
        return Err(fail(
            Some(i),
            None,
            "body_speed",
            format!("body speed {speed:.6} cells/s exceeds {}", lim.body_speed),
        ));
    }
    let gripping = s.booms.iter().filter(|b| b.contact).count();
    let step = &file.steps[s.action - 1];
    for (k, b) in s.booms.iter().enumerate() {
        if b.length < lim.boom_min - Q || b.length > lim.boom_max + Q {
            let which = if b.length < lim.boom_min {
                "boom_min"
            } else {
                "boom_max"
            };
            return Err(fail(
                Some(i),
                Some(k + 1),
                which,
                format!(
                    "length {} cells is outside {}..{}",
                    b.length, lim.boom_min, lim.boom_max
                ),
            ));
        }
        if b.rate.abs() > lim.extend_speed * (1.0 + REL) + Q {
            return Err(fail(
                Some(i),
                Some(k + 1),
                "extend_speed",
                format!(
                    "length rate {} cells/s exceeds {}",
                    b.rate, lim.extend_speed
                ),
            ));
        }
        if b.swivel_rate.abs() > lim.swivel_rate * (1.0 + REL) + Q {
            return Err(fail(
                Some(i),
                Some(k + 1),
                "swivel_rate",
                format!(
                    "swivel rate {} rad/s exceeds {}",
                    b.swivel_rate, lim.swivel_rate
                ),
            ));
        }
        let moving = step.limb.foot_index() == Some(k);
        if !(b.contact || moving && s.phase != Phase::Translate) {
            return Err(fail(
                Some(i),
                Some(k + 1),
                "contact",
                format!(
                    "the boom lets go although step {} moves {}",
                    s.action, step.limb
                ),
            ));
        }
        if !b.contact && b.tension != 0.0 {
            return Err(fail(
                Some(i),
                Some(k + 1),
                "contact",
                format!("tension {} N on a boom that does not grip", b.tension),
            ));
        }
    }
    if !s.held {
        return Err(fail(
            Some(i),
            None,
            "held",
            format!(
                "no tensions within the limits hold the body at t = {} s ({} gripping)",
                s.t, gripping
            ),
        ));
    }
    let lo = if gripping == 4 {
        lim.tension_min
    } else {
        lim.tension_min_stepping
    };
    let mut net = lim.body_load();
    let mut total = 0.0;
    for (k, b) in s.booms.iter().enumerate().filter(|(_, b)| b.contact) {
        if b.tension < lo - Q || b.tension > lim.tension_max + Q {
            let which = if b.tension < lo {
                "tension_min"
            } else {
                "tension_max"
            };
            return Err(fail(
                Some(i),
                Some(k + 1),
                which,
                format!(
                    "tension {} N is outside {lo}..{}",
                    b.tension, lim.tension_max
                ),
            ));
        }
        let (sn, cs) = super::angle::sin_cos(b.angle);
        net[0] += b.tension * cs;
        net[1] += b.tension * sn;
        total += b.tension;
    }
    // Angles are rounded to 1e-6 rad: the balance holds to that times the tensions. The
    // body's inertia adds at most mass x body_accel while it accelerates.
    let w = lim.body_load();
    let slack = 1e-5 * (total + w[0].abs() + w[1].abs() + 1.0) + lim.mass * lim.body_accel;
    if net[0].abs() > slack || net[1].abs() > slack {
        return Err(fail(
            Some(i),
            None,
            "balance",
            format!(
                "the tensions leave a net force [{:.6}, {:.6}] N on the body",
                net[0], net[1]
            ),
        ));
    }
    if total < lim.tension_min - 4.0 * Q {
        return Err(fail(
            Some(i),
            None,
            "tension_min",
            format!(
                "total tension {total} N is below the preload {}",
                lim.tension_min
            ),
        ));
    }
    Ok(())
}

/// Determinate `sqrt(a^2 + b^2)` (no platform `hypot`).
trait HypotDet {
    fn hypot_det(self, b: f64) -> f64;
}

impl HypotDet for f64 {
    fn hypot_det(self, b: f64) -> f64 {
        (self * self + b * b).sqrt()
    }
}

fn check_rates(
    file: &TrajectoryFile,
    i: usize,
    p: &Sample,
    s: &Sample,
) -> Result<(), TrajectoryViolation> {
    let lim = &file.robot;
    let dt = s.t - p.t;
    if dt <= 0.0 {
        return Ok(());
    }
    let quot = |a: f64, b: f64| (b - a) / dt;
    let v = [quot(p.body[0], s.body[0]), quot(p.body[1], s.body[1])];
    let speed = v[0].hypot_det(v[1]);
    if !within(speed, lim.body_speed, dt) {
        return Err(fail(
            Some(i),
            None,
            "body_speed",
            format!(
                "the body covers {:.6} cells/s since the previous sample, above {}",
                speed, lim.body_speed
            ),
        ));
    }
    let a = [
        quot(p.body_rate[0], s.body_rate[0]),
        quot(p.body_rate[1], s.body_rate[1]),
    ];
    let acc = a[0].hypot_det(a[1]);
    if !within(acc, lim.body_accel, dt) {
        return Err(fail(Some(i), None, "body_accel", format!("the body's velocity changes at {acc:.6} cells/s^2 since the previous sample, above {}", lim.body_accel)));
    }
    for k in 0..4 {
        let (bp, bs) = (&p.booms[k], &s.booms[k]);
        let checks = [
            (
                "extend_speed",
                quot(bp.length, bs.length),
                lim.extend_speed,
                "length changes at",
                "cells/s",
            ),
            (
                "extend_accel",
                quot(bp.rate, bs.rate),
                lim.extend_accel,
                "length rate changes at",
                "cells/s^2",
            ),
            (
                "swivel_rate",
                wrap(bs.angle - bp.angle) / dt,
                lim.swivel_rate,
                "angle changes at",
                "rad/s",
            ),
            (
                "swivel_accel",
                quot(bp.swivel_rate, bs.swivel_rate),
                lim.swivel_accel,
                "swivel rate changes at",
                "rad/s^2",
            ),
        ];
        for (limit, value, max, what, unit) in checks {
            if !within(value, max, dt) {
                return Err(fail(
                    Some(i),
                    Some(k + 1),
                    limit,
                    format!("{what} {value:.6} {unit} since the previous sample, above {max}"),
                ));
            }
        }
    }
    Ok(())
}

//! Trajectory files: `reachbot-trajectory/1` as JSON (one sample a line) and CSV.
//!
//! Every number is rounded to 1e-6 (micro-seconds, micro-cells, micro-radians,
//! micro-newtons) and printed as the shortest decimal that reads back to it, so the same
//! plan gives the same bytes on every machine: the values themselves are computed with
//! IEEE-754 basic operations only (see [`super::angle`]).

use super::action::{Phase, PhaseSpan};
use super::trajectory::{RobotState, Trajectory};
use crate::model::physical::Limits;
use crate::{Cell, Config, Limb};
use serde::{Deserialize, Serialize};
use std::fmt::Write as _;
use thiserror::Error;

/// The format tag of this version of the trajectory file.
pub const TRAJECTORY_FORMAT: &str = "reachbot-trajectory/1";

/// The most samples one trajectory file may hold.
pub const MAX_SAMPLES: usize = 1_000_000;

/// One boom in a sample.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BoomSample {
    /// Length (cells).
    pub length: f64,
    /// Angle at the shoulder (rad, `(-pi, pi]`).
    pub angle: f64,
    /// Length rate (cells/s).
    pub rate: f64,
    /// Swivel rate (rad/s).
    pub swivel_rate: f64,
    /// Tension (N; 0 when not gripping).
    pub tension: f64,
    /// Whether the gripper holds.
    pub contact: bool,
}

/// The robot at one instant.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sample {
    /// Time (s).
    pub t: f64,
    /// The step in progress (1-based, as in plan files).
    pub action: usize,
    /// The sub-motion.
    pub phase: Phase,
    /// Body position (cells; the body cell's lower-left corner).
    pub body: [f64; 2],
    /// Body velocity (cells/s).
    pub body_rate: [f64; 2],
    /// The four booms.
    pub booms: [BoomSample; 4],
    /// Whether tensions within the limits hold the body.
    pub held: bool,
    /// The probability that every gripping boom's grasp holds its tension at this instant
    /// (rounded to 1e-12; 0 when not held). Files before it read as 1.
    #[serde(default = "one")]
    pub p_hold: f64,
}

fn one() -> f64 {
    1.0
}

/// One step of the plan with its timing.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StepTiming {
    /// Step number (1-based).
    pub step: usize,
    /// The part that moves.
    pub limb: Limb,
    /// Where it moves to.
    pub to: Cell,
    /// The configuration after the step.
    pub state: Config,
    /// Start (s).
    pub start_s: f64,
    /// Duration (s).
    pub duration_s: f64,
    /// Its phases.
    pub phases: Vec<PhaseSpan>,
}

/// A physical-model violation as written in the file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ViolationRecord {
    /// Step (1-based; 0 the start stance).
    pub step: usize,
    /// When it first happens (s).
    pub t: f64,
    /// The limit (`boom_min`, `boom_max`, `equilibrium`, `tension_min`, `tension_max`).
    pub limit: String,
    /// The boom (1..4), when one.
    pub boom: Option<usize>,
    /// In words.
    pub message: String,
}

/// A whole trajectory file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrajectoryFile {
    /// Always [`TRAJECTORY_FORMAT`].
    pub format: String,
    /// The limits used.
    pub robot: Limits,
    /// Total execution time (s).
    pub total_s: f64,
    /// The probability that every grasp holds through the whole plan
    /// ([`Trajectory::success`], rounded to 1e-12). Files before it read as `None`.
    #[serde(default)]
    pub success: Option<f64>,
    /// Sampling rate (Hz).
    pub rate_hz: f64,
    /// The start configuration.
    pub start: Config,
    /// The steps with their timing.
    pub steps: Vec<StepTiming>,
    /// Where the plan breaks the physical model (empty when it does not).
    pub violations: Vec<ViolationRecord>,
    /// The samples: each step's start, the rate's grid inside it, and its end.
    pub samples: Vec<Sample>,
}

/// Why a trajectory could not be sampled or read.
#[derive(Debug, Error, PartialEq)]
#[non_exhaustive]
pub enum TrajectoryFileError {
    /// The rate is not a positive number, or gives too many samples.
    #[error("sampling rate {rate_hz} Hz: {reason}")]
    Rate {
        /// The rate asked for.
        rate_hz: f64,
        /// What is wrong.
        reason: String,
    },
    /// The text is not a trajectory file.
    #[error("{origin}:{line}:{col}: {message}")]
    Parse {
        /// Names the text.
        origin: String,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        col: usize,
        /// What the parser said.
        message: String,
    },
    /// The format tag is not [`TRAJECTORY_FORMAT`].
    #[error("{origin}: format is `{found}`, expected `{TRAJECTORY_FORMAT}`")]
    Format {
        /// Names the text.
        origin: String,
        /// The tag found.
        found: String,
    },
}

/// A probability rounded to 12 significant digits: to 1e-12 from 0.1 on (fine enough to
/// tell one failure in a million apart; the formula files always had), and relatively
/// below, so that the tiny successes of plans under a load or on weak rock stay apart
/// instead of all becoming 0 (a success of 2e-29 was written 0). Below 0.1 through Rust's
/// exact decimal formatting and correctly rounded parsing: the same bits everywhere.
pub fn q12(v: f64) -> f64 {
    if !(v > 0.0 && v < 0.1) {
        return (v * 1e12).round() / 1e12;
    }
    format!("{v:.11e}").parse().unwrap_or(v)
}

/// A probability as the summaries print it: six decimals from 0.001 on (and for 0), and
/// five significant digits below, where six decimals would print a rare success as 0.
pub fn probability_text(p: f64) -> String {
    if p == 0.0 || p >= 1e-3 {
        format!("{p:.6}")
    } else {
        format!("{p:.4e}")
    }
}

/// `v` rounded to 1e-6, with -0 made 0.
pub fn q6(v: f64) -> f64 {
    let r = (v * 1e6).round() / 1e6;
    if r == 0.0 {
        0.0
    } else {
        r
    }
}

fn sample_of(s: &RobotState) -> Sample {
    let k = &s.kin;
    Sample {
        t: q6(s.t),
        action: s.step,
        phase: k.phase,
        body: k.body.map(q6),
        body_rate: k.body_rate.map(q6),
        booms: [0, 1, 2, 3].map(|i| {
            let b = k.booms[i];
            BoomSample {
                length: q6(b.length),
                angle: q6(b.angle),
                rate: q6(b.rate),
                swivel_rate: q6(b.swivel_rate),
                tension: q6(s.tensions[i]),
                contact: b.contact,
            }
        }),
        held: s.unheld.is_none(),
        p_hold: q12(s.hold_p),
    }
}

/// The most samples a second a trajectory file may take.
pub const MAX_RATE_HZ: f64 = 1000.0;

/// Checks a sampling rate: above 0 and at most [`MAX_RATE_HZ`] (a caller may check it
/// before any work; [`Trajectory::sample_states`] checks it again).
pub fn check_rate(rate_hz: f64) -> Result<(), TrajectoryFileError> {
    if !(rate_hz.is_finite() && rate_hz > 0.0 && rate_hz <= MAX_RATE_HZ) {
        return Err(TrajectoryFileError::Rate {
            rate_hz,
            reason: "it must be above 0 and at most 1000".into(),
        });
    }
    Ok(())
}

impl Trajectory {
    /// The states at each step's start, at the multiples of `1 / rate_hz` inside the step,
    /// and at its end (so step boundaries appear twice: the end of one step, then the start
    /// of the next).
    pub fn sample_states(&self, rate_hz: f64) -> Result<Vec<RobotState>, TrajectoryFileError> {
        check_rate(rate_hz)?;
        let estimate = self.total_s() * rate_hz + 2.0 * self.actions.len() as f64;
        if estimate > MAX_SAMPLES as f64 {
            return Err(TrajectoryFileError::Rate {
                rate_hz,
                reason: format!(
                    "{:.0} s of motion would need about {estimate:.0} samples, more than {MAX_SAMPLES}",
                    self.total_s()
                ),
            });
        }
        let mut out = Vec::with_capacity(estimate as usize + 1);
        for a in &self.actions {
            out.push(self.state_in(a, a.start_s));
            // Grid times k / rate strictly inside (start, end).
            let mut k = (a.start_s * rate_hz).floor() as u64 + 1;
            loop {
                let t = k as f64 / rate_hz;
                if t >= a.end_s() {
                    break;
                }
                if t > a.start_s {
                    out.push(self.state_in(a, t));
                }
                k += 1;
            }
            out.push(self.state_in(a, a.end_s()));
        }
        Ok(out)
    }

    /// The trajectory file of this trajectory sampled at `rate_hz`.
    pub fn to_file(&self, rate_hz: f64) -> Result<TrajectoryFile, TrajectoryFileError> {
        let samples = self.sample_states(rate_hz)?.iter().map(sample_of).collect();
        Ok(TrajectoryFile {
            format: TRAJECTORY_FORMAT.into(),
            robot: self.limits,
            total_s: q6(self.total_s()),
            success: Some(q12(self.success())),
            rate_hz,
            start: self.start,
            steps: self
                .actions
                .iter()
                .map(|a| StepTiming {
                    step: a.step,
                    limb: a.limb,
                    to: a.to.get(a.limb),
                    state: a.to,
                    start_s: q6(a.start_s),
                    duration_s: q6(a.duration_s),
                    phases: a
                        .phases
                        .iter()
                        .map(|p| PhaseSpan {
                            phase: p.phase,
                            start_s: q6(p.start_s),
                            duration_s: q6(p.duration_s),
                        })
                        .collect(),
                })
                .collect(),
            violations: self
                .violations
                .iter()
                .map(|v| ViolationRecord {
                    step: v.step,
                    t: q6(v.t_s),
                    limit: v.limit.name().into(),
                    boom: v.boom.map(|b| b + 1),
                    message: v.to_string(),
                })
                .collect(),
            samples,
        })
    }
}

fn json<T: Serialize>(v: &T) -> String {
    serde_json::to_string(v).expect("trajectory values serialise")
}

fn list<T: Serialize>(out: &mut String, key: &str, items: &[T], last: bool) {
    let _ = write!(out, "  \"{key}\": [");
    for (i, it) in items.iter().enumerate() {
        out.push_str(if i == 0 { "\n    " } else { ",\n    " });
        out.push_str(&json(it));
    }
    out.push_str(if items.is_empty() { "]" } else { "\n  ]" });
    out.push_str(if last { "\n" } else { ",\n" });
}

impl TrajectoryFile {
    /// The JSON text: one object, one step, violation or sample a line.
    pub fn to_json(&self) -> String {
        let mut out = String::with_capacity(400 * self.samples.len() + 4096);
        out.push_str("{\n");
        let _ = writeln!(out, "  \"format\": {},", json(&self.format));
        let _ = writeln!(out, "  \"robot\": {},", json(&self.robot));
        let _ = writeln!(out, "  \"total_s\": {},", json(&self.total_s));
        if let Some(p) = self.success {
            let _ = writeln!(out, "  \"success\": {},", json(&p));
        }
        let _ = writeln!(out, "  \"rate_hz\": {},", json(&self.rate_hz));
        let _ = writeln!(out, "  \"start\": {},", json(&self.start));
        list(&mut out, "steps", &self.steps, false);
        list(&mut out, "violations", &self.violations, false);
        list(&mut out, "samples", &self.samples, true);
        out.push_str("}\n");
        out
    }

    /// The CSV text: a header, then one row per sample, first column `t` (s).
    pub fn to_csv(&self) -> String {
        let mut out = String::with_capacity(300 * self.samples.len() + 1024);
        out.push_str("t,action,phase,body_x,body_y,body_vx,body_vy,held");
        for b in 1..=4 {
            for f in [
                "length",
                "angle",
                "rate",
                "swivel_rate",
                "tension",
                "contact",
            ] {
                let _ = write!(out, ",boom{b}_{f}");
            }
        }
        out.push_str(",p_hold\n");
        for s in &self.samples {
            let _ = write!(
                out,
                "{},{},{},{},{},{},{},{}",
                s.t,
                s.action,
                s.phase,
                s.body[0],
                s.body[1],
                s.body_rate[0],
                s.body_rate[1],
                u8::from(s.held)
            );
            for b in &s.booms {
                let _ = write!(
                    out,
                    ",{},{},{},{},{},{}",
                    b.length,
                    b.angle,
                    b.rate,
                    b.swivel_rate,
                    b.tension,
                    u8::from(b.contact)
                );
            }
            let _ = write!(out, ",{}", s.p_hold);
            out.push('\n');
        }
        out
    }

    /// Parses JSON trajectory text; `origin` names it in errors.
    pub fn parse(text: &str, origin: &str) -> Result<Self, TrajectoryFileError> {
        let f: TrajectoryFile = serde_json::from_str(text).map_err(|e| {
            let full = e.to_string();
            let suffix = format!(" at line {} column {}", e.line(), e.column());
            TrajectoryFileError::Parse {
                origin: origin.into(),
                line: e.line(),
                col: e.column(),
                message: full.strip_suffix(&suffix).unwrap_or(&full).to_string(),
            }
        })?;
        if f.format != TRAJECTORY_FORMAT {
            return Err(TrajectoryFileError::Format {
                origin: origin.into(),
                found: f.format,
            });
        }
        if f.samples.len() > MAX_SAMPLES {
            return Err(TrajectoryFileError::Rate {
                rate_hz: f.rate_hz,
                reason: format!(
                    "the file holds {} samples, more than {MAX_SAMPLES}",
                    f.samples.len()
                ),
            });
        }
        Ok(f)
    }
}

#[cfg(test)]
mod tests {
    use super::{probability_text, q12};

    #[test]
    fn probabilities_keep_twelve_significant_digits() {
        // From 0.1 on, the rounding to 1e-12 that files always had (the same bits).
        for k in 0..2000 {
            let v = 0.1 + 0.9 * f64::from(k) / 1999.0 + 1.234_567_891_234_5e-14;
            assert_eq!(q12(v), (v * 1e12).round() / 1e12, "{v}");
        }
        // Below, relative: a rare success is not written as 0.
        let tiny = 2.054_612_345_678_9e-29;
        assert_eq!(q12(tiny), 2.054_612_345_68e-29);
        assert_eq!(q12(0.012_345_678_901_234_5), 0.012_345_678_901_2);
        assert_eq!(q12(0.0), 0.0);
        assert_eq!(q12(1.234_567_890_123_4e-300), 1.234_567_890_12e-300);
        assert_eq!(q12(5e-324), 5e-324);
    }

    #[test]
    fn summaries_print_a_rare_success_with_its_digits() {
        assert_eq!(probability_text(0.987_654_321), "0.987654");
        assert_eq!(probability_text(0.001), "0.001000");
        assert_eq!(probability_text(2.054_61e-29), "2.0546e-29");
        assert_eq!(probability_text(5.1e-6), "5.1000e-6");
        assert_eq!(probability_text(0.0), "0.000000");
    }
}

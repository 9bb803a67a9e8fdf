//! The viewer's data block: the plan and its trajectory as compact JSON.
//!
//! Plan steps are arrays (`[limb, x, y, start_ms, duration_ms, phases]`), configurations
//! are 10 integers (feet 1..4 then the body, `x, y` each), and the trajectory's samples are
//! columns of integers: time in milliseconds, body position, boom lengths in thousandths of
//! a cell, angles in milliradians, tensions in millinewtons, hold probabilities in units of
//! 1e-4 ([`SAMPLING_RULE`] says which samples are kept). Integers print the same on every
//! machine, so the block is deterministic.

use crate::style::{self, FEET};
use crate::timeline::{tint, BODY_SPAN, BOOMS, SPAN_TINT, VIOLATION};
use crate::Scene;
use plotters::style::RGBColor;
use reach_core::PlanFile;
use reach_core::CORNER_OFFSETS;
use reach_core::{Config, Limb};
use reach_core::{Phase, TrajectoryFile};
use std::fmt::Write as _;

/// The most trajectory samples the page keeps: longer trajectories are thinned.
pub const MAX_SAMPLES: usize = 8000;

/// Which samples of the trajectory file the page keeps (also printed in the page).
pub const SAMPLING_RULE: &str = "every k-th sample of each step, k = ceil(samples / 8000), \
     and each step's first and last; times to 1 ms, lengths and positions to 0.001 cell, \
     angles to 0.001 rad, tensions to 0.001 N, probabilities to 0.0001";

/// What the physical model's grasp uncertainty adds to a trajectory file, when it has it.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Probabilities {
    /// The probability that every grasp holds through the whole plan.
    pub success: Option<f64>,
    /// For each sample of the file, the probability that every gripping boom's grasp holds
    /// at that instant (absent, or one value per sample).
    pub hold: Option<Vec<f64>>,
}

impl Probabilities {
    /// The probabilities a trajectory file carries, read through its own JSON text, so that
    /// they are found in whatever version of the file has them.
    pub fn of_file(file: &TrajectoryFile) -> Self {
        Self::from_json(&file.to_json())
    }

    /// Reads the optional keys of a trajectory file's JSON text: a top-level `success` and
    /// each sample's `p_hold` (numbers). A key that is absent or not a number is ignored
    /// (the hold column only when every sample has it), so a file written before the keys
    /// existed gives none.
    pub fn from_json(text: &str) -> Self {
        let Ok(v) = serde_json::from_str::<serde_json::Value>(text) else {
            return Self::default();
        };
        let success = v.get("success").and_then(serde_json::Value::as_f64);
        let hold = v
            .get("samples")
            .and_then(serde_json::Value::as_array)
            .and_then(|samples| {
                samples
                    .iter()
                    .map(|s| s.get("p_hold").and_then(serde_json::Value::as_f64))
                    .collect::<Option<Vec<f64>>>()
            });
        Self { success, hold }
    }
}

fn limb_index(l: Limb) -> usize {
    match l {
        Limb::Foot1 => 0,
        Limb::Foot2 => 1,
        Limb::Foot3 => 2,
        Limb::Foot4 => 3,
        Limb::Body => 4,
    }
}

fn phase_index(p: Phase) -> usize {
    match p {
        Phase::Release => 0,
        Phase::Retract => 1,
        Phase::Swivel => 2,
        Phase::Extend => 3,
        Phase::Grasp => 4,
        Phase::Translate => 5,
    }
}

/// `v` in thousandths, rounded (a plain integer in the JSON).
fn milli(v: f64) -> i64 {
    (v * 1000.0).round() as i64
}

fn colour(c: RGBColor) -> String {
    format!("\"#{:02x}{:02x}{:02x}\"", c.0, c.1, c.2)
}

fn string(s: &str) -> String {
    serde_json::to_string(s).unwrap_or_else(|_| "\"\"".into())
}

fn config(c: &Config) -> String {
    let mut v: Vec<String> = c
        .feet
        .iter()
        .flat_map(|f| [f.x.to_string(), f.y.to_string()])
        .collect();
    v.push(c.body.x.to_string());
    v.push(c.body.y.to_string());
    format!("[{}]", v.join(","))
}

/// Comma-joined integers.
fn ints(v: impl IntoIterator<Item = i64>) -> String {
    let mut out = String::new();
    for (i, x) in v.into_iter().enumerate() {
        if i > 0 {
            out.push(',');
        }
        let _ = write!(out, "{x}");
    }
    out
}

/// The indices of the samples kept: see [`SAMPLING_RULE`].
fn kept(traj: &TrajectoryFile) -> Vec<usize> {
    let n = traj.samples.len();
    let k = n.div_ceil(MAX_SAMPLES).max(1);
    let mut out = Vec::with_capacity(n / k + 2 * traj.steps.len() + 1);
    let mut run = 0;
    for (i, s) in traj.samples.iter().enumerate() {
        let first = i == 0 || traj.samples[i - 1].action != s.action;
        let last = i + 1 == n || traj.samples[i + 1].action != s.action;
        if first {
            run = 0;
        }
        if first || last || run % k == 0 {
            out.push(i);
        }
        run += 1;
    }
    out
}

/// The data block of the page.
pub(super) fn encode(
    plan: &PlanFile,
    scene: &Scene,
    traj: &TrajectoryFile,
    probs: &Probabilities,
) -> String {
    let mut o = String::with_capacity(64 * traj.samples.len() + 65536);
    let s = &scene.settings;
    let w = &scene.world;
    o.push('{');
    let _ = write!(
        o,
        "\"title\":{},\"scenario\":{},\"planner\":{},\"status\":{},\"constraints\":{},",
        string(scene.title()),
        string(&plan.scenario),
        string(&plan.planner),
        string(&plan.status),
        string(&plan.constraints.to_string()),
    );
    let _ = write!(
        o,
        "\"fig\":[{},{}],\"world\":[{},{}],\"yDown\":{},\"tick\":{},\"swivels\":{},\"showPath\":{},",
        s.width,
        s.height,
        w.width.max(1),
        w.height.max(1),
        s.y_down,
        scene.tick_step(),
        scene.swivels(),
        s.show_body_path
    );
    let c = [
        ("obstacle", style::OBSTACLE),
        ("grid", style::GRID),
        ("path", style::PATH),
        ("body", style::BODY),
        ("ghost", style::GHOST),
        ("ghostLeg", style::GHOST_LEG),
        ("anchor", style::ANCHOR),
        ("ink", style::INK),
        ("paper", style::PAPER),
        ("violation", VIOLATION),
        ("bodySpan", BODY_SPAN),
    ];
    o.push_str("\"colours\":{");
    for (name, col) in c {
        let _ = write!(o, "\"{name}\":{},", colour(col));
    }
    let list = |cs: &[RGBColor]| cs.iter().map(|&c| colour(c)).collect::<Vec<_>>().join(",");
    let spans = FEET.map(|f| tint(f, SPAN_TINT));
    let _ = write!(
        o,
        "\"feet\":[{}],\"booms\":[{}],\"spans\":[{}]}},",
        list(&FEET),
        list(&BOOMS),
        list(&spans)
    );
    let _ = write!(
        o,
        "\"corners\":[{}],\"lifted\":{},",
        CORNER_OFFSETS
            .iter()
            .map(|(x, y)| format!("[{x},{y}]"))
            .collect::<Vec<_>>()
            .join(","),
        milli(crate::pose::LIFTED_SIDE)
    );
    let rects: Vec<String> = w
        .obstacles
        .iter()
        .map(|r| format!("[{},{},{},{}]", r.min.x, r.min.y, r.max.x, r.max.y))
        .collect();
    let _ = write!(o, "\"obstacles\":[{}],", rects.join(","));
    match &w.anchors {
        Some(a) => {
            let cells: Vec<String> = a.iter().map(|c| format!("[{},{}]", c.x, c.y)).collect();
            let _ = write!(o, "\"anchors\":[{}],", cells.join(","));
        }
        None => o.push_str("\"anchors\":null,"),
    }
    let path: Vec<String> = scene
        .body_path
        .iter()
        .map(|(x, y)| format!("[{x},{y}]"))
        .collect();
    let _ = write!(
        o,
        "\"path\":[{}],\"start\":{},\"goal\":{},",
        path.join(","),
        config(&scene.start),
        config(&scene.goal)
    );
    let subgoals: Vec<String> = scene.subgoals.iter().map(config).collect();
    let _ = write!(
        o,
        "\"subgoals\":[{}],\"next\":[{}],",
        subgoals.join(","),
        ints(scene.next_subgoal.iter().map(|&n| n as i64))
    );
    let steps: Vec<String> = traj
        .steps
        .iter()
        .map(|st| {
            let phases: Vec<String> = st
                .phases
                .iter()
                .map(|p| {
                    format!(
                        "[{},{},{}]",
                        phase_index(p.phase),
                        milli(p.start_s),
                        milli(p.duration_s)
                    )
                })
                .collect();
            format!(
                "[{},{},{},{},{},[{}]]",
                limb_index(st.limb),
                st.to.x,
                st.to.y,
                milli(st.start_s),
                milli(st.duration_s),
                phases.join(",")
            )
        })
        .collect();
    let _ = write!(
        o,
        "\"steps\":[{}],\"totalMs\":{},",
        steps.join(","),
        milli(traj.total_s)
    );
    let r = &traj.robot;
    let _ = write!(
        o,
        "\"limits\":[{},{},{},{}],",
        milli(r.boom_min),
        milli(r.boom_max),
        milli(r.tension_min),
        milli(r.tension_max)
    );
    let keep = kept(traj);
    let at = |i: usize| &traj.samples[i];
    let col4 = |f: &dyn Fn(usize, usize) -> f64| {
        ints(
            keep.iter()
                .flat_map(|&i| (0..4).map(move |b| (i, b)))
                .map(|(i, b)| milli(f(i, b))),
        )
    };
    let _ = write!(
        o,
        "\"samples\":{{\"t\":[{}],\"body\":[{}],\"len\":[{}],\"ang\":[{}],\"ten\":[{}],\"flags\":[{}]",
        ints(keep.iter().map(|&i| milli(at(i).t))),
        ints(keep.iter().flat_map(|&i| at(i).body.map(milli))),
        col4(&|i, b| at(i).booms[b].length),
        col4(&|i, b| at(i).booms[b].angle),
        col4(&|i, b| at(i).booms[b].tension),
        ints(keep.iter().map(|&i| {
            let s = at(i);
            let contact = (0..4)
                .filter(|&b| s.booms[b].contact)
                .fold(0, |m, b| m | (1 << b));
            contact | (i64::from(s.held) << 4)
        })),
    );
    if let Some(hold) = probs
        .hold
        .as_ref()
        .filter(|h| h.len() == traj.samples.len())
    {
        let _ = write!(
            o,
            ",\"hold\":[{}]",
            ints(keep.iter().map(|&i| (hold[i] * 1e4).round() as i64))
        );
    }
    o.push_str("},");
    let violations: Vec<String> = traj
        .violations
        .iter()
        .map(|v| {
            format!(
                "[{},{},{},{},{}]",
                v.step,
                milli(v.t),
                string(&v.limit),
                v.boom.map_or("null".into(), |b| b.to_string()),
                string(&v.message)
            )
        })
        .collect();
    let _ = write!(o, "\"violations\":[{}],", violations.join(","));
    let _ = write!(
        o,
        "\"success\":{},\"samplesInFile\":{},\"sampling\":{}",
        probs
            .success
            .map_or("null".into(), |p| ((p * 1e4).round() as i64).to_string()),
        traj.samples.len(),
        string(SAMPLING_RULE)
    );
    o.push('}');
    o
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn absent_or_malformed_probabilities_are_none() {
        assert_eq!(Probabilities::from_json("{}"), Probabilities::default());
        assert_eq!(
            Probabilities::from_json("not json"),
            Probabilities::default()
        );
        let p = Probabilities::from_json(
            r#"{"success": 0.9, "samples": [{"p_hold": 0.5}, {"p_hold": 0.25}]}"#,
        );
        assert_eq!(p.success, Some(0.9));
        assert_eq!(p.hold, Some(vec![0.5, 0.25]));
        // One sample without it: none at all (a column must be whole).
        let p = Probabilities::from_json(r#"{"samples": [{"p_hold": 0.5}, {}]}"#);
        assert_eq!(p.hold, None);
    }
}

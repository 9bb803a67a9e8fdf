//! The robot's physical model: boom, swivel and body limits, gripper timings, tension
//! limits and the external load, in cells, seconds, radians and newtons.

use crate::model::CORNER_OFFSETS;
use crate::Robot;
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// The shortest leg any configuration can have: a cell centre is never closer than
/// `sqrt(2)/2` cells to a cell corner.
pub const SHORTEST_LEG: f64 = std::f64::consts::FRAC_1_SQRT_2;

/// Whether a leg gets shorter than `boom_min` (cells) strictly inside a body move, with
/// the quadratic's coefficients `(|D|^2, w.D, |w|^2)` when it does: the one decision the
/// strict rule (`body_translation`) and the motion model (`motion::BodyPath`) share, so
/// that a move the rule accepts is one the model accepts (a leg exactly `boom_min` long is
/// within the limits). In doubled cells, integers: the shoulder moves `a0 + t D`, `t` in
/// `[0, 1]`, and `w = a0 - f` from the foot's centre `f`. The squared distance is the
/// quadratic `|w|^2 + 2 t (w.D) + t^2 |D|^2`, least at `t* = -(w.D) / |D|^2` with value
/// `(|w|^2 |D|^2 - (w.D)^2) / |D|^2`. The ends are legal stances, whose legs are at least
/// [`SHORTEST_LEG`] `>= boom_min` long, so the leg is too short somewhere exactly when `t*`
/// lies in (0, 1) and that minimum is below `4 boom_min^2` (doubled): decided with the
/// exact integers on the left and one rounded product on the right.
pub(crate) fn leg_below_boom_min(
    w: [i128; 2],
    d: [i128; 2],
    boom_min: f64,
) -> Option<(i128, i128, i128)> {
    let dd = d[0] * d[0] + d[1] * d[1];
    let wd = w[0] * d[0] + w[1] * d[1];
    let ww = w[0] * w[0] + w[1] * w[1];
    if dd == 0 || !(0 < -wd && -wd < dd) {
        return None;
    }
    // Magnitudes below 2^52 on grids of the model's size: exact in f64.
    let gap = (ww * dd - wd * wd) as f64;
    let limit = 4.0 * boom_min * boom_min;
    (gap < limit * dd as f64).then_some((dd, wd, ww))
}

/// The default fully retracted boom length (cells).
pub const DEFAULT_BOOM_MIN: f64 = 0.5;

/// The robot's physical model as written in a scenario (every field optional).
///
/// Lengths are in cells, times in seconds, angles in radians, forces in newtons. The
/// defaults take one grid cell as one metre: the body is one cell square, and the
/// ReachBot body of Morton, Cutkosky and Pavone (2024, the `reachbot_manipulation` code) is a
/// 1 m cube. `docs/motion.md` gives the source of every default.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MotionModel {
    /// Fully retracted boom length (cells; default 0.5). A foot move retracts its boom to
    /// this length before swivelling. At most [`SHORTEST_LEG`], so that every
    /// configuration of the grid model is within the boom limits.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub boom_min: Option<f64>,
    /// Fully extended boom length (cells; default: the longest leg a configuration within
    /// `max_reach` can have, e.g. 5.70 for `max_reach` 5). At least that.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub boom_max: Option<f64>,
    /// Boom extension and retraction speed limit (cells/s; default 0.5).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub extend_speed: Option<f64>,
    /// Boom extension acceleration limit (cells/s^2; default 0.25).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub extend_accel: Option<f64>,
    /// Swivel rate limit at the body corners (rad/s; default 0.5).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub swivel_rate: Option<f64>,
    /// Swivel acceleration limit (rad/s^2; default 0.3).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub swivel_accel: Option<f64>,
    /// Body speed limit (cells/s; default 1.0).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub body_speed: Option<f64>,
    /// Body acceleration limit (cells/s^2; default 0.1).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub body_accel: Option<f64>,
    /// Time for a gripper to grasp (s; default 2.0).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub grasp_s: Option<f64>,
    /// Time for a gripper to release (s; default 1.0).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub release_s: Option<f64>,
    /// Minimum tension of every gripping boom while all four grip, and the least total
    /// tension (the preload) of the gripping booms at any time (N; default 0.4). Above 0
    /// it keeps the booms taut. The default keeps `tension_max / tension_min` (75) above
    /// 64.03, the largest ratio any stance legal under `strict` needs at `max_reach` 5.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tension_min: Option<f64>,
    /// Minimum tension of each of the three holding booms while a foot is in the air (N;
    /// default 0: one of them may go slack, as the strict profile's `support` rule allows).
    /// Setting it to `tension_min` keeps every gripping boom taut at all times, which plans
    /// legal under `strict` do not guarantee (see `docs/motion.md`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tension_min_stepping: Option<f64>,
    /// Maximum boom tension: the pull the boom, its motor and its gripper can carry (N;
    /// default 30; a boom in tension does not buckle).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tension_max: Option<f64>,
    /// External force on the body besides its weight, `[fx, fy]` (N; default `[0, 0]`).
    /// The total static load is [`Limits::body_load`]: `mass * gravity + load`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub load: Option<[f64; 2]>,
    /// The robot's mass (kg; default 0: weightless and without inertia). The Stanford
    /// group's ReachBot is 10.4 kg.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mass: Option<f64>,
    /// Gravity in the grid's plane, `[gx, gy]` with `y` up (m/s^2, one cell being one
    /// metre; default `[0, 0]`). On a vertical wall on Mars, `[0, -3.71]`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gravity: Option<[f64; 2]>,
}

/// The limits a trajectory obeys: a [`MotionModel`] with its defaults filled in for one
/// robot, validated. Written in trajectory files as `robot`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Limits {
    /// The grid model's reach (cells), copied from the robot.
    pub max_reach: f64,
    /// Fully retracted boom length (cells).
    pub boom_min: f64,
    /// Fully extended boom length (cells).
    pub boom_max: f64,
    /// Boom length rate limit (cells/s).
    pub extend_speed: f64,
    /// Boom length acceleration limit (cells/s^2).
    pub extend_accel: f64,
    /// Swivel rate limit (rad/s).
    pub swivel_rate: f64,
    /// Swivel acceleration limit (rad/s^2).
    pub swivel_accel: f64,
    /// Body speed limit (cells/s).
    pub body_speed: f64,
    /// Body acceleration limit (cells/s^2).
    pub body_accel: f64,
    /// Grasp duration (s).
    pub grasp_s: f64,
    /// Release duration (s).
    pub release_s: f64,
    /// Minimum tension with four booms gripping, and the least total tension (N).
    pub tension_min: f64,
    /// Minimum tension of each holding boom while a foot is in the air (N).
    pub tension_min_stepping: f64,
    /// Maximum tension (N).
    pub tension_max: f64,
    /// External force on the body besides its weight (N).
    pub load: [f64; 2],
    /// Mass (kg; left out of files when 0).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub mass: f64,
    /// Gravity in the grid's plane (m/s^2; left out of files when zero).
    #[serde(default, skip_serializing_if = "is_zero2")]
    pub gravity: [f64; 2],
}

fn is_zero(v: &f64) -> bool {
    *v == 0.0
}

fn is_zero2(v: &[f64; 2]) -> bool {
    v[0] == 0.0 && v[1] == 0.0
}

/// The pull-out strength of one grasp (N): normal with this mean and standard deviation.
/// A grasp holds while its boom's tension stays below its strength, so it holds a
/// tension `t` with probability `Phi((mean - t) / sd)`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GraspStrength {
    /// Mean pull-out strength (N).
    pub mean: f64,
    /// Standard deviation (N; above 0).
    pub sd: f64,
}

impl GraspStrength {
    /// The assumption when nothing is known of the rock (the `reachbot_manipulation`
    /// code's): mean `tension_max`, standard deviation `tension_max / 5`.
    pub fn default_for(tension_max: f64) -> Self {
        Self {
            mean: tension_max,
            sd: tension_max / 5.0,
        }
    }
}

/// A physical model that does not fit the robot or is out of range.
#[derive(Clone, Debug, Error, PartialEq)]
#[error("`robot.{field}` is {value}; {rule}")]
pub struct MotionModelError {
    /// The field.
    pub field: &'static str,
    /// Its value, as written.
    pub value: String,
    /// What it must be.
    pub rule: String,
}

/// The largest force, tension or rate the model accepts: far beyond any robot, small
/// enough that no product of two overflows or loses all precision.
const MAX_MAGNITUDE: f64 = 1e6;

/// The largest gravity component the model accepts (m/s^2): ten times the Earth's.
const MAX_GRAVITY: f64 = 100.0;

/// The longest leg (body corner to foot-cell centre) of any foot within `max_reach` of the
/// body cell, in cells.
pub fn longest_leg(robot: &Robot) -> f64 {
    let r = robot.reach_cells();
    let reach_sq = robot.reach_sq();
    let mut best_sq = 0.0f64;
    for dx in -r..=r {
        for dy in -r..=r {
            if i64::from(dx * dx + dy * dy) > reach_sq {
                continue;
            }
            for (ox, oy) in CORNER_OFFSETS {
                let lx = f64::from(dx - ox) + 0.5;
                let ly = f64::from(dy - oy) + 0.5;
                best_sq = best_sq.max(lx * lx + ly * ly);
            }
        }
    }
    best_sq.sqrt()
}

impl MotionModel {
    /// `boom_min`, or its default [`DEFAULT_BOOM_MIN`] (the strict profile's body-move
    /// rule bounds legs by it).
    pub fn boom_min_or_default(&self) -> f64 {
        self.boom_min.unwrap_or(DEFAULT_BOOM_MIN)
    }

    /// The defaults filled in for `robot`, validated.
    pub fn limits(&self, robot: &Robot) -> Result<Limits, MotionModelError> {
        let longest = longest_leg(robot);
        let l = Limits {
            max_reach: robot.max_reach,
            boom_min: self.boom_min_or_default(),
            boom_max: self.boom_max.unwrap_or(longest),
            extend_speed: self.extend_speed.unwrap_or(0.5),
            extend_accel: self.extend_accel.unwrap_or(0.25),
            swivel_rate: self.swivel_rate.unwrap_or(0.5),
            swivel_accel: self.swivel_accel.unwrap_or(0.3),
            body_speed: self.body_speed.unwrap_or(1.0),
            body_accel: self.body_accel.unwrap_or(0.1),
            grasp_s: self.grasp_s.unwrap_or(2.0),
            release_s: self.release_s.unwrap_or(1.0),
            tension_min: self.tension_min.unwrap_or(0.4),
            tension_min_stepping: self.tension_min_stepping.unwrap_or(0.0),
            tension_max: self.tension_max.unwrap_or(30.0),
            load: self.load.unwrap_or([0.0, 0.0]),
            mass: self.mass.unwrap_or(0.0),
            gravity: self.gravity.unwrap_or([0.0, 0.0]),
        };
        let err = |field, value: f64, rule: String| MotionModelError {
            field,
            value: value.to_string(),
            rule,
        };
        if !(l.boom_min > 0.0 && l.boom_min <= SHORTEST_LEG) {
            return Err(err(
                "boom_min",
                l.boom_min,
                format!("it must be above 0 and at most {SHORTEST_LEG:.4} cells, the shortest leg of any configuration"),
            ));
        }
        if !(l.boom_max >= longest && l.boom_max <= MAX_MAGNITUDE) {
            return Err(err(
                "boom_max",
                l.boom_max,
                format!(
                    "it must be at least {longest:.4} cells, the longest leg within max_reach {}",
                    robot.max_reach
                ),
            ));
        }
        for (field, v) in [
            ("extend_speed", l.extend_speed),
            ("extend_accel", l.extend_accel),
            ("swivel_rate", l.swivel_rate),
            ("swivel_accel", l.swivel_accel),
            ("body_speed", l.body_speed),
            ("body_accel", l.body_accel),
        ] {
            if !(1e-6..=MAX_MAGNITUDE).contains(&v) {
                return Err(err(
                    field,
                    v,
                    format!("it must be from 1e-6 to {MAX_MAGNITUDE:e}"),
                ));
            }
        }
        for (field, v) in [
            ("grasp_s", l.grasp_s),
            ("release_s", l.release_s),
            ("tension_min", l.tension_min),
            ("tension_min_stepping", l.tension_min_stepping),
        ] {
            if !(0.0..=MAX_MAGNITUDE).contains(&v) {
                return Err(err(
                    field,
                    v,
                    format!("it must be from 0 to {MAX_MAGNITUDE:e}"),
                ));
            }
        }
        let floor = l.tension_min.max(l.tension_min_stepping);
        if !(l.tension_max > floor && l.tension_max <= MAX_MAGNITUDE) {
            return Err(err(
                "tension_max",
                l.tension_max,
                format!("it must be above tension_min and tension_min_stepping ({floor}) and at most {MAX_MAGNITUDE:e}"),
            ));
        }
        for v in l.load {
            if !(v.is_finite() && v.abs() <= MAX_MAGNITUDE) {
                return Err(err(
                    "load",
                    v,
                    format!("each component must be finite and at most {MAX_MAGNITUDE:e} in size"),
                ));
            }
        }
        if !(0.0..=MAX_MAGNITUDE).contains(&l.mass) {
            return Err(err(
                "mass",
                l.mass,
                format!("it must be from 0 to {MAX_MAGNITUDE:e} kg"),
            ));
        }
        for v in l.gravity {
            if !(v.is_finite() && v.abs() <= MAX_GRAVITY) {
                return Err(err(
                    "gravity",
                    v,
                    format!(
                        "each component must be finite and at most {MAX_GRAVITY} m/s^2 in size"
                    ),
                ));
            }
        }
        let w = l.body_load();
        if !(w[0].abs() <= MAX_MAGNITUDE && w[1].abs() <= MAX_MAGNITUDE) {
            return Err(err(
                "mass",
                l.mass,
                format!("mass x gravity + load must be at most {MAX_MAGNITUDE:e} N in size"),
            ));
        }
        Ok(l)
    }
}

impl Limits {
    /// The static load on the body (N): its weight `mass * gravity` plus the external
    /// `load`. The one number every rule, check and tension solve balances.
    pub fn body_load(&self) -> [f64; 2] {
        [
            self.mass * self.gravity[0] + self.load[0],
            self.mass * self.gravity[1] + self.load[1],
        ]
    }

    /// The load while the body accelerates at `accel` (cells/s^2, one cell a metre): the
    /// static load plus the inertial term `-mass * accel`.
    pub fn load_accelerating(&self, accel: [f64; 2]) -> [f64; 2] {
        let w = self.body_load();
        [w[0] - self.mass * accel[0], w[1] - self.mass * accel[1]]
    }

    /// The default model for `robot`.
    pub fn defaults(robot: &Robot) -> Self {
        MotionModel::default()
            .limits(robot)
            .expect("the defaults fit every valid robot")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn longest_leg_at_reach_5() {
        // Foot (-4, -3) (dist_sq 25) from the top-right corner (1, 1): the leg runs to the
        // centre (-3.5, -2.5), a vector (-4.5, -3.5) of length 5.70.
        let l = longest_leg(&Robot::new(5.0));
        assert!((l - (4.5f64 * 4.5 + 3.5 * 3.5).sqrt()).abs() < 1e-12, "{l}");
    }

    #[test]
    fn defaults_and_errors() {
        let robot = Robot::new(5.0);
        let l = Limits::defaults(&robot);
        assert_eq!((l.boom_min, l.tension_min, l.tension_max), (0.5, 0.4, 30.0));
        assert!(l.boom_max > 5.7 && l.boom_max < 5.71);
        let bad = MotionModel {
            boom_max: Some(5.0),
            ..MotionModel::default()
        };
        assert_eq!(
            bad.limits(&robot).unwrap_err().to_string(),
            "`robot.boom_max` is 5; it must be at least 5.7009 cells, the longest leg within max_reach 5"
        );
        let bad = MotionModel {
            boom_min: Some(0.8),
            ..MotionModel::default()
        };
        assert_eq!(bad.limits(&robot).unwrap_err().field, "boom_min");
        let bad = MotionModel {
            tension_max: Some(0.3),
            ..MotionModel::default()
        };
        assert_eq!(bad.limits(&robot).unwrap_err().field, "tension_max");
        let bad = MotionModel {
            swivel_rate: Some(f64::NAN),
            ..MotionModel::default()
        };
        assert_eq!(bad.limits(&robot).unwrap_err().field, "swivel_rate");
    }

    #[test]
    fn every_field_is_optional_in_ron() {
        // Scenario files are read with RON's implicit `Some`.
        let ron = ron::Options::default()
            .with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME);
        let m: MotionModel = ron
            .from_str("(tension_max: 50.0, load: (0.0, -37.1))")
            .unwrap();
        assert_eq!(m.tension_max, Some(50.0));
        assert_eq!(m.load, Some([0.0, -37.1]));
        let m: MotionModel = ron.from_str("()").unwrap();
        assert_eq!(m, MotionModel::default());
    }
}

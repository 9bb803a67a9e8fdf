//! The motion half of task-and-motion planning: timed trajectories of a plan's actions
//! under the robot's physical limits, with the boom tensions that hold the body.
//!
//! - [`MotionModel`] (a scenario's physical model, every field optional) resolves to
//!   [`Limits`] for one robot.
//! - [`Trajectory::new`] times a plan: each foot move as release, retract, swivel, extend,
//!   grasp ([`ActionMotion`]), each body move as a time-optimal translation
//!   ([`BodyPath`]); it lists the [`MotionViolation`]s, where the plan cannot be executed
//!   within the model (boom lengths, or no tensions hold the body).
//! - [`Trajectory::state_at`] gives the continuous state at any time (for animation);
//!   [`Trajectory::to_file`] samples it into a [`TrajectoryFile`] (JSON or CSV), and
//!   [`verify_trajectory`] checks a file against every limit.
//! - [`action_duration`] and [`time_to_go_lower_bound`] serve planners that minimise
//!   execution time.
//!
//! The module uses only the model types of the crate root. Every number it computes comes
//! from IEEE-754 basic operations and square roots ([`angle`] replaces the platform's
//! trigonometry), so trajectory files are byte-identical on every machine. The model and
//! the equations are in `docs/motion.md`.

mod action;
pub mod angle;
mod file;
mod kinematics;
pub mod normal;
mod path;
mod ramp;
mod success;
mod tension;
mod trajectory;
mod verify;

pub use action::{
    action_duration, foot_move_lower_bound, time_to_go_lower_bound, ActionMotion, BoomState,
    Kinematics, NotOneMove, Phase, PhaseSpan,
};
pub use file::{
    check_rate, probability_text, q12, q6, BoomSample, Sample, StepTiming, TrajectoryFile,
    TrajectoryFileError, ViolationRecord, MAX_RATE_HZ, MAX_SAMPLES, TRAJECTORY_FORMAT,
};
pub use kinematics::{boom, foot_point, shoulder, swivel, Polar};
// The physical model is data of the robot (model/physical.rs); the motion layer times
// plans with it and keeps its public paths.
pub use crate::model::physical::{
    longest_leg, GraspStrength, Limits, MotionModel, MotionModelError, DEFAULT_BOOM_MIN,
    SHORTEST_LEG,
};
pub use path::{body_lower_bound, BodyPath};
pub use ramp::Ramp;
pub use success::{
    hold_probability, ln_hold_probability, most_likely_hold, LikelyHold, MAX_NEWTON_STEPS,
};
pub use tension::{hold, least_ratio, TensionBounds, TensionLimit};
pub use trajectory::{
    action_ln_hold, action_peaks, local_action_peaks, most_likely_tensions, plan_ln_success,
    stance_ln_hold, stance_tensions, start_peaks, MotionLimit, MotionViolation, RobotState,
    Trajectory,
};
pub use verify::{verify_trajectory, TrajectoryReport, TrajectoryViolation};

//! A plan's time under its robot's own motion model, and whether a trajectory file is a
//! plan's.

use crate::motion::{Trajectory, TrajectoryFile, TrajectoryFileError};
use crate::plan::{PlanFile, PlanTimingError};
use crate::scenario::files::extension_of;
use std::path::Path;

/// How a trajectory is written, by the file's extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TrajectoryFormat {
    /// `.json`: the `reachbot-trajectory/1` file.
    Json,
    /// `.csv`: one row per sample.
    Csv,
}

impl TrajectoryFormat {
    /// The format a path's extension names (any case), if any.
    pub fn from_path(path: &Path) -> Option<Self> {
        match extension_of(path).as_deref() {
            Some("json") => Some(Self::Json),
            Some("csv") => Some(Self::Csv),
            _ => None,
        }
    }
}

/// The text of `traj` sampled at `rate_hz` in `format`, and the file it came from: what
/// `reach trajectory -o` writes.
pub fn encode_trajectory(
    traj: &Trajectory,
    rate_hz: f64,
    format: TrajectoryFormat,
) -> Result<(String, TrajectoryFile), TrajectoryFileError> {
    let file = traj.to_file(rate_hz)?;
    let text = match format {
        TrajectoryFormat::Json => file.to_json(),
        TrajectoryFormat::Csv => file.to_csv(),
    };
    Ok((text, file))
}

/// The timed trajectory of a plan that moves, under the motion model its robot carries
/// ([`PlanFile::motion_trajectory`]): what `reach trajectory` and Python's
/// `Plan.trajectory()` time. A plan with no actions has nothing to time
/// ([`PlanTimingError::NoActions`]).
pub fn time_plan(plan: &PlanFile) -> Result<Trajectory, PlanTimingError> {
    plan.motion_trajectory()
}

/// Where the trajectory `file` differs from being `plan`'s, in words (`None` when it is the
/// plan's: same start, same limits, the same configurations step by step).
pub fn trajectory_mismatch(plan: &PlanFile, file: &TrajectoryFile) -> Option<String> {
    if file.start != plan.start {
        return Some("another start".into());
    }
    if plan.robot.motion_limits().ok() != Some(file.robot) {
        return Some("other limits than the plan's robot".into());
    }
    if file.steps.len() != plan.steps.len() {
        return Some(format!(
            "{} steps, the plan has {}",
            file.steps.len(),
            plan.steps.len()
        ));
    }
    let k = file
        .steps
        .iter()
        .zip(&plan.steps)
        .position(|(t, p)| t.state != p.state)?;
    Some(format!("step {} differs", k + 1))
}

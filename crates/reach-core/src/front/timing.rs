//! A plan's time under its robot's own motion model, and whether a trajectory file is a
//! plan's.

use crate::motion::{Trajectory, TrajectoryFile};
use crate::plan::{PlanFile, PlanTimingError};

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

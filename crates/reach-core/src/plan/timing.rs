//! A plan file's timed trajectory under the physical model its robot carries, and the
//! optional per-step `start` and `duration` keys it may record.

use super::PlanFile;
use crate::model::GraspTable;
use crate::motion::normal::exp;
use crate::motion::{
    most_likely_tensions, plan_ln_success, q12, q6, MotionModelError, NotOneMove, Trajectory,
};
use thiserror::Error;

/// Why a plan file has no trajectory.
#[derive(Clone, Debug, PartialEq, Error)]
#[non_exhaustive]
pub enum PlanTimingError {
    /// The robot's physical model does not fit its reach (files are validated as they are
    /// read, so only a plan built in code can say this).
    #[error(transparent)]
    Model(#[from] MotionModelError),
    /// A step moves no part, or more than one.
    #[error(transparent)]
    NotOneMove(#[from] NotOneMove),
    /// The plan has no actions (a planner that ran out of budget before its first move
    /// writes such a plan): a trajectory of it would claim a motion that never happens.
    #[error(
        "nothing to time: the plan has no actions{}; a trajectory is made only of a plan that moves",
        status_note(.status)
    )]
    NoActions {
        /// The plan's status code.
        status: String,
    },
}

/// ` (status CODE)`, or nothing for a file that records no status.
fn status_note(status: &str) -> String {
    if status.is_empty() {
        String::new()
    } else {
        format!(" (status {status})")
    }
}

impl PlanFile {
    /// The plan's timed trajectory under its robot's physical model
    /// ([`Robot::motion_limits`](crate::Robot::motion_limits)): every action time-optimal
    /// under the limits, back to back from 0, with the places where the plan breaks the
    /// model ([`Trajectory::violations`]).
    pub fn trajectory(&self) -> Result<Trajectory, PlanTimingError> {
        let limits = self.robot.motion_limits()?;
        let states: Vec<_> = self.steps.iter().map(|s| s.state).collect();
        let grasp = GraspTable::new(self.world.grasp.as_ref(), limits.tension_max);
        Ok(Trajectory::with_grasp(limits, grasp, self.start, &states)?)
    }

    /// Records the success probability of `traj` (this plan's, [`Self::trajectory`]) when
    /// it carries a load or declared grasp strengths ([`Trajectory::most_likely`]) or was
    /// planned under the risk objective; other plans keep their bytes.
    pub fn set_success(&mut self, traj: &Trajectory) {
        let risk = self.objective == Some(crate::ObjectiveName::Risk);
        self.success = (risk || traj.most_likely()).then(|| q12(traj.success()));
    }

    /// [`Self::set_success`] of this plan's trajectory, computed from its states alone
    /// ([`plan_ln_success`]: the same bits, without timing the plan or finding its
    /// violations, which the success does not use); the errors of [`Self::trajectory`].
    pub fn record_success(&mut self) -> Result<(), PlanTimingError> {
        let limits = self.robot.motion_limits()?;
        let mut prev = &self.start;
        for (k, s) in self.steps.iter().enumerate() {
            let moved = prev.diff(&s.state).len();
            if moved != 1 {
                return Err(NotOneMove { step: k + 1, moved }.into());
            }
            prev = &s.state;
        }
        let grasp = GraspTable::new(self.world.grasp.as_ref(), limits.tension_max);
        let risk = self.objective == Some(crate::ObjectiveName::Risk);
        self.success = (risk || most_likely_tensions(&limits, &grasp)).then(|| {
            let states: Vec<_> = self.steps.iter().map(|s| s.state).collect();
            q12(exp(plan_ln_success(&limits, &grasp, &self.start, &states)))
        });
        Ok(())
    }

    /// [`Self::trajectory`] of a plan that moves: [`PlanTimingError::NoActions`] for a plan
    /// without actions. What `reach trajectory` and Python's `Plan.trajectory()` time.
    pub fn motion_trajectory(&self) -> Result<Trajectory, PlanTimingError> {
        if self.steps.is_empty() {
            return Err(PlanTimingError::NoActions {
                status: self.status.clone(),
            });
        }
        self.trajectory()
    }

    /// Records each step's `start` and `duration` (s, rounded to 1e-6 as trajectory files
    /// are) from `traj`, which must be this plan's ([`Self::trajectory`]).
    pub fn set_timing(&mut self, traj: &Trajectory) {
        for (s, (start, duration)) in self.steps.iter_mut().zip(traj.step_times()) {
            s.start = Some(q6(start));
            s.duration = Some(q6(duration));
        }
    }

    /// Removes every step's timing.
    pub fn clear_timing(&mut self) {
        for s in &mut self.steps {
            s.start = None;
            s.duration = None;
        }
    }
}

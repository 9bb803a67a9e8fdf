//! The one subgoal loop of the guided planners (`greedy`, `greedy-recover`, `hybrid`):
//! the guide's subgoals in order, each leg from where the last one ended, until one ends
//! the plan.

use super::outcome::finish;
use super::{Outcome, Quality, Stats, Status, Step, Termination};
use crate::guide::{Guide, SubgoalKind};
use crate::Config;

/// One subgoal of a guide, as a leg of the plan is to reach it.
pub(crate) struct Leg<'g> {
    /// Its index among the guide's subgoals (a stuck plan's `subproblem`).
    pub k: usize,
    /// The subgoal configuration.
    pub goal: &'g Config,
    /// What reaching it means.
    pub kind: SubgoalKind,
}

/// Follows `guide` from `cur` (a configuration, or a packed key): `leg` solves each
/// subgoal in turn, appending its moves to the steps and its counts to the statistics,
/// leaves `cur` where it ended and returns the status that ends the plan there (`None`:
/// reached, on to the next). Reaching every subgoal is a feasible plan; the outcome
/// carries the guide.
pub(crate) fn follow_guide<S>(
    guide: Guide,
    mut cur: S,
    term: &Termination,
    mut leg: impl FnMut(Leg<'_>, &mut S, &mut Vec<Step>, &mut Stats) -> Option<Status>,
) -> Outcome {
    let mut steps = Vec::new();
    let mut stats = Stats::default();
    let mut status = Status::Solved {
        quality: Quality::Feasible,
    };
    for (k, (goal, &kind)) in guide.subgoals.iter().zip(&guide.kinds).enumerate() {
        if let Some(s) = leg(Leg { k, goal, kind }, &mut cur, &mut steps, &mut stats) {
            status = s;
            break;
        }
    }
    finish(Outcome::with_guide(status, steps, guide, stats), term)
}

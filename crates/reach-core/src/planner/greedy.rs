//! `greedy`: the paper's fixed-gait greedy planner, guided by an A* body path cut into
//! line-of-sight subgoals.
//!
//! Per subproblem it runs the gait ([`gait`](super::gait)) toward the subgoal and stops
//! where a whole cycle moves nothing, saying where ("stuck"): it never carries on from a
//! subgoal it did not reach. With the default settings this is the paper's planner as
//! written. The `stance` option ([`SubgoalStance`]) changes only what an intermediate
//! subgoal demands of the feet; a [`GivenGuide`] replaces the planned body path or
//! subgoals.

use super::follow_guide::follow_guide;
use super::gait::{prepare, run_gait, Cycles, GaitEnd, GaitTarget, HindDistance};
use super::outcome::finish;
use super::{Outcome, Planner, Problem, Stats, Status, Termination};
use crate::guide::{GivenGuide, SubgoalStance};

/// The fixed-gait greedy planner.
#[derive(Clone, Debug)]
pub struct Greedy {
    /// Cells by which obstacles and the border are grown for the body path.
    pub inflate: u32,
    /// Which feet intermediate subgoals fix (the paper: the default stance).
    pub stance: SubgoalStance,
    /// How the hind-foot rule measures distance.
    pub hind: HindDistance,
    /// A body path or subgoals to follow instead of the planned ones.
    pub guide: GivenGuide,
}

impl Default for Greedy {
    fn default() -> Self {
        Self {
            inflate: 2,
            stance: SubgoalStance::Default,
            hind: HindDistance::Cells,
            guide: GivenGuide::default(),
        }
    }
}

impl Planner for Greedy {
    fn name(&self) -> &'static str {
        "greedy"
    }

    fn solve_with(&self, problem: &Problem, term: &Termination) -> Outcome {
        let guide = match prepare(problem, self.inflate, &self.guide, self.stance, term) {
            Ok(g) => g,
            Err(status) => return finish(Outcome::failed(status, Stats::default()), term),
        };
        follow_guide(guide, problem.start, term, |leg, cur, steps, stats| {
            let target = GaitTarget {
                goal: *leg.goal,
                kind: leg.kind,
            };
            let end = run_gait(
                problem,
                cur,
                &target,
                self.hind,
                Cycles::Unchanged,
                steps,
                stats,
                term,
            );
            match end {
                GaitEnd::Reached => None,
                GaitEnd::Stuck => Some(Status::Stuck {
                    subproblem: leg.k,
                    state: *cur,
                }),
                GaitEnd::OutOfBudget(limit) => Some(Status::BudgetExhausted {
                    limit,
                    lower_bound: None,
                }),
            }
        })
    }
}

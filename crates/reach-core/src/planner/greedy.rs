//! `greedy`: the paper's fixed-gait greedy planner, guided by an A* body path cut into
//! line-of-sight subgoals.
//!
//! Per subproblem it runs the gait ([`gait`](super::gait)) toward the subgoal and stops
//! where a whole cycle moves nothing, saying where ("stuck"): it never carries on from a
//! subgoal it did not reach. With the default settings this is the paper's planner as
//! written. The `stance` option ([`SubgoalStance`]) changes only what an intermediate
//! subgoal demands of the feet; a [`GivenGuide`] replaces the planned body path or
//! subgoals.

use super::gait::{prepare, run_gait, Cycles, GaitEnd, GaitTarget, HindDistance};
use super::outcome::finish;
use super::{Outcome, Planner, Problem, Quality, Stats, Status, Termination};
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
        let mut stats = Stats::default();
        let guide = match prepare(problem, self.inflate, &self.guide, self.stance, term) {
            Ok(g) => g,
            Err(status) => return finish(Outcome::failed(status, stats), term),
        };
        let mut cur = problem.start;
        let mut steps = Vec::new();
        let mut status = Status::Solved {
            quality: Quality::Feasible,
        };
        for (k, (goal, kind)) in guide.subgoals.iter().zip(&guide.kinds).enumerate() {
            let target = GaitTarget {
                goal: *goal,
                kind: *kind,
            };
            let end = run_gait(
                problem,
                &mut cur,
                &target,
                self.hind,
                Cycles::Unchanged,
                &mut steps,
                &mut stats,
                term,
            );
            match end {
                GaitEnd::Reached => {}
                GaitEnd::Stuck => {
                    status = Status::Stuck {
                        subproblem: k,
                        state: cur,
                    };
                    break;
                }
                GaitEnd::OutOfBudget(limit) => {
                    status = Status::BudgetExhausted {
                        limit,
                        lower_bound: None,
                    };
                    break;
                }
            }
        }
        finish(Outcome::with_guide(status, steps, guide, stats), term)
    }
}

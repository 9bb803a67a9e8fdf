//! `auto` under the time objective: A* on execution time after the action phases.

use super::cost_phase::CostEnd;
use super::Auto;
use crate::motion::Limits;
use crate::planner::outcome::{finish, plan_micros};
use crate::planner::{Outcome, Problem, Stats, Step, Termination};

impl Auto {
    /// Under the time objective, after the action phases left `seed` (the plan with the
    /// fewest actions they found): [`Auto::beat_seed`] on execution time. Stopped, it
    /// keeps the seed and states the largest `f` it expanded as a bound on the time
    /// (`lower_bound_us`; `lower_bound`, which counts actions, is left out).
    pub(super) fn fastest(
        &self,
        problem: &Problem,
        lim: Limits,
        term: &Termination,
        seed: Option<Vec<Step>>,
        stats: Stats,
    ) -> Outcome {
        let seed = seed.map(|s| {
            let us = plan_micros(&lim, problem.start, &s);
            (s, us)
        });
        let o = match self.beat_seed(problem, term, seed, stats) {
            CostEnd::Found(mut best) => {
                best.lower_bound_us = Some(plan_micros(&lim, problem.start, &best.steps));
                best
            }
            CostEnd::Kept(mut o, lb) => {
                o.lower_bound_us = Some(lb).filter(|&b| b > 0);
                o
            }
            CostEnd::Unseeded(best) => best,
        };
        finish(o, term)
    }
}

//! `auto` under the risk objective: A* on risk costs after the action phases, and the
//! `--min-success` handling of their plan.

use super::cost_phase::CostEnd;
use super::Auto;
use crate::exact::risk::{plan_risk_cost, plan_success};
use crate::motion::Limits;
use crate::planner::outcome::{finish, states};
use crate::planner::{Outcome, Problem, Stats, Status, Step, Termination};

impl Auto {
    /// Under the risk objective, after the action phases left `seed` (the plan with the
    /// fewest actions they found): [`Auto::beat_seed`] on risk costs. Under
    /// `--min-success` a seed less likely to succeed is no incumbent; if nothing is found
    /// its success is the best a [`Status::TooRisky`] names. Costs are in risk units, so
    /// no `lower_bound_us`.
    pub(super) fn safest(
        &self,
        problem: &Problem,
        lim: Limits,
        term: &Termination,
        seed: Option<Vec<Step>>,
        stats: Stats,
    ) -> Outcome {
        let env = &problem.env;
        let mut seed_success = None;
        let seed = match problem.min_success {
            Some(p) => seed.filter(|s| {
                let ok = plan_success(&lim, env, problem.start, &states(s));
                seed_success = Some(ok);
                ok >= p
            }),
            None => seed,
        };
        let seed = seed.map(|s| {
            let cost = plan_risk_cost(&lim, env, problem.start, &states(&s));
            (s, cost)
        });
        let o = match self.beat_seed(problem, term, seed, stats) {
            CostEnd::Found(o) | CostEnd::Kept(o, _) => o,
            // Naming the action plan's success under `--min-success`.
            CostEnd::Unseeded(mut best) => {
                if let (Some(p), Some(_)) = (problem.min_success, seed_success) {
                    let limit = match best.status {
                        Status::Infeasible { .. } => Some(None),
                        Status::BudgetExhausted { limit, .. } => Some(Some(limit)),
                        _ => None,
                    };
                    if let Some(limit) = limit {
                        best.status = Status::TooRisky {
                            min_success: p,
                            best: seed_success,
                            limit,
                        };
                    }
                }
                best
            }
        };
        finish(o, term)
    }
}

//! `--min-success P`: a planner whose plans are refused below success probability `P`.

use super::{AStar, Outcome, Planner, Problem, Quality, Status, TableCache, Termination};
use crate::exact::risk::plan_success;
use crate::motion::Limits;
use crate::{Objective, Profile};

/// Any planner under `--min-success` ([`Problem::min_success`]). Under the risk objective the
/// searches prune partial plans already less likely than `P` (exact: `-ln p` only grows);
/// their plan is kept if it meets `P` (it does, but for the rounding of
/// `exact/risk.rs`). Under another objective the inner planner's plan is kept when it
/// meets `P`; otherwise A* on risk costs, pruned at `P`, looks for one in what is left of the
/// budget (a plan it finds is only `feasible` for the inner objective). No plan that meets
/// `P`: [`Status::TooRisky`], `infeasible` only when a search was exhaustive.
pub struct MinSuccess {
    /// The planner whose plans are checked.
    pub inner: Box<dyn Planner + Send + Sync>,
    /// Pattern tables for the fallback search.
    pub tables: TableCache,
}

impl Planner for MinSuccess {
    fn name(&self) -> &'static str {
        self.inner.name()
    }

    fn solve_with(&self, problem: &Problem, term: &Termination) -> Outcome {
        let o = self.inner.solve_with(problem, term);
        let Some(p) = problem.min_success else {
            return o;
        };
        if !o.status.reaches_goal() {
            // A search pruned at `P` (or any search) that proved no plan, or stopped: no
            // plan that meets `P`, proved or not found.
            let limit = match o.status {
                Status::Infeasible { max_depth: None } => None,
                Status::BudgetExhausted { limit, .. } => Some(limit),
                _ => return o,
            };
            let mut o = o;
            o.status = Status::TooRisky {
                min_success: p,
                best: None,
                limit,
            };
            return o;
        }
        let lim = match problem.objective {
            Objective::Time(l) | Objective::Risk(l) => l,
            Objective::Actions => problem
                .env
                .robot()
                .motion_limits()
                .unwrap_or_else(|_| Limits::defaults(problem.env.robot())),
        };
        let states = super::outcome::states(&o.steps);
        let got = plan_success(&lim, &problem.env, problem.start, &states);
        if got >= p {
            return o;
        }
        let refused = |best: f64, limit| {
            Outcome::failed(
                Status::TooRisky {
                    min_success: p,
                    best: Some(best),
                    limit,
                },
                o.stats.clone(),
            )
        };
        if let Objective::Risk(_) = problem.objective {
            // The most likely plan, to within rounding, and still below `P`.
            return refused(got, None);
        }
        let risk = Problem::new(
            problem.env.clone(),
            Profile::new(problem.profile.name()),
            problem.start,
            problem.goal,
        )
        .with_objective(Objective::Risk(lim))
        .with_min_success(Some(p));
        let astar = AStar {
            tables: self.tables.clone(),
            ..AStar::default()
        };
        let mut r = astar.solve_with(&risk, term);
        r.stats.absorb(&o.stats);
        match r.status {
            Status::Solved { .. } => {
                r.status = Status::Solved {
                    quality: Quality::Feasible,
                };
                r
            }
            // Pruned at `P`: a proof that no plan meets it, or a search that stopped.
            Status::Infeasible { max_depth: None } => refused(got, None),
            Status::BudgetExhausted { limit, .. } => refused(got, Some(limit)),
            _ => r,
        }
    }
}

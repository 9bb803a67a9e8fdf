//! Solving a scenario under a termination (or answering it from a plan library), building
//! its plan file and re-checking it with the independent checker; what the solve proved;
//! the one-line summary `reach plan` prints.

use crate::library::{Library, LibraryError};
use crate::plan::{check_plan, PlanFile, PlanTimingError, PlanViolation};
use crate::planner::{
    planner_by_name, Outcome, Quality, Stats, Status, TableCache, Termination, UnknownPlanner,
};
use crate::scenario::Scenario;
use thiserror::Error;

/// Why a solve gave no plan file.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum SolveError {
    /// The scenario names no known planner.
    #[error(transparent)]
    Planner(UnknownPlanner),
    /// The library cannot answer this scenario (another world, robot or profile; a goal
    /// that is no station).
    #[error(transparent)]
    Library(LibraryError),
    /// A bug: the planner's plan fails the independent checker.
    #[error("planner `{planner}` produced a plan the checker rejects: {violation}")]
    Rejected {
        /// The planner.
        planner: String,
        /// The first broken rule.
        violation: PlanViolation,
    },
    /// A bug: the library's plan fails the independent checker.
    #[error("the library answered with a plan the checker rejects: {violation}")]
    LibraryRejected {
        /// The first broken rule.
        violation: PlanViolation,
    },
}

impl SolveError {
    /// Whether the error is a bug in reach (a plan the checker rejects), not bad input.
    pub fn is_bug(&self) -> bool {
        matches!(self, Self::Rejected { .. } | Self::LibraryRejected { .. })
    }
}

/// A solved scenario: the scenario as used, what the planner returned and its plan file,
/// which the independent checker accepted.
#[derive(Debug)]
pub struct Solved {
    /// The scenario (with any overrides in place).
    pub scenario: Scenario,
    /// What the planner returned.
    pub outcome: Outcome,
    /// The plan file, re-checked.
    pub plan: PlanFile,
}

/// Plans `scenario` with its planner under `term`, builds the plan file (`no_timing`: the
/// wall-clock figure written as 0, so the file's bytes are the same from run to run) and
/// re-checks it.
pub fn solve(
    scenario: Scenario,
    term: &Termination,
    no_timing: bool,
) -> Result<Solved, SolveError> {
    solve_edited(scenario, term, |plan| {
        if no_timing {
            plan.stats.seconds = 0.0;
        }
    })
}

/// [`solve`], with `edit` applied to the plan file before the re-check (tests reach the
/// checker's bug path by corrupting it here).
pub fn solve_edited(
    scenario: Scenario,
    term: &Termination,
    edit: impl FnOnce(&mut PlanFile),
) -> Result<Solved, SolveError> {
    let planner = planner_by_name(&scenario.planner).map_err(SolveError::Planner)?;
    let outcome = planner.solve_with(&scenario.problem(), term);
    let mut plan = PlanFile::from_outcome(&scenario, planner.name(), &outcome);
    edit(&mut plan);
    check_plan(&plan).map_err(|violation| SolveError::Rejected {
        planner: planner.name().to_string(),
        violation,
    })?;
    Ok(Solved {
        scenario,
        outcome,
        plan,
    })
}

/// Answers `scenario` from a plan library built for its world, robot and profile (the
/// stored optimum between stations, otherwise a plan through a station with its bound),
/// under the scenario's budget, and re-checks the plan. The plan file records no
/// wall-clock figure.
pub fn solve_from_library(scenario: Scenario, library: &Library) -> Result<Solved, SolveError> {
    library.matches(&scenario).map_err(SolveError::Library)?;
    let answer = library
        .answer(
            &scenario.problem(),
            scenario.planner.budget,
            &TableCache::new(),
        )
        .map_err(SolveError::Library)?;
    let outcome = match answer {
        Some(a) => a.outcome,
        None => Outcome::failed(Status::Infeasible { max_depth: None }, Stats::default()),
    };
    let mut plan = PlanFile::from_outcome(&scenario, "library", &outcome);
    plan.stats.seconds = 0.0;
    check_plan(&plan).map_err(|violation| SolveError::LibraryRejected { violation })?;
    Ok(Solved {
        scenario,
        outcome,
        plan,
    })
}

impl Solved {
    /// Records each step's `start` and `duration` in the plan file: its trajectory under
    /// the robot's own motion model (`reach plan --timed`).
    pub fn record_timing(&mut self) -> Result<(), PlanTimingError> {
        let traj = self.plan.trajectory()?;
        self.plan.set_timing(&traj);
        Ok(())
    }

    /// Records the probability that every grasp holds, for a plan that reaches the goal
    /// under a load or declared grasp strengths (other plans keep their bytes).
    pub fn record_success(&mut self) -> Result<(), PlanTimingError> {
        let p = &self.plan;
        let loaded = p.world.grasp.is_some()
            || p.robot
                .motion_limits()
                .is_ok_and(|l| l.mass != 0.0 || l.body_load() != [0.0, 0.0]);
        if loaded && p.reached_goal {
            self.plan.record_success()?;
        }
        Ok(())
    }

    /// The fewest actions any plan needs, as far as the solve proved it
    /// ([`proved_lower_bound`]).
    pub fn lower_bound(&self) -> Option<u32> {
        proved_lower_bound(&self.plan, Some(&self.outcome))
    }

    /// The one-line summary `reach plan` prints: scenario, planner, the status code (the
    /// plan file's `status`, the bench CSV's `status` column), the status in words, figures.
    pub fn summary(&self) -> String {
        let s = &self.outcome.stats;
        let route = self
            .outcome
            .body_route
            .and_then(|r| r.fallback_note(self.scenario.planner.inflate))
            .map(|n| format!("; {n}"))
            .unwrap_or_default();
        // With the objective time, the execution time the planner minimised and the bound
        // on it the planner proved.
        let time = self
            .plan
            .cost_s
            .map(|t| match self.plan.lower_bound_s.filter(|&b| b > 0.0) {
                Some(b) if b >= t => format!(", execution time {t:.6} s, optimal"),
                Some(b) => format!(
                    ", execution time {t:.6} s, fastest >= {b:.6} s (gap {:.1}%)",
                    100.0 * (t - b) / b
                ),
                None => format!(", execution time {t:.6} s"),
            })
            .unwrap_or_default();
        let success = self
            .plan
            .success
            .map(|s| format!(", success {}", crate::motion::probability_text(s)))
            .unwrap_or_default();
        format!(
            "{}: {} {}: {}: {}{time}{success}, {} subgoals, {} expanded, {:.3} ms{route}",
            self.scenario.name,
            self.plan.planner,
            self.outcome.status.code(),
            self.outcome.message(),
            actions_and_bound(
                s.actions,
                self.outcome.lower_bound,
                self.outcome.status.reaches_goal()
            ),
            s.subgoals,
            s.expanded,
            s.seconds * 1e3
        )
    }
}

/// `48 actions`, with a proved lower bound `48 actions, optimum >= 45 (gap 6.7%)`, or
/// `45 actions, optimal` when the bound meets the plan (the gap is the plan's excess over
/// the bound, relative to the bound).
pub fn actions_and_bound(actions: usize, lower_bound: Option<u32>, reached: bool) -> String {
    match lower_bound.filter(|_| reached) {
        Some(lb) if lb as usize >= actions => format!("{actions} actions, optimal"),
        Some(lb) if lb > 0 => {
            let gap = 100.0 * (actions as f64 - f64::from(lb)) / f64::from(lb);
            format!("{actions} actions, optimum >= {lb} (gap {gap:.1}%)")
        }
        _ => format!("{actions} actions"),
    }
}

/// The fewest actions any plan needs, as far as the planner proved it.
///
/// A bound the planner proved and the plan file carries (`lower_bound`) comes first. Else,
/// from an outcome: an optimal plan's own length; `bounded` and a kept seed, the plan's
/// length over the stated factor, rounded up; a search that ran out, its bound. A plan file
/// alone records only its status: its length when `optimal`, else nothing.
pub fn proved_lower_bound(file: &PlanFile, outcome: Option<&Outcome>) -> Option<u32> {
    if let Some(b) = file
        .lower_bound
        .or_else(|| outcome.and_then(|o| o.lower_bound))
    {
        return Some(b);
    }
    let actions = file.steps.len();
    let over = |factor: f64| -> Option<u32> {
        // Fewest = actions / factor at the least; an integer, so rounded up (less a hair,
        // so that 12 / 1.5 stays 8).
        let b = (actions as f64 / factor - 1e-9).ceil();
        (factor >= 1.0 && b.is_finite()).then_some(b.max(0.0) as u32)
    };
    match outcome.map(|o| &o.status) {
        None => (file.status == "optimal")
            .then(|| u32::try_from(actions).ok())
            .flatten(),
        Some(Status::Solved {
            quality: Quality::Optimal,
        }) => u32::try_from(actions).ok(),
        Some(Status::Solved {
            quality: Quality::Bounded { factor },
        }) => over(*factor),
        Some(Status::SeedKept {
            factor: Some(f), ..
        }) => over(*f),
        Some(Status::BudgetExhausted { lower_bound, .. }) => *lower_bound,
        Some(_) => None,
    }
}

//! Planners: one interface, one outcome type, one statistics type.

mod action_elimination;
mod astar;
mod auto;
mod best_first;
mod bfs;
mod bfs_tree;
mod follow_guide;
mod gait;
mod greedy;
mod greedy_recover;
mod hybrid;
mod iddfs;
mod min_success;
mod outcome;
mod registry;
mod search_setup;
mod wastar;
mod window_improve;

pub use crate::exact::{HeuristicKind, TableCache};
pub use crate::guide::{GivenGuide, SubgoalStance, TAILOR_STEPS};
pub use crate::search::{Budget, Clock, Limit, Reservation, Stats, Termination};
pub use astar::AStar;
pub use auto::{Auto, AutoEvent, AUTO_DEFAULT_SECONDS};
pub use bfs::Bfs;
pub use bfs_tree::BfsTree;
pub use gait::HindDistance;
pub use greedy::Greedy;
pub use greedy_recover::{
    GreedyRecover, DEFAULT_RECOVERY_EXPANSIONS, RECOVERY_ESCALATION, RECOVERY_MEMORY_MB,
};
pub use hybrid::Hybrid;
pub use iddfs::Iddfs;
pub use min_success::MinSuccess;
pub use outcome::{plan_micros, Outcome, Quality, Status, Step};
pub use registry::{
    planner_by_name, planner_with_tables, PlannerSettings, UnknownPlanner, PLANNER_NAMES,
    RISK_PLANNERS, TIME_PLANNERS,
};
pub use search_setup::{DEFAULT_MAX_MEMORY_MB, DEFAULT_MAX_SECONDS};
pub use wastar::WAStar;
pub use window_improve::WindowSettings;

pub use crate::problem::{IllegalEnd, Objective, ObjectiveName, Problem};

/// A task planner. Planners never panic on bad luck: every way a search can end is a
/// [`Status`] in the returned [`Outcome`].
pub trait Planner {
    /// The name used in scenario files and on the command line.
    fn name(&self) -> &'static str;
    /// Plans from the problem's start to its goal within the budget.
    fn solve(&self, problem: &Problem, budget: &Budget) -> Outcome {
        self.solve_with(problem, &Termination::start(*budget))
    }
    /// Plans within a running [`Termination`]: its budget, clock, cancel flag (a caller
    /// stops the solve by raising it) and memory ledger. `stats.seconds` counts from its
    /// start.
    fn solve_with(&self, problem: &Problem, term: &Termination) -> Outcome;
}

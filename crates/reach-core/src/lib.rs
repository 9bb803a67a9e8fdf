//! `reach-core`: the ReachBot grid model, its task constraints, the planners, plan files
//! and an independent plan checker. No image code lives here (see `reach-render`).
//!
//! The model follows Mitchell (2020), "Task and Motion Planning for Extendable-Reach
//! Robots": a configuration ([`Config`]) is four foot cells and a body cell on a 2D grid
//! ([`World`], [`Robot`]); an action moves one of the five parts ([`Limb`]); a constraint
//! profile ([`Profile`]) says which configurations and motions are legal, and a broken rule
//! says why ([`Violation`]). All geometry is exact integer arithmetic on doubled
//! coordinates. See `docs/model.md` for worked examples and `docs/architecture.md` for the
//! modules.
//!
//! # Planning
//! A [`Problem`] (world and robot, profile, start, goal) is solved by a [`Planner`]: one of
//! the built-in ones by name ([`planner_by_name`], [`PLANNER_NAMES`], configured by
//! [`PlannerSettings`]) or a type of [`planner`] directly. A solve never panics on bad luck:
//! it returns an [`Outcome`] whose [`Status`] tells a plan ([`Quality`] says how good) from
//! a proof that none exists, a search that ran out of its [`Budget`], and a problem the
//! planner cannot take. A [`Scenario`] file holds a problem with its planner settings.
//!
//! # Stopping a solve from outside
//! [`Planner::solve_with`] runs under a [`Termination`] the caller owns: its budget, an
//! optional clock, a cancel flag ([`Termination::with_cancel`]) that another thread or a
//! signal handler raises to stop the solve at its next check (the outcome then says
//! [`Limit::Cancelled`]), and the solve's memory ledger. Planners that build pattern tables
//! take them from a [`TableCache`] the caller can share between solves and drop
//! ([`planner_with_tables`]).
//!
//! ```
//! use reach_core::{planner_by_name, Budget, Limit, Scenario, Status, Termination};
//! use std::sync::atomic::{AtomicBool, Ordering};
//! use std::sync::Arc;
//!
//! let text = r#"Scenario(name: "small", world: (width: 10, height: 10),
//!     robot: (max_reach: 5.0), start: (body: (1, 1)), goal: (body: (8, 8)),
//!     planner: (name: "astar"))"#;
//! let scenario = Scenario::from_ron(text, "small.ron").unwrap();
//! let planner = planner_by_name(&scenario.planner).unwrap();
//! let cancel = Arc::new(AtomicBool::new(false));
//! let term = Termination::start(Budget::default()).with_cancel(Arc::clone(&cancel));
//! cancel.store(true, Ordering::Relaxed); // as a Ctrl-C handler would
//! let outcome = planner.solve_with(&scenario.problem(), &term);
//! assert!(matches!(
//!     outcome.status,
//!     Status::BudgetExhausted { limit: Limit::Cancelled, .. }
//! ));
//! ```
//!
//! # Plans
//! A [`PlanFile`] (the `reachbot-plan/1` format, JSON or RON) holds a plan with everything
//! needed to check or draw it: [`PlanFile::new`] makes one from a problem and an outcome,
//! [`PlanFile::from_outcome`] from a scenario's. [`check_plan`] replays it against its world
//! and rules, independently of the planners.
//!
//! ```
//! use reach_core::{check_plan, planner_by_name, Budget, PlanFile, Scenario};
//!
//! let text = r#"Scenario(name: "small", world: (width: 10, height: 10),
//!     robot: (max_reach: 5.0), start: (body: (1, 1)), goal: (body: (8, 8)))"#;
//! let scenario = Scenario::from_ron(text, "small.ron").unwrap();
//! let problem = scenario.problem();
//! let planner = planner_by_name(&scenario.planner).unwrap();
//! let outcome = planner.solve(&problem, &Budget::default());
//! let plan = PlanFile::new("small", &problem, planner.name(), &outcome);
//! assert!(check_plan(&plan).unwrap().reached_goal);
//! ```
#![deny(missing_docs)]

pub mod exact;
pub mod front;
pub mod guide;
pub mod library;
pub mod model;
pub mod motion;
pub mod plan;
pub mod planner;
mod problem;
pub mod rng;
pub mod rules;
pub mod scenario;
pub mod search;
pub mod simulate;

pub use front::input::{
    is_plan_ron, read_input, read_text, read_trajectory, Input, InputError, TrajectoryInput,
};
pub use front::solve::{
    actions_and_bound, proved_lower_bound, solve, solve_edited, solve_from_library, SolveError,
    Solved,
};
pub use front::timing::{encode_trajectory, time_plan, trajectory_mismatch, TrajectoryFormat};
pub use guide::{body_path, stance_around, SubgoalKind, SubgoalStance};
pub use library::{Answer, Entry, Library, LibraryError, Work, LIBRARY_FORMAT};
pub use model::{
    Cell, Config, Env, GraspModel, GraspSite, GraspStrength, Limb, Rect, Robot, Stance, Station,
    World, CORNER_OFFSETS,
};
pub use motion::angle::sin_cos;
pub use motion::normal::ln;
pub use motion::{
    check_rate, probability_text, verify_trajectory, ActionMotion, BoomSample, Limits, NotOneMove,
    Phase, RobotState, Sample, Trajectory, TrajectoryFile, TrajectoryFileError,
};
pub use plan::{
    check_plan, CheckReport, PlanEncoding, PlanFile, PlanFileError, PlanTimingError, PlanViolation,
    PLAN_FORMAT,
};
pub use planner::{
    planner_by_name, planner_with_tables, Auto, AutoEvent, Budget, Limit, Outcome, Planner,
    PlannerSettings, Quality, Stats, Status, Step, TableCache, Termination, UnknownPlanner,
    PLANNER_NAMES,
};
pub use problem::{IllegalEnd, Objective, ObjectiveName, Problem, UnknownObjective};
pub use rng::SplitMix64;
pub use rules::{
    Constraint, MotionCause, MotionConstraint, OnAnchors, Profile, ProfileName, UnknownProfile,
    Violation, ViolationKind,
};
pub use scenario::files::{read_capped, write_atomic};
pub use scenario::limits::{
    MAX_FILE_BYTES, MAX_FRAMES, MAX_GRID_SIDE, MAX_IMAGE_SIDE, MAX_OBSTACLES,
};
pub use scenario::output_set::{final_names, write_file, write_one, OutputError, OutputSet};
pub use scenario::{
    validate_robot, OverrideError, PlannerOverrides, RenderSettings, Scenario, ScenarioError,
};
pub use simulate::{
    trials_csv, Event as SimulationEvent, Replan, Settings as SimulationSettings, Simulator,
    Strength, Summary as SimulationSummary, Trial,
};

//! The front door: what every user of reach-core (the `reach` binary, the Python module)
//! does with a file or a scenario, written once, so that the two can never differ.
//!
//! - reading any input within the caps, once ([`input`]): a scenario, a plan (told from a
//!   scenario by parsing), a trajectory;
//! - solving a scenario under a [`Termination`](crate::Termination) and re-checking the plan
//!   with the independent checker, or answering it from a plan library, and building the
//!   plan file ([`solve`]);
//! - timing a plan under its robot's own motion model and deciding whether a trajectory
//!   belongs to a plan ([`timing`]).
//!
//! Overrides of a scenario's planner settings are [`PlannerOverrides`](crate::scenario::PlannerOverrides).

pub mod input;
pub mod solve;
pub mod timing;

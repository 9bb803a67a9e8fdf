//! `reach-core`: the ReachBot grid model, its task constraints, the planners, plan files
//! and an independent plan checker. No image code lives here (see `reach-render`).
//!
//! The model follows Mitchell (2020), "Task and Motion Planning for Extendable-Reach
//! Robots": a configuration is four foot cells and a body cell on a 2D grid; an action moves
//! one of the five parts; a constraint profile says which configurations (and motions) are
//! legal. All geometry is exact integer arithmetic on doubled coordinates
//! ([`model::geometry`]). See `docs/model.md` for worked examples.
#![deny(missing_docs)]

pub mod exact;
pub mod guide;
pub mod model;
pub mod motion;
pub mod plan;
pub mod planner;
mod problem;
pub mod rules;
pub mod scenario;
pub mod search;

pub use model::{
    Cell, Config, Env, Limb, Rect, Robot, Stance, World, CORNER_OFFSETS, STANCE_OFFSETS,
};
pub use rules::{
    Constraint, MotionCause, MotionConstraint, Profile, ProfileName, Violation, ViolationKind,
};
pub use scenario::RenderSettings;

//! The model: grid cells, the robot's five parts, configurations, the world and robot with
//! their derived tables, the exact planar geometry every rule is decided in, and the statics
//! of the body (when leg tensions can hold it), and the robot's physical model (boom,
//! swivel and body limits: the data the motion layer times plans with).
//!
//! Nothing here knows a rule, a planner or a file format beyond the serde of its own types.

mod cell;
mod config;
mod env;
pub(crate) mod geometry;
mod limb;
pub(crate) mod physical;
pub(crate) mod statics;
mod world;

pub use cell::Cell;
pub(crate) use config::four_cells;
pub use config::{Config, Stance, CORNER_OFFSETS, STANCE_OFFSETS};
pub use env::Env;
pub use limb::Limb;
pub use physical::GraspStrength;
pub(crate) use world::RobotFieldsLenient;
pub use world::{check_grasp, GraspModel, GraspSite, GraspTable, Rect, Robot, Station, World};

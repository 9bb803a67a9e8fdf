//! Grasp strengths: the pull-out strength distribution of an anchor, from the world's
//! `grasp` model (docs/motion.md) or its default.

use crate::model::GraspTable;
use crate::motion::{GraspStrength, Limits};
use crate::World;

/// A grasp's pull-out strength distribution: normal, mean and standard deviation in N.
pub type Strength = GraspStrength;

/// The strength distributions of a world's grasps: its `grasp` model, else mean
/// `tension_max` and sd `tension_max / 5` (the Stanford group's default when no perception
/// is available). The one place the simulator reads them.
pub fn grasp_strengths(world: &World, lim: &Limits) -> GraspTable {
    GraspTable::new(world.grasp.as_ref(), lim.tension_max)
}

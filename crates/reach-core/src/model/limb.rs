//! The five movable parts of the robot.

use serde::{Deserialize, Serialize};
use std::fmt;

/// One of the five parts an action can move: a foot or the body.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Limb {
    /// Foot 1, attached at the body's top-left corner.
    Foot1,
    /// Foot 2, attached at the body's top-right corner.
    Foot2,
    /// Foot 3, attached at the body's bottom-left corner.
    Foot3,
    /// Foot 4, attached at the body's bottom-right corner.
    Foot4,
    /// The body.
    Body,
}

impl Limb {
    /// All five parts, feet first, in file order.
    pub const ALL: [Limb; 5] = [
        Limb::Foot1,
        Limb::Foot2,
        Limb::Foot3,
        Limb::Foot4,
        Limb::Body,
    ];
    /// The four feet in index order.
    pub const FEET: [Limb; 4] = [Limb::Foot1, Limb::Foot2, Limb::Foot3, Limb::Foot4];

    /// The foot with index `i` (0..4).
    ///
    /// # Panics
    /// When `i >= 4`.
    pub fn foot(i: usize) -> Limb {
        Limb::FEET[i]
    }

    /// The foot index 0..4, or `None` for the body.
    pub fn foot_index(self) -> Option<usize> {
        match self {
            Limb::Foot1 => Some(0),
            Limb::Foot2 => Some(1),
            Limb::Foot3 => Some(2),
            Limb::Foot4 => Some(3),
            Limb::Body => None,
        }
    }

    /// The name used in files and messages (`foot1` .. `foot4`, `body`).
    pub fn name(self) -> &'static str {
        match self {
            Limb::Foot1 => "foot1",
            Limb::Foot2 => "foot2",
            Limb::Foot3 => "foot3",
            Limb::Foot4 => "foot4",
            Limb::Body => "body",
        }
    }
}

impl fmt::Display for Limb {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

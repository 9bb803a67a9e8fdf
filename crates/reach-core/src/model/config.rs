//! Robot configurations: four foot cells and a body cell.

use super::{Cell, Limb};
use serde::{Deserialize, Serialize};
use std::fmt;

/// Offsets, added to the body cell, of the body corner where each leg is attached
/// (foot1 top-left, foot2 top-right, foot3 bottom-left, foot4 bottom-right; y grows upwards).
pub const CORNER_OFFSETS: [(i32, i32); 4] = [(0, 1), (1, 1), (0, 0), (1, 0)];

/// Offsets, added to the body cell, of the feet in the default stance.
pub const STANCE_OFFSETS: [(i32, i32); 4] = [(-1, 1), (1, 1), (-1, -1), (1, -1)];

/// A configuration of the robot: where each foot and the body stand.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Config {
    /// Foot cells, foot1 to foot4.
    #[serde(with = "four_cells")]
    pub feet: [Cell; 4],
    /// Body cell.
    pub body: Cell,
}

impl Config {
    /// A configuration from its five cells.
    pub const fn new(feet: [Cell; 4], body: Cell) -> Self {
        Self { feet, body }
    }

    /// The default stance around body cell `body`: feet on the four diagonal neighbours,
    /// `b+(-1,+1)`, `b+(+1,+1)`, `b+(-1,-1)`, `b+(+1,-1)`.
    pub fn default_stance(body: Cell) -> Self {
        let f = |i: usize| body.offset(STANCE_OFFSETS[i].0, STANCE_OFFSETS[i].1);
        Self::new([f(0), f(1), f(2), f(3)], body)
    }

    /// The cell of one part.
    pub fn get(&self, limb: Limb) -> Cell {
        match limb.foot_index() {
            Some(i) => self.feet[i],
            None => self.body,
        }
    }

    /// This configuration with `limb` moved to `to`.
    #[must_use]
    pub fn with(&self, limb: Limb, to: Cell) -> Self {
        let mut c = *self;
        match limb.foot_index() {
            Some(i) => c.feet[i] = to,
            None => c.body = to,
        }
        c
    }

    /// The five cells in file order (feet 1..4, then the body).
    pub fn cells(&self) -> [Cell; 5] {
        [
            self.feet[0],
            self.feet[1],
            self.feet[2],
            self.feet[3],
            self.body,
        ]
    }

    /// The parts whose cells differ between `self` and `other`.
    pub fn diff(&self, other: &Config) -> Vec<Limb> {
        Limb::ALL
            .into_iter()
            .filter(|&l| self.get(l) != other.get(l))
            .collect()
    }
}

impl fmt::Display for Config {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "feet {} {} {} {}, body {}",
            self.feet[0], self.feet[1], self.feet[2], self.feet[3], self.body
        )
    }
}

/// A configuration as files write it (a scenario's start and goal, a given subgoal): a body
/// cell and, optionally, the four foot cells.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Stance {
    /// The body cell.
    pub body: Cell,
    /// Foot cells foot1..foot4; `None` means the default stance around the body.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        with = "four_cells::option"
    )]
    pub feet: Option<[Cell; 4]>,
}

impl Stance {
    /// The configuration this stance stands for.
    pub fn config(&self) -> Config {
        match self.feet {
            Some(feet) => Config::new(feet, self.body),
            None => Config::default_stance(self.body),
        }
    }
}

/// Serde for four foot cells as a list (`[(x, y), ...]` in RON, `[[x, y], ...]` in JSON)
/// rather than the tuple serde uses for fixed-size arrays.
pub(crate) mod four_cells {
    use crate::model::Cell;
    use serde::de::Error;
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    pub fn serialize<S: Serializer>(feet: &[Cell; 4], s: S) -> Result<S::Ok, S::Error> {
        feet.as_slice().serialize(s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<[Cell; 4], D::Error> {
        let v = Vec::<Cell>::deserialize(d)?;
        <[Cell; 4]>::try_from(v.as_slice())
            .map_err(|_| D::Error::custom(format!("expected 4 foot cells, found {}", v.len())))
    }

    /// The same for an optional list.
    pub mod option {
        use super::*;

        pub fn serialize<S: Serializer>(feet: &Option<[Cell; 4]>, s: S) -> Result<S::Ok, S::Error> {
            feet.as_ref().map(|f| f.as_slice()).serialize(s)
        }

        pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Option<[Cell; 4]>, D::Error> {
            match Option::<Vec<Cell>>::deserialize(d)? {
                None => Ok(None),
                Some(v) => <[Cell; 4]>::try_from(v.as_slice()).map(Some).map_err(|_| {
                    D::Error::custom(format!("expected 4 foot cells, found {}", v.len()))
                }),
            }
        }
    }
}

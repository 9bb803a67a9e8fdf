//! ROS `map_server` occupancy grids as plain data: the map's YAML (`image`, `resolution`,
//! `origin`, `negate`, `occupied_thresh`, `free_thresh`, `mode`), its PGM (P2/P5) or PNG
//! image, and the occupancy value of every pixel exactly as `map_server` computes it.
//!
//! This crate reads bytes, not files: the caller reads them (within its own caps) and
//! resolves the image's path against the YAML's folder. It knows nothing of `reach`'s
//! worlds; reach-core turns an [`Occupancy`] into obstacles (`docs/maps.md`).
//!
//! ```
//! let meta = reach_map::MapYaml::parse(
//!     "image: lab.pgm\nresolution: 0.05\norigin: [-1.0, -2.0, 0.0]\n\
//!      negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n",
//! )
//! .unwrap();
//! let image = reach_map::Image::decode(b"P2 2 1 255 0 255", &reach_map::Caps::default()).unwrap();
//! let occ = reach_map::Occupancy::of(&image, &meta);
//! // Row 0 of the grid is the image's bottom row; black is occupied, white free.
//! assert_eq!(occ.values, vec![100, 0]);
//! ```

#![deny(missing_docs)]

mod image;
mod occupancy;
mod yaml;

pub use image::{Caps, Image};
pub use occupancy::{Occupancy, FREE, OCCUPIED, UNKNOWN};
pub use yaml::{MapYaml, Mode};

use thiserror::Error;

/// Why a map's YAML or image was refused: one sentence, without the file's name (the
/// caller knows it).
#[derive(Clone, Debug, PartialEq, Eq, Error)]
#[non_exhaustive]
pub enum MapError {
    /// The YAML is not the flat `key: value` form map_server reads, or a value is wrong
    /// (the message names the line where there is one).
    #[error("{0}")]
    Yaml(String),
    /// The image is not a PGM or PNG this crate decodes, or its data is wrong.
    #[error("{0}")]
    Image(String),
}

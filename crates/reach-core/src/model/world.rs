//! The grid world as files write it: its size, rectangular obstacles and (optionally) sparse
//! anchor cells; the robot's parameters.

use super::geometry::{centre, P2};
use super::physical::{GraspStrength, Limits, MotionModel, MotionModelError};
use super::Cell;
use serde::{Deserialize, Serialize};

/// An axis-aligned obstacle rectangle with integer corners in continuous coordinates.
///
/// A cell is blocked by it when the cell's centre lies in the closed rectangle
/// `[min.x, max.x] x [min.y, max.y]`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Rect {
    /// Lower-left corner.
    pub min: Cell,
    /// Upper-right corner.
    pub max: Cell,
}

impl Rect {
    /// The rectangle between two corners.
    pub const fn new(min: Cell, max: Cell) -> Self {
        Self { min, max }
    }

    /// Doubled lower-left corner.
    pub fn lo2(&self) -> P2 {
        P2::new(2 * i64::from(self.min.x), 2 * i64::from(self.min.y))
    }

    /// Doubled upper-right corner.
    pub fn hi2(&self) -> P2 {
        P2::new(2 * i64::from(self.max.x), 2 * i64::from(self.max.y))
    }

    /// Whether the cell's centre lies in the closed rectangle.
    pub fn blocks(&self, c: Cell) -> bool {
        let p = centre(c);
        let (lo, hi) = (self.lo2(), self.hi2());
        p.x >= lo.x && p.x <= hi.x && p.y >= lo.y && p.y <= hi.y
    }
}

/// One cell's own pull-out strength, overriding the world's distribution.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GraspSite {
    /// The graspable cell.
    pub cell: Cell,
    /// Mean pull-out strength (N).
    pub mean: f64,
    /// Standard deviation (N; above 0).
    pub sd: f64,
}

/// The pull-out strength of the graspable cells, as files write it:
/// `grasp: (mean: 30.0, sd: 6.0, cells: [(cell: (3, 4), mean: 12.0, sd: 1.5)])`. Every
/// field is optional: `mean` defaults to the robot's `tension_max`, `sd` to
/// `tension_max / 5`, and `cells` (each listed once) override both for single cells.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GraspModel {
    /// Mean pull-out strength of every graspable cell (N).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mean: Option<f64>,
    /// Its standard deviation (N).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sd: Option<f64>,
    /// Per-cell overrides.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub cells: Vec<GraspSite>,
}

/// A [`GraspModel`] resolved for one robot: the strength of any cell, by binary search.
#[derive(Clone, Debug, PartialEq)]
pub struct GraspTable {
    default: GraspStrength,
    /// Overrides sorted by cell.
    cells: Vec<(Cell, GraspStrength)>,
    /// Whether the world declared a model (not only the default assumption).
    declared: bool,
}

impl GraspTable {
    /// Every cell at `tension_max`'s default ([`GraspStrength::default_for`]).
    pub fn defaults(tension_max: f64) -> Self {
        Self {
            default: GraspStrength::default_for(tension_max),
            cells: Vec::new(),
            declared: false,
        }
    }

    /// The model `m` (or the defaults, when `None`) for booms of `tension_max`.
    pub fn new(m: Option<&GraspModel>, tension_max: f64) -> Self {
        let Some(m) = m else {
            return Self::defaults(tension_max);
        };
        let d = GraspStrength::default_for(tension_max);
        let mut cells: Vec<(Cell, GraspStrength)> = m
            .cells
            .iter()
            .map(|s| {
                (
                    s.cell,
                    GraspStrength {
                        mean: s.mean,
                        sd: s.sd,
                    },
                )
            })
            .collect();
        cells.sort_by_key(|c| c.0);
        Self {
            default: GraspStrength {
                mean: m.mean.unwrap_or(d.mean),
                sd: m.sd.unwrap_or(d.sd),
            },
            cells,
            declared: true,
        }
    }

    /// The strength of the grasp at `c`.
    pub fn at(&self, c: Cell) -> GraspStrength {
        match self.cells.binary_search_by_key(&c, |e| e.0) {
            Ok(i) => self.cells[i].1,
            Err(_) => self.default,
        }
    }

    /// Whether the world declared grasp strengths (rather than taking the default).
    pub fn declared(&self) -> bool {
        self.declared
    }

    /// The same model with `pairs[i].0`'s strength that of `pairs[i].1` (the default
    /// elsewhere): the strengths of cells moved to another frame.
    pub fn moved(&self, pairs: [(Cell, Cell); 4]) -> Self {
        if self.cells.is_empty() {
            return self.clone();
        }
        let mut cells: Vec<(Cell, GraspStrength)> = pairs
            .iter()
            .map(|&(to, from)| (to, self.at(from)))
            .collect();
        cells.sort_by_key(|c| c.0);
        cells.dedup_by_key(|c| c.0);
        Self {
            default: self.default,
            cells,
            declared: self.declared,
        }
    }

    /// Whether some cells have strengths of their own.
    pub fn has_overrides(&self) -> bool {
        !self.cells.is_empty()
    }

    /// Every strength a cell can have: the default, then each cell's own.
    pub fn strengths(&self) -> impl Iterator<Item = GraspStrength> + '_ {
        std::iter::once(self.default).chain(self.cells.iter().map(|c| c.1))
    }
}

/// Checks a grasp model: finite means from 0, standard deviations above 0, each cell
/// overridden at most once; one sentence naming the first bad field.
pub fn check_grasp(m: &GraspModel, max: f64) -> Result<(), String> {
    let bad_mean = |v: f64| !(v.is_finite() && (0.0..=max).contains(&v));
    let bad_sd = |v: f64| !(v.is_finite() && v > 0.0 && v <= max);
    if let Some(v) = m.mean.filter(|&v| bad_mean(v)) {
        return Err(format!(
            "`world.grasp.mean` is {v}; it must be from 0 to {max:e} N"
        ));
    }
    if let Some(v) = m.sd.filter(|&v| bad_sd(v)) {
        return Err(format!(
            "`world.grasp.sd` is {v}; it must be above 0 and at most {max:e} N"
        ));
    }
    let mut seen: Vec<Cell> = Vec::with_capacity(m.cells.len());
    for s in &m.cells {
        if bad_mean(s.mean) {
            return Err(format!(
                "`world.grasp.cells` gives cell {} mean {}; it must be from 0 to {max:e} N",
                s.cell, s.mean
            ));
        }
        if bad_sd(s.sd) {
            return Err(format!(
                "`world.grasp.cells` gives cell {} sd {}; it must be above 0 and at most {max:e} N",
                s.cell, s.sd
            ));
        }
        seen.push(s.cell);
    }
    seen.sort();
    if let Some(w) = seen.windows(2).find(|w| w[0] == w[1]) {
        return Err(format!(
            "`world.grasp.cells` lists cell {} twice; give each cell once",
            w[0]
        ));
    }
    Ok(())
}

/// The world as written in scenario and plan files.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct World {
    /// Number of columns.
    pub width: i32,
    /// Number of rows.
    pub height: i32,
    /// Obstacle rectangles.
    #[serde(default)]
    pub obstacles: Vec<Rect>,
    /// Graspable cells; `None` means every free cell is graspable (the paper's assumption).
    #[serde(default)]
    pub anchors: Option<Vec<Cell>>,
    /// Named stations (`docs/library.md`): the places a plan library joins; left out when
    /// empty, so a world without them reads and writes as before.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub stations: Vec<Station>,
    /// Pull-out strengths of the graspable cells; `None` takes the default assumption
    /// ([`GraspStrength::default_for`]). Left out of files when `None`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub grasp: Option<GraspModel>,
}

/// A named place of a station map: a body cell and, optionally, its feet (without them the
/// default stance around the body), written `(name: "airlock", body: (x, y))`.
#[derive(Clone, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Station {
    /// Its name, unique in the world.
    pub name: String,
    /// The body cell.
    pub body: Cell,
    /// Foot cells foot1..foot4; `None` means the default stance around the body.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        with = "super::config::four_cells::option"
    )]
    pub feet: Option<[Cell; 4]>,
}

impl Station {
    /// The configuration the robot stands in at this station.
    pub fn config(&self) -> super::Config {
        super::Stance {
            body: self.body,
            feet: self.feet,
        }
        .config()
    }
}

impl World {
    /// The station whose configuration is `c`, if one.
    pub fn station_at(&self, c: &super::Config) -> Option<&Station> {
        self.stations.iter().find(|s| s.config() == *c)
    }

    /// An empty `width x height` world.
    pub fn empty(width: i32, height: i32) -> Self {
        Self {
            width,
            height,
            obstacles: Vec::new(),
            anchors: None,
            stations: Vec::new(),
            grasp: None,
        }
    }

    /// Whether the cell lies inside the grid.
    pub fn contains(&self, c: Cell) -> bool {
        c.x >= 0 && c.y >= 0 && c.x < self.width && c.y < self.height
    }
}

/// The robot's parameters: the grid model's reach and the physical model.
///
/// Files write both in one flat table, `robot: (max_reach: 5.0, extend_speed: 0.4, ...)`:
/// the physical model's fields ([`MotionModel`]) are optional, and left out when unset, so
/// a robot without them reads and writes as before.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(from = "RobotFields", into = "RobotFields")]
pub struct Robot {
    /// Maximum boom length, in cells: a foot cell may be at Euclidean distance at most this
    /// from the body cell.
    pub max_reach: f64,
    /// The physical model (boom, swivel and body limits, gripper timings, tensions, load);
    /// unset fields take the defaults of `docs/motion.md`.
    pub motion: MotionModel,
}

/// The flat table of a robot in files, strict (scenario files) or lenient (plan files,
/// which skip keys they do not know). The physical model's fields are listed once, so both
/// readers name every field, and the conversions destructure [`MotionModel`] whole, so a
/// field added there and not here does not compile.
macro_rules! robot_fields {
    (@one $name:ident [$($meta:meta),*] { $($field:ident: $ty:ty),* $(,)? }) => {
        #[derive(Serialize, Deserialize)]
        #[serde(rename = "Robot" $(, $meta)*)]
        pub(crate) struct $name {
            max_reach: f64,
            $(
                #[serde(default, skip_serializing_if = "Option::is_none")]
                $field: Option<$ty>,
            )*
        }

        impl From<$name> for Robot {
            fn from(r: $name) -> Self {
                Robot {
                    max_reach: r.max_reach,
                    motion: MotionModel { $($field: r.$field),* },
                }
            }
        }

        impl From<Robot> for $name {
            fn from(r: Robot) -> Self {
                let MotionModel { $($field),* } = r.motion;
                $name { max_reach: r.max_reach, $($field),* }
            }
        }
    };
    ($($name:ident [$($meta:meta),*]),+ ; $fields:tt) => {
        $(robot_fields!(@one $name [$($meta),*] $fields);)+
    };
}

robot_fields!(
    RobotFields [deny_unknown_fields], RobotFieldsLenient [];
    {
        boom_min: f64,
        boom_max: f64,
        extend_speed: f64,
        extend_accel: f64,
        swivel_rate: f64,
        swivel_accel: f64,
        body_speed: f64,
        body_accel: f64,
        grasp_s: f64,
        release_s: f64,
        tension_min: f64,
        tension_min_stepping: f64,
        tension_max: f64,
        load: [f64; 2],
        mass: f64,
        gravity: [f64; 2],
    }
);

impl Robot {
    /// A robot of reach `max_reach` with the default physical model.
    pub fn new(max_reach: f64) -> Self {
        Self {
            max_reach,
            motion: MotionModel::default(),
        }
    }

    /// The physical limits of this robot: its [`MotionModel`] with the defaults filled in,
    /// validated against its reach (scenario and plan files are validated as they are read,
    /// so theirs always resolve).
    pub fn motion_limits(&self) -> Result<Limits, MotionModelError> {
        self.motion.limits(self)
    }

    /// The largest integer squared distance within reach: `dx^2 + dy^2 <= max_reach^2` holds
    /// for integers exactly when `dx^2 + dy^2 <= floor(max_reach^2)`.
    pub fn reach_sq(&self) -> i64 {
        // Saturating float-to-int cast; max_reach is validated to be small and positive.
        (self.max_reach * self.max_reach).floor() as i64
    }

    /// The largest whole number of cells a foot can be from the body along one axis.
    pub fn reach_cells(&self) -> i32 {
        self.max_reach.floor() as i32
    }
}

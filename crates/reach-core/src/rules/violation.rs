//! Why a configuration or motion is illegal.

use super::HoldLimit;
use crate::{Cell, Limb};
use std::fmt;

/// Which rule was broken and how, without allocating (planners build millions of these).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum ViolationKind {
    /// A part lies outside the grid.
    OutsideGrid {
        /// The part.
        limb: Limb,
        /// Its cell.
        cell: Cell,
    },
    /// A part stands on a blocked cell.
    Blocked {
        /// The part.
        limb: Limb,
        /// Its cell.
        cell: Cell,
        /// Index of the obstacle in the world's list.
        obstacle: usize,
    },
    /// Two parts share a cell.
    SharedCell {
        /// First part.
        a: Limb,
        /// Second part.
        b: Limb,
        /// The shared cell.
        cell: Cell,
    },
    /// A foot is beyond boom reach of the body.
    OutOfReach {
        /// The foot.
        foot: Limb,
        /// Squared distance foot cell to body cell.
        dist_sq: i64,
    },
    /// Two legs intersect.
    LegsCross {
        /// First leg.
        a: Limb,
        /// Second leg.
        b: Limb,
    },
    /// A leg meets a centre line of the body cell.
    LegThroughBody {
        /// The leg.
        foot: Limb,
    },
    /// The body is not strictly inside the feet's bounding box along an axis.
    OutsideFeetBox {
        /// `'x'` or `'y'`.
        axis: char,
        /// Body coordinate on that axis.
        body: i32,
        /// Smallest foot coordinate on that axis.
        lo: i32,
        /// Largest foot coordinate on that axis.
        hi: i32,
    },
    /// A leg passes through the interior of an obstacle.
    LegThroughObstacle {
        /// The leg.
        foot: Limb,
        /// Index of the obstacle.
        obstacle: usize,
    },
    /// The legs admit no equilibrium with positive tensions.
    NoTensionEquilibrium,
    /// While `lifted` is in the air, the other three legs cannot hold the body.
    NoSupport {
        /// The foot in the air.
        lifted: Limb,
    },
    /// A foot stands on a cell that is not an anchor point.
    NotAnAnchor {
        /// The foot.
        foot: Limb,
        /// Its cell.
        cell: Cell,
    },
    /// Under a load, the gripping legs cannot hold it with tensions within their limits.
    LoadNotHeld {
        /// The foot in the air (`None`: all four grip).
        lifted: Option<Limb>,
        /// The limit that leaves no tensions.
        limit: HoldLimit,
        /// The load's magnitude (centinewtons).
        load_cn: u32,
    },
    /// A motion between two legal configurations passes through an illegal one.
    MotionBlocked {
        /// The part that moves.
        limb: Limb,
        /// Fraction of the move (0..1) at which the first illegal stretch begins (it may
        /// begin just after this point), in 1/1000, rounded down.
        at_permille: u32,
        /// What is wrong there.
        cause: MotionCause,
    },
}

/// What is wrong with an intermediate configuration of a motion.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum MotionCause {
    /// Two legs intersect.
    LegsCross {
        /// First leg.
        a: Limb,
        /// Second leg.
        b: Limb,
    },
    /// A leg enters the open body square.
    LegThroughBody {
        /// The leg.
        foot: Limb,
    },
    /// The body square overlaps the interior of an obstacle.
    BodyThroughObstacle {
        /// Index of the obstacle.
        obstacle: usize,
    },
    /// A leg passes through the interior of an obstacle.
    LegThroughObstacle {
        /// The leg.
        foot: Limb,
        /// Index of the obstacle.
        obstacle: usize,
    },
    /// The legs admit no equilibrium with positive tensions.
    NoTensionEquilibrium,
    /// A leg gets shorter than the robot's fully retracted boom (`boom_min`): the shoulder
    /// passes too close to the foot.
    BoomTooShort {
        /// The leg.
        foot: Limb,
    },
    /// Under a load, the four legs cannot hold it plus the body's inertia (mass x
    /// acceleration, up to `body_accel` either way along the move) within their limits.
    LoadNotHeld {
        /// The limit that leaves no tensions.
        limit: HoldLimit,
    },
}

impl fmt::Display for MotionCause {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            MotionCause::LegsCross { a, b } => write!(f, "the legs of {a} and {b} intersect"),
            MotionCause::LegThroughBody { foot } => {
                write!(f, "the leg of {foot} crosses the body square")
            }
            MotionCause::BodyThroughObstacle { obstacle } => {
                write!(f, "the body passes through obstacle #{obstacle}")
            }
            MotionCause::LegThroughObstacle { foot, obstacle } => {
                write!(f, "the leg of {foot} passes through obstacle #{obstacle}")
            }
            MotionCause::NoTensionEquilibrium => {
                write!(f, "no positive leg tensions hold the body in equilibrium")
            }
            MotionCause::BoomTooShort { foot } => write!(
                f,
                "the leg of {foot} gets shorter than the fully retracted boom (`robot.boom_min`)"
            ),
            MotionCause::LoadNotHeld { limit } => write!(
                f,
                "the legs cannot hold the load and the body's inertia within the tension limits: {limit} (limit `{}`)",
                limit.name()
            ),
        }
    }
}

/// A broken rule: its name and what broke it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Violation {
    /// Name of the rule (the constraint's [`name`](super::Constraint::name)).
    pub rule: &'static str,
    /// What broke it.
    pub kind: ViolationKind,
}

impl Violation {
    /// A violation of rule `rule`.
    pub fn new(rule: &'static str, kind: ViolationKind) -> Self {
        Self { rule, kind }
    }

    /// The parts involved, for messages and for the checker's `part` field.
    pub fn limbs(&self) -> Vec<Limb> {
        use ViolationKind::*;
        match self.kind {
            OutsideGrid { limb, .. } | Blocked { limb, .. } => vec![limb],
            SharedCell { a, b, .. } | LegsCross { a, b } => vec![a, b],
            OutOfReach { foot, .. }
            | LegThroughBody { foot }
            | LegThroughObstacle { foot, .. }
            | NotAnAnchor { foot, .. } => vec![foot],
            NoSupport { lifted } => vec![lifted],
            LoadNotHeld { lifted, .. } => vec![lifted.unwrap_or(Limb::Body)],
            MotionBlocked { limb, .. } => vec![limb],
            OutsideFeetBox { .. } | NoTensionEquilibrium => vec![Limb::Body],
        }
    }
}

impl fmt::Display for Violation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        use ViolationKind::*;
        write!(f, "rule `{}`: ", self.rule)?;
        match self.kind {
            OutsideGrid { limb, cell } => write!(f, "{limb} at {cell} is outside the grid"),
            Blocked {
                limb,
                cell,
                obstacle,
            } => {
                write!(f, "{limb} at {cell} stands on obstacle #{obstacle}")
            }
            SharedCell { a, b, cell } => write!(f, "{a} and {b} share cell {cell}"),
            OutOfReach { foot, dist_sq } => write!(
                f,
                "{foot} is {:.2} cells from the body, beyond max_reach",
                (dist_sq as f64).sqrt()
            ),
            LegsCross { a, b } => write!(f, "the legs of {a} and {b} intersect"),
            LegThroughBody { foot } => write!(f, "the leg of {foot} crosses the body square"),
            OutsideFeetBox { axis, body, lo, hi } => write!(
                f,
                "body {axis} = {body} is not strictly between the feet's {axis} range {lo}..{hi}"
            ),
            LegThroughObstacle { foot, obstacle } => {
                write!(f, "the leg of {foot} passes through obstacle #{obstacle}")
            }
            NoTensionEquilibrium => {
                write!(f, "no positive leg tensions hold the body in equilibrium")
            }
            NoSupport { lifted } => {
                write!(
                    f,
                    "while {lifted} is lifted the other three legs cannot hold the body"
                )
            }
            NotAnAnchor { foot, cell } => write!(f, "{foot} at {cell} is not on an anchor point"),
            LoadNotHeld {
                lifted,
                limit,
                load_cn,
            } => {
                let load = f64::from(load_cn) / 100.0;
                match lifted {
                    Some(l) => write!(
                        f,
                        "while {l} is lifted the other three legs cannot hold the load of {load:.2} N within the tension limits: {limit} (limit `{}`)",
                        limit.name()
                    ),
                    None => write!(
                        f,
                        "the four legs cannot hold the load of {load:.2} N within the tension limits: {limit} (limit `{}`)",
                        limit.name()
                    ),
                }
            }
            MotionBlocked {
                limb,
                at_permille,
                cause,
            } => write!(
                f,
                "moving {limb} passes through an illegal configuration at {:.3} of the move: {cause}",
                f64::from(at_permille) / 1000.0
            ),
        }
    }
}

impl std::error::Error for Violation {}

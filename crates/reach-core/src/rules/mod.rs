//! The task constraints: each rule is one named check that says why a configuration (or a
//! motion) breaks it, in a file named after the rule.
//!
//! A [`Constraint`] judges a single configuration; a [`MotionConstraint`] judges the
//! transition of one action between two configurations. A [`Profile`] is a named list of
//! both ([`Profile::paper`], [`Profile::strict`]), so adding a rule is writing one file here
//! and adding it to a list in `profile.rs`.

// State rules, in the order the profiles check them.
mod distinct_cells;
mod in_grid;
mod legs_clear_of_body;
mod legs_clear_of_obstacles;
mod legs_do_not_cross;
mod not_blocked;
mod on_anchors;
mod reach;
mod tension_box;
mod tension_equilibrium;
// Motion rules.
mod body_translation;
pub(crate) use body_translation::translation_legal;
// The load on the body, shared by the tension and motion rules.
pub(crate) mod load;
pub(crate) use load::Loading;
// A quick proof that no plan exists under a load.
mod support;
mod unholdable;
// The lists and what a broken rule reports.
mod profile;
mod violation;

pub use body_translation::BodyTranslation;
pub use distinct_cells::DistinctCells;
pub use in_grid::InGrid;
pub use legs_clear_of_body::LegsClearOfBody;
pub use legs_clear_of_obstacles::LegsClearOfObstacles;
pub use legs_do_not_cross::LegsDoNotCross;
pub use load::{HoldLimit, StanceLoad};
pub use not_blocked::NotBlocked;
pub use on_anchors::OnAnchors;
pub use profile::{Profile, ProfileName, UnknownProfile};
pub use reach::Reach;
pub use support::SupportWhileLifted;
pub use tension_box::TensionBox;
pub use tension_equilibrium::TensionEquilibrium;
pub use unholdable::{unholdable, Unholdable};
pub use violation::{MotionCause, Violation, ViolationKind};

use crate::{Cell, Config, Env, Limb};

/// Whether the strict rules see a load on the env's robot (an external load or a mass):
/// then they decide tensions within the limits, not force closure alone, and fast move
/// generators that assume force closure must defer to [`Profile::check_move`].
pub fn under_load(env: &Env) -> bool {
    load::Loading::of(env).is_some()
}

/// A rule on a single configuration (a state-validity check).
pub trait Constraint: Send + Sync {
    /// Short stable name used in messages and files, e.g. `reach`.
    fn name(&self) -> &'static str;
    /// One sentence stating the rule.
    fn rule(&self) -> &'static str;
    /// `Ok` when the configuration obeys the rule, otherwise why it does not.
    fn check(&self, env: &Env, cfg: &Config) -> Result<(), Violation>;
    /// Whether the rule refuses every leg (body corner to foot-cell centre) that enters an
    /// obstacle's open interior, so that bounds may assume it. `false`, the default, is
    /// always safe.
    fn keeps_legs_clear_of_obstacles(&self) -> bool {
        false
    }
}

/// A rule on one action: `limb` moves, taking `from` to `to` (a motion validator).
pub trait MotionConstraint: Send + Sync {
    /// Short stable name used in messages and files.
    fn name(&self) -> &'static str;
    /// One sentence stating the rule.
    fn rule(&self) -> &'static str;
    /// `Ok` when the motion obeys the rule, otherwise why it does not. Both end
    /// configurations are already known to obey the state constraints.
    fn check_motion(&self, env: &Env, from: &Config, limb: Limb, to: Cell)
        -> Result<(), Violation>;
    /// Whether two moves of `limb` in a row can always be merged: when this rule accepts
    /// `limb` moving from `a` to `b` and then from `b` to `c`, it accepts `limb` moving from
    /// `a` straight to `c`. Planners that never move a part twice in a row lose no plan
    /// when every rule merges that part's moves. `false`, the default, is always safe.
    fn merges_repeated_moves(&self, limb: Limb) -> bool {
        let _ = limb;
        false
    }
    /// Whether the verdict on a move of `limb` never depends on where `limb` stands before
    /// it: when this rule accepts `limb` moving from `a` to `c`, it accepts `limb` moving
    /// from any `b` (the rest of `a` kept) to `c`. Then the configurations that differ only
    /// in `limb` share their `limb` moves, and searches may skip them after one was
    /// expanded (docs/search.md, foot fibers). Implies [`merges_repeated_moves`](Self::merges_repeated_moves).
    /// `false`, the default, is always safe.
    fn moves_ignore_own_cell(&self, limb: Limb) -> bool {
        let _ = limb;
        false
    }
}

//! The pattern tables: the one admissible table heuristic of every informed planner
//! (`astar`, `wastar`, `hybrid`, `auto`, its windows, and the time heuristic built on them).
//! Exact distances in projections onto (body, foot i, foot j), combined over pairings of
//! the four feet.
//!
//! A projected state `(b, fi, fj)` is valid when some placement of the other two feet
//! completes it to a shape that obeys the pairwise rules (reach, distinct cells, legs clear
//! of the body and of each other) and the profile's [`Tension`] rule. Projected moves: foot
//! i (or j) to any cell that keeps the state valid, cost 2; the body to `b'` when one
//! completion is valid at both `b` and `b'` (the feet stay put), cost 1. `D_ij` is the exact
//! distance to the goal's projection. Every real action costs exactly 2 across the two
//! patterns of a pairing `{ij, kl}`, and every real path maps to a path in each projection,
//! so `ceil((D_ij + D_kl) / 2)` is admissible, and so is the max over pairings; each term
//! changes by at most 2 along an action, so the bound is also consistent. A table is
//! admissible for a profile when every configuration legal under it obeys the completions'
//! rules: [`Tension::Box`] for `paper`, [`Tension::Spanning`] for `strict`,
//! [`Tension::Free`] for both (the proof is in `docs/search.md`).
//!
//! The projection is translation invariant: completions are enumerated once over offsets
//! from the body (bit masks over the `(2R+1)^2` offsets, so `R <= 5`) in
//! [`PatternShapes`] (`shapes.rs`, per reach and tension rule, shared through a
//! [`TableCache`](super::TableCache)); a world enters only through which cells a body and a
//! foot may occupy ([`CellMask`]). [`Patterns`] (`tables.rs`) holds the distances for one
//! goal and window, each table filled by the bucketed Dijkstra of `dijkstra.rs`: `u8`
//! distances (saturating, which keeps them lower bounds), a fast path on cells whose every
//! in-reach offset is free, and an optional level cap (states not settled by then get the
//! cap plus one, a lower bound).

mod dijkstra;
mod mask;
mod shapes;
mod tables;
mod weights;

pub use shapes::{PatternShapes, MAX_OFFSETS};
pub use tables::{BuildCounts, CellMask, Patterns, TableSpec};
pub use weights::{TableCost, TimeWeights, TIME_UNIT_US};

use crate::rules::Profile;
use crate::{Cell, Config, Env};

/// The goal the distances are measured to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum PatternGoal {
    /// The projections of this configuration.
    Config(Config),
    /// Every valid projected state with the body on this cell.
    Body(Cell),
}

/// The four-foot rule the completions obey.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Tension {
    /// The paper's bounding box: some foot strictly left, right, below and above the body.
    Box,
    /// The strict profile's equilibrium: the four leg directions positively span the plane.
    Spanning,
    /// No tension rule (a relaxation of both).
    Free,
}

impl Tension {
    /// The strongest rule every configuration legal under `profile` in `env` obeys, or
    /// `None` when the profile lacks one of the pairwise rules the completions assume (no
    /// table is admissible for it then). Under a load the strict rules hold the load with
    /// bounded tensions instead of force closure, so positive spanning is not implied and
    /// the tables drop the tension rule.
    pub fn of(profile: &Profile, env: &Env) -> Option<Tension> {
        let names: Vec<&str> = profile.state_rules().map(|r| r.name()).collect();
        let has = |n: &str| names.contains(&n);
        let pairwise = [
            "distinct_cells",
            "reach",
            "legs_clear_of_body",
            "legs_do_not_cross",
        ];
        if !pairwise.iter().all(|n| has(n)) {
            return None;
        }
        Some(if has("tension_box") {
            Tension::Box
        } else if has("tension_equilibrium") && !crate::rules::under_load(env) {
            Tension::Spanning
        } else {
            Tension::Free
        })
    }
}

pub(super) const NONE: u32 = u32::MAX;

/// The three ways to split four feet into two pairs, as indices into `PAIRS`: top and
/// bottom feet, left and right feet, the diagonals.
pub const PAIRINGS: [(usize, usize); 3] = [(0, 5), (1, 4), (2, 3)];

/// Every pairing, the strongest bound.
pub const ALL_PAIRINGS: &[usize] = &[0, 1, 2];

/// The pairings `astar` uses: top/bottom and left/right pairs. The diagonal pairing (the
/// largest table) adds almost nothing to the other two: A* expansions within 1% on the
/// measured maps (cluttered 698,282 against 698,221 with all three) for 60% of the table
/// work.
pub const ASTAR_PAIRINGS: &[usize] = &[0, 1];

/// The pairing of the time-weighted tables: top/bottom feet. Adding left/right left the
/// bound at empty10's start unchanged (193.7 s) and its A* expansions within 13% (840
/// against 958) for twice the build, the larger part of a time search's cost on 40x40.
pub const TIME_PAIRINGS: &[usize] = &[0];

#[cfg(test)]
mod tests {
    use super::*;
    use crate::exact::moves::MoveGen;
    use crate::exact::packing::Packing;
    use crate::planner::{Budget, Problem};
    use crate::search::Termination;
    use crate::{Limb, Robot, World};
    use std::collections::{HashMap, VecDeque};

    /// Exact `strict` distances to the goal (breadth-first from the goal over
    /// `Profile::check_move`; strict moves are reversible) on every configuration that
    /// reaches it, against the tables of each tension rule: the spanning tables (what
    /// `strict` gets) and the free ones never exceed them, claim no dead end and are
    /// consistent along every strict move; the box (paper) tables call some strict-legal
    /// configuration a dead end, which is why `strict` must not use them.
    #[test]
    fn spanning_and_free_tables_are_admissible_under_strict_and_box_tables_are_not() {
        let env = Env::new(World::empty(7, 7), Robot::new(2.5));
        let goal = Config::default_stance(Cell::new(3, 3));
        let strict = Profile::strict();
        assert!(strict.is_legal(&env, &goal));
        let pk = Packing::new(&env).expect("packs");
        let term = Termination::start(Budget::default());
        let problem = Problem::new(env.clone(), Profile::strict(), goal, goal);
        let moves = MoveGen::new(&problem, pk);
        assert_eq!(Tension::of(&strict, &env), Some(Tension::Spanning));
        let window = (Cell::new(0, 0), Cell::new(6, 6));
        let mut dist = HashMap::from([(goal, 0u32)]);
        let mut edges = Vec::new();
        let mut q = VecDeque::from([goal]);
        while let Some(c) = q.pop_front() {
            let d = dist[&c];
            for limb in Limb::ALL {
                let around = if limb == Limb::Body {
                    c.feet[0]
                } else {
                    c.body
                };
                for to in env.cells_within_reach(around) {
                    if to != c.get(limb) && strict.check_move(&env, &c, limb, to).is_ok() {
                        let n = c.with(limb, to);
                        edges.push((c, n));
                        dist.entry(n).or_insert_with(|| {
                            q.push_back(n);
                            d + 1
                        });
                    }
                }
            }
        }
        assert!(dist.len() > 10_000, "{} states", dist.len());
        let mut box_dead = 0;
        for (t, expect_admissible) in [
            (Tension::Spanning, true),
            (Tension::Free, true),
            (Tension::Box, false),
        ] {
            let shapes = PatternShapes::with_tension(&pk, env.reach_sq(), t).expect("shapes");
            let tab = Patterns::build(
                &moves,
                &shapes,
                PatternGoal::Config(goal),
                window,
                ASTAR_PAIRINGS,
                &term,
            )
            .expect("tables");
            let h = |c: &Config| tab.h(&pk, pk.encode(c).expect("packs"));
            for (c, &d) in &dist {
                match h(c) {
                    Some(h) => assert!(h <= d, "{t:?}: h {h} > {d} at {c}"),
                    None if expect_admissible => panic!("{t:?}: false dead end at {c}"),
                    None => box_dead += 1,
                }
            }
            if expect_admissible {
                for (a, b) in &edges {
                    let (ha, hb) = (h(a).expect("finite"), h(b).expect("finite"));
                    assert!(
                        ha <= hb + 1,
                        "{t:?}: not consistent {a} -> {b}: {ha} > {hb} + 1"
                    );
                }
            }
        }
        assert!(
            box_dead > 0,
            "the box tables claim no dead end under strict"
        );
    }
}

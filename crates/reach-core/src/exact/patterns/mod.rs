//! The pattern tables: the one admissible table heuristic of every informed planner
//! (`astar`, `wastar`, `hybrid`, `auto`, its windows, and the time heuristic built on them).
//! Exact distances in projections onto (body, foot i, foot j), combined over pairings of
//! the four feet.
//!
//! A projected state `(b, fi, fj)` is valid when some placement of the other two feet
//! completes it to a shape that obeys the pairwise rules (reach, distinct cells, legs clear
//! of the body and of each other; under `strict` each leg clear of the obstacles, from its
//! own body corner: [`CellMask`]) and the profile's [`Tension`] rule. Projected moves: foot
//! i (or j) to any cell that keeps the state valid, cost 2; the body to `b'` when one
//! completion is valid at both `b` and `b'` (the feet stay put), cost 1. `D_ij` is the exact
//! distance to the goal's projection. Every real action costs exactly 2 across the two
//! patterns of a pairing `{ij, kl}`, and every real path maps to a path in each projection,
//! so `ceil((D_ij + D_kl) / 2)` is admissible, and so is the max over pairings; each term
//! changes by at most 2 along an action, so the bound is also consistent. A table is
//! admissible for a profile when every configuration legal under it obeys the completions'
//! rules: [`Tension::Box`] for `paper`, [`Tension::Spanning`] for `strict`,
//! [`Tension::Load`] for `strict` under a load, [`Tension::Free`] for all (the proof is in
//! `docs/search.md`).
//!
//! The projection is translation invariant: completions are enumerated once over offsets
//! from the body (bit masks over the `(2R+1)^2` offsets: `u128` up to `R = 5`, four words
//! up to `R = 7`, `mask.rs`) in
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
pub(crate) use tables::Recall;
pub use weights::{TableCost, TimeWeights, TIME_UNIT_US};

use crate::rules::{Profile, StanceLoad};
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
    /// The strict profile under a load: four booms within their tension limits hold the
    /// load (the stance test of `tension_equilibrium`; force closure is not implied).
    Load(StanceLoad),
}

impl Tension {
    /// The strongest rule every configuration legal under `profile` in `env` obeys, or
    /// `None` when the profile lacks one of the pairwise rules the completions assume (no
    /// table is admissible for it then). Under a load the strict rules hold the load with
    /// bounded tensions instead of force closure, so positive spanning is not implied and
    /// the completions hold the load instead ([`Tension::Load`]).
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
        } else if has("tension_equilibrium") {
            StanceLoad::of(env).map_or(Tension::Spanning, Tension::Load)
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

    /// Exact `strict` distances to `goal` of every configuration that reaches it, and every
    /// strict move between them: breadth-first from the goal over `Profile::check_move`
    /// (strict moves are reversible), independent of the move generator.
    fn strict_distances(env: &Env, goal: Config) -> (HashMap<Config, u32>, Vec<(Config, Config)>) {
        let strict = Profile::strict();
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
                    if to != c.get(limb) && strict.check_move(env, &c, limb, to).is_ok() {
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
        (dist, edges)
    }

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
        let (dist, edges) = strict_distances(&env, goal);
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

    /// Under a load (the Mars load, 38.6 N on the body with 30 N booms) the completions
    /// hold it (`Tension::Load`): against exact strict distances under that load, the
    /// tables never exceed them, claim no dead end, are consistent along every strict move,
    /// are never below the tables without a tension rule, and above them somewhere.
    #[test]
    fn load_tables_are_admissible_and_tighter_under_a_load() {
        let mut robot = Robot::new(2.5);
        robot.motion.load = Some([0.0, -38.6]);
        let env = Env::new(World::empty(9, 7), robot);
        let goal = Config::default_stance(Cell::new(2, 3));
        assert!(Profile::strict().is_legal(&env, &goal));
        let load = StanceLoad::of(&env).expect("a load");
        assert_eq!(Tension::of(&Profile::strict(), &env), Some(Tension::Load(load)));
        let pk = Packing::new(&env).expect("packs");
        let term = Termination::start(Budget::default());
        let problem = Problem::new(env.clone(), Profile::strict(), goal, goal);
        let moves = MoveGen::new(&problem, pk);
        let window = (Cell::new(0, 0), Cell::new(8, 6));
        let build = |t: Tension| {
            let shapes = PatternShapes::with_tension(&pk, env.reach_sq(), t).expect("shapes");
            Patterns::build(&moves, &shapes, PatternGoal::Config(goal), window, ASTAR_PAIRINGS, &term)
                .expect("tables")
        };
        let (held, free) = (build(Tension::Load(load)), build(Tension::Free));
        let (tighter, states) = admissible_and_above(&env, &pk, goal, &held, &free);
        assert!(tighter * 10 > states, "the load tightened {tighter} of {states} states");
    }

    /// Under a load projection 0 tests every candidate stance with the four-boom test and
    /// the other five read its completions (`Shapes::held_in`): at reach 3 and 5 under the
    /// Mars load, every projection's completions are exactly the candidates of the
    /// rule-free shapes that `StanceLoad::holds_units` accepts, and some are refused.
    #[test]
    fn load_completions_are_the_load_tests_verdicts() {
        use crate::model::CORNER_OFFSETS;
        use crate::rules::load::unit;
        use mask::Mask;
        use shapes::AnyShapes;
        for reach in [3.0, 5.0] {
            let mut robot = Robot::new(reach);
            robot.motion.load = Some([0.0, -38.6]);
            let env = Env::new(World::empty(12, 12), robot);
            let load = StanceLoad::of(&env).expect("a load");
            let pk = Packing::new(&env).expect("packs");
            let shapes = |t| PatternShapes::with_tension(&pk, env.reach_sq(), t).expect("shapes");
            let (held, free) = (shapes(Tension::Load(load)), shapes(Tension::Free));
            let (AnyShapes::Narrow(held), AnyShapes::Narrow(free)) = (&held.of, &free.of) else {
                unreachable!("reach 5 fits u128")
            };
            let n = free.n;
            let u = |f: usize, o: u32| {
                let ((dx, dy), (cx, cy)) = (pk.offset(o), CORNER_OFFSETS[f]);
                unit(crate::model::geometry::P2::new(
                    i64::from(2 * dx + 1 - 2 * cx),
                    i64::from(2 * dy + 1 - 2 * cy),
                ))
            };
            let (mut kept, mut refused) = (0u64, 0u64);
            for k in 0..6 {
                let (fp, hp) = (free.pat(k), held.pat(k));
                let (i, j) = (fp.i, fp.j);
                let mut rest = (0..4).filter(|&f| f != i && f != j);
                let (fk, fl) = (rest.next().unwrap(), rest.next().unwrap());
                for (p, &(oi, oj)) in fp.pairs.iter().enumerate() {
                    let hpid = hp.pid[oi as usize * n + oj as usize];
                    for ok in fp.nonempty[p].bits() {
                        for ol in fp.comp[p * n + ok as usize].bits() {
                            let mut v = [[0.0; 2]; 4];
                            for (f, o) in [(i, oi), (j, oj), (fk, ok), (fl, ol)] {
                                v[f] = u(f, o);
                            }
                            let expect = load.holds_units(&v);
                            let got = hpid != NONE && hp.comp[hpid as usize * n + ok as usize].has(ol);
                            assert_eq!(got, expect, "reach {reach}, projection {k}: {oi} {oj} {ok} {ol}");
                            kept += u64::from(expect);
                            refused += u64::from(!expect);
                        }
                    }
                }
            }
            assert!(kept > 0 && refused > 0, "reach {reach}: {kept} kept, {refused} refused");
        }
    }

    /// Under `strict` the completions keep every leg out of the obstacles
    /// (`CellMask::feet_free`): on a world with a wall, against exact strict distances, the
    /// tables never exceed them, claim no dead end, are consistent along every strict move,
    /// are never below the tables that only keep the feet off blocked cells (the paper's
    /// cells with the same spanning shapes), and above them somewhere.
    #[test]
    fn leg_clear_tables_are_admissible_and_tighter_under_strict() {
        let world = one_obstacle(8, 7, (4, 2), (4, 4));
        let env = Env::new(world, Robot::new(2.5));
        let goal = Config::default_stance(Cell::new(2, 3));
        assert!(Profile::strict().is_legal(&env, &goal));
        let pk = Packing::new(&env).expect("packs");
        let term = Termination::start(Budget::default());
        let strict = Problem::new(env.clone(), Profile::strict(), goal, goal);
        let paper = Problem::new(env.clone(), Profile::paper(), goal, goal);
        let shapes = PatternShapes::with_tension(&pk, env.reach_sq(), Tension::Spanning)
            .expect("shapes");
        let spec = TableSpec::new(PatternGoal::Config(goal), (Cell::new(0, 0), Cell::new(7, 6)), ALL_PAIRINGS);
        let build = |p: &Problem| {
            let cells = CellMask::new(&MoveGen::new(p, pk));
            Patterns::build_spec(&pk, &shapes, &cells, &spec, 2, &term)
                .expect("tables")
                .0
        };
        let (legs, cells) = (build(&strict), build(&paper));
        let (tighter, _) = admissible_and_above(&env, &pk, goal, &legs, &cells);
        assert!(tighter > 0, "the leg rule tightened no state");
    }

    /// Against exact strict distances to `goal` (at least 10,000 states): `tight` never
    /// exceeds them, claims no dead end, is consistent along every strict move and is never
    /// below `loose`. Returns on how many states it is above `loose`, and of how many.
    fn admissible_and_above(
        env: &Env,
        pk: &Packing,
        goal: Config,
        tight: &Patterns,
        loose: &Patterns,
    ) -> (usize, usize) {
        let (dist, edges) = strict_distances(env, goal);
        assert!(dist.len() > 10_000, "{} states", dist.len());
        let h = |t: &Patterns, c: &Config| t.h(pk, pk.encode(c).expect("packs"));
        let mut tighter = 0;
        for (c, &d) in &dist {
            let ht = h(tight, c).unwrap_or_else(|| panic!("false dead end at {c}"));
            let hl = h(loose, c).expect("finite");
            assert!(ht <= d, "h {ht} > {d} at {c}");
            assert!(ht >= hl, "h {ht} below the looser tables' {hl} at {c}");
            tighter += usize::from(ht > hl);
        }
        for (a, b) in &edges {
            let (ha, hb) = (h(tight, a).expect("finite"), h(tight, b).expect("finite"));
            assert!(ha <= hb + 1, "not consistent {a} -> {b}: {ha} > {hb} + 1");
        }
        (tighter, dist.len())
    }

    /// A lookup that recalls the last key's distances (`Patterns::h_recalled`, reading
    /// only the tables whose feet or body changed) gives what a fresh lookup gives, along
    /// every strict move (one part changed) and between unrelated configurations, in a
    /// window that is the whole grid and in one smaller than it (bodies outside read 0).
    #[test]
    fn recalled_lookups_equal_fresh_ones() {
        let world = one_obstacle(8, 7, (4, 2), (4, 4));
        let env = Env::new(world, Robot::new(2.5));
        let goal = Config::default_stance(Cell::new(2, 3));
        let pk = Packing::new(&env).expect("packs");
        let term = Termination::start(Budget::default());
        let problem = Problem::new(env.clone(), Profile::paper(), goal, goal);
        let moves = MoveGen::new(&problem, pk);
        let shapes = PatternShapes::with_tension(&pk, env.reach_sq(), Tension::Spanning)
            .expect("shapes");
        let (dist, edges) = strict_distances(&env, goal);
        for window in [(Cell::new(0, 0), Cell::new(7, 6)), (Cell::new(1, 1), Cell::new(5, 4))] {
            let g = PatternGoal::Config(goal);
            let tab = Patterns::build(&moves, &shapes, g, window, ALL_PAIRINGS, &term)
                .expect("tables");
            let mut recall = tables::Recall::default();
            let mut reused = 0;
            let keys = edges
                .iter()
                .flat_map(|(a, b)| [a, b])
                .chain(dist.keys())
                .map(|c| pk.encode(c).expect("packs"));
            let mut last = None;
            for k in keys {
                assert_eq!(tab.h_recalled(&pk, k, &mut recall), tab.h(&pk, k), "{k:#x}");
                reused += usize::from(last.is_some_and(|l: u64| (l ^ k).count_ones() < 8));
                last = Some(k);
            }
            assert!(reused > 1000, "{reused} lookups after a near key");
        }
    }

    /// The class sets of the action-level build give the distances the listed body moves
    /// give, state by state: under `strict` cells (legs clear of the obstacle) and the
    /// paper's, each tension rule, reach 3 and 5, toward a configuration and a body cell,
    /// with and without a level cap, in a window smaller than the world.
    #[test]
    fn class_sets_give_the_listed_moves_distances() {
        let term = Termination::start(Budget::default());
        let world = obstacle_world();
        for reach in [3.0, 5.0] {
            let env = Env::new(world.clone(), Robot::new(reach));
            let pk = Packing::new(&env).expect("packs");
            let goal = Config::default_stance(Cell::new(3, 7));
            for t in [Tension::Box, Tension::Spanning, Tension::Free] {
                let shapes = PatternShapes::with_tension(&pk, env.reach_sq(), t).expect("shapes");
                for profile in [Profile::strict(), Profile::paper()] {
                    let cells = CellMask::new(&MoveGen::new(
                        &Problem::new(env.clone(), profile, goal, goal),
                        pk,
                    ));
                    let specs = [
                        TableSpec::new(
                            PatternGoal::Config(goal),
                            (Cell::new(0, 0), Cell::new(11, 10)),
                            ALL_PAIRINGS,
                        ),
                        TableSpec {
                            cap: Some(6),
                            ..TableSpec::new(
                                PatternGoal::Body(Cell::new(9, 8)),
                                (Cell::new(1, 2), Cell::new(10, 9)),
                                &[1],
                            )
                        },
                    ];
                    for spec in &specs {
                        let build = |listed: bool| {
                            dijkstra::LISTED_ONLY.with(|l| l.set(listed));
                            let (tab, _) =
                                Patterns::build_spec(&pk, &shapes, &cells, spec, 1, &term)
                                    .expect("tables");
                            dijkstra::LISTED_ONLY.with(|l| l.set(false));
                            tab.all_distances()
                        };
                        let (sets, listed) = (build(false), build(true));
                        assert!(listed.iter().flatten().any(Option::is_some));
                        assert_eq!(sets, listed, "reach {reach}, {t:?}, {spec:?}");
                    }
                }
            }
        }
    }

    /// Breadth-first distances to `goal` over the problem's moves (strict moves are
    /// reversible: searched from the goal) of every state within `depth` moves of it, with
    /// the moves between them; exact for each (a breadth-first layer is its distance).
    fn distances_within(
        moves: &MoveGen<'_>,
        goal: u64,
        depth: u32,
    ) -> (HashMap<u64, u32>, Vec<(u64, u64)>) {
        let mut dist = HashMap::from([(goal, 0u32)]);
        let (mut edges, mut out) = (Vec::new(), Vec::new());
        let mut q = VecDeque::from([goal]);
        while let Some(k) = q.pop_front() {
            let d = dist[&k];
            if d == depth {
                continue;
            }
            out.clear();
            moves.successors(k, None, &mut out);
            for n in &out {
                edges.push((k, n.key()));
                dist.entry(n.key()).or_insert_with(|| {
                    q.push_back(n.key());
                    d + 1
                });
            }
        }
        (dist, edges)
    }

    /// Reach 6 and 7 (169 and 225 offsets, the wide masks): the spanning tables never
    /// exceed the exact strict distance of a state within a few moves of the goal, claim
    /// no dead end there, are consistent along every strict move between them, and are
    /// tight somewhere.
    #[test]
    fn wide_tables_at_reach_6_and_7_are_admissible_and_consistent_under_strict() {
        let world = one_obstacle(8, 6, (5, 0), (6, 1));
        for (reach, depth) in [(6.0, 5), (7.0, 4)] {
            let env = Env::new(world.clone(), Robot::new(reach));
            let goal = Config::default_stance(Cell::new(3, 3));
            assert!(Profile::strict().is_legal(&env, &goal));
            let pk = Packing::new(&env).expect("packs");
            assert!(pk.offsets() > 128, "{} offsets", pk.offsets());
            let term = Termination::start(Budget::default());
            let problem = Problem::new(env.clone(), Profile::strict(), goal, goal);
            let moves = MoveGen::new(&problem, pk);
            let shapes = PatternShapes::new(&moves).expect("wide shapes");
            assert!(matches!(shapes.of, shapes::AnyShapes::Wide(_)));
            assert_eq!(shapes.tension(), Tension::Spanning);
            let window = (Cell::new(0, 0), Cell::new(7, 5));
            let goal_pattern = PatternGoal::Config(goal);
            let tab = Patterns::build(&moves, &shapes, goal_pattern, window, ALL_PAIRINGS, &term)
                .expect("tables");
            let g = pk.encode(&goal).expect("packs");
            let (dist, edges) = distances_within(&moves, g, depth);
            assert!(dist.len() > 2_000, "reach {reach}: {} states", dist.len());
            let h = |k: u64| tab.h(&pk, k).expect("no dead end on a path to the goal");
            let mut tight = 0;
            for (&k, &d) in &dist {
                let hk = h(k);
                assert!(hk <= d, "reach {reach}: h {hk} > {d} at {}", pk.decode(k));
                tight += usize::from(hk == d && d == depth);
            }
            for &(a, b) in &edges {
                assert!(h(a) <= h(b) + 1, "reach {reach}: not consistent");
            }
            assert!(tight > 0, "reach {reach}: no state at depth {depth} is tight");
        }
    }

    /// A `width` x `height` world with one obstacle, cells `lo..=hi`.
    fn one_obstacle(width: i32, height: i32, lo: (i32, i32), hi: (i32, i32)) -> World {
        World {
            width,
            height,
            obstacles: vec![crate::Rect::new(Cell::new(lo.0, lo.1), Cell::new(hi.0, hi.1))],
            anchors: None,
            stations: Vec::new(),
            grasp: None,
        }
    }

    /// A 12x11 world with a 3x3 obstacle.
    fn obstacle_world() -> World {
        one_obstacle(12, 11, (6, 2), (8, 4))
    }

    /// The wide masks are a representation only: at reach 5 (121 offsets, two words, so
    /// every shift crosses a word) they give the `u128` shapes bit for bit under each
    /// tension rule, and the same distances in every table of a world with an obstacle.
    #[test]
    fn wide_masks_build_the_narrow_shapes_and_tables() {
        use mask::{Mask, Wide};
        use shapes::{AnyShapes, Shapes};
        let world = obstacle_world();
        let env = Env::new(world, Robot::new(5.0));
        let goal = Config::default_stance(Cell::new(3, 7));
        let problem = Problem::new(env.clone(), Profile::strict(), goal, goal);
        let pk = Packing::new(&env).expect("packs");
        let moves = MoveGen::new(&problem, pk);
        let term = Termination::start(Budget::default());
        fn bits_of<M: Mask>(v: &[M]) -> Vec<Vec<u32>> {
            v.iter().map(|m| m.bits().collect()).collect()
        }
        for t in [Tension::Spanning, Tension::Box] {
            let build = |wide: bool| {
                let of = if wide {
                    let s = Shapes::<Wide<4>>::budgeted(&pk, env.reach_sq(), t, &term);
                    AnyShapes::Wide(s.expect("in budget").expect("fits").0)
                } else {
                    let s = Shapes::<u128>::budgeted(&pk, env.reach_sq(), t, &term);
                    AnyShapes::Narrow(s.expect("in budget").expect("fits").0)
                };
                let s = PatternShapes { of };
                s.ensure(&[0, 1, 2, 3, 4, 5], 2, &term).expect("in budget");
                s
            };
            let (narrow, wide) = (build(false), build(true));
            let (AnyShapes::Narrow(a), AnyShapes::Wide(b)) = (&narrow.of, &wide.of) else {
                unreachable!()
            };
            assert_eq!(a.disc, b.disc);
            assert_eq!(bits_of(&[a.disc_mask]), bits_of(&[b.disc_mask]));
            for (pa, pb) in (0..6).map(|k| (a.pat(k), b.pat(k))) {
                assert_eq!((&pa.pid, &pa.pairs, &pa.moves_start), (&pb.pid, &pb.pairs, &pb.moves_start));
                assert_eq!(bits_of(&pa.comp), bits_of(&pb.comp), "{t:?}");
                assert_eq!(bits_of(&pa.nonempty), bits_of(&pb.nonempty), "{t:?}");
                let mv = |m: &shapes::BodyMove| (m.dx, m.dy, m.pid2);
                let ma: Vec<_> = pa.moves.iter().map(mv).collect();
                let mb: Vec<_> = pb.moves.iter().map(mv).collect();
                assert_eq!(ma, mb, "{t:?}");
                assert_eq!(pa.witness, pb.witness, "{t:?}");
            }
            let window = (Cell::new(0, 0), Cell::new(11, 10));
            let tables = |s: &PatternShapes| {
                Patterns::build(&moves, s, PatternGoal::Config(goal), window, ALL_PAIRINGS, &term)
                    .expect("tables")
            };
            let (ta, tb) = (tables(&narrow), tables(&wide));
            assert!(ta.counts.edge_tests > 0);
            assert_eq!(ta.all_distances(), tb.all_distances(), "{t:?}");
        }
    }

    /// Every listed body move's witness (what lets the build skip its edge scan) is a
    /// completion legal at both ends: `(ok, ol)` completes the source pair and, moved with
    /// the feet, the target pair; under each tension rule, at reach 3 and 5.
    #[test]
    fn witnesses_complete_both_ends_of_every_listed_move() {
        use mask::Mask;
        use shapes::AnyShapes;
        for reach in [3.0, 5.0] {
            let env = Env::new(World::empty(12, 12), Robot::new(reach));
            let pk = Packing::new(&env).expect("packs");
            for t in [Tension::Box, Tension::Spanning, Tension::Free] {
                let s = PatternShapes::with_tension(&pk, env.reach_sq(), t).expect("shapes");
                let AnyShapes::Narrow(sh) = &s.of else {
                    unreachable!("reach 5 fits u128")
                };
                let n = sh.n;
                let mut checked = 0;
                for k in 0..6 {
                    let sp = sh.pat(k);
                    for p1 in 0..sp.pairs.len() {
                        let range = sp.moves_start[p1] as usize..sp.moves_start[p1 + 1] as usize;
                        for m in &sp.moves[range] {
                            let p2 = m.pid2 as usize;
                            let [wk, wl] = sp.witness[p1 * n + sp.pairs[p2].0 as usize];
                            let (wk, wl) = (u32::from(wk), u32::from(wl));
                            assert!(sp.comp[p1 * n + wk as usize].has(wl), "{t:?} source");
                            let moved = |o: u32| {
                                let (x, y) = pk.offset(o);
                                let (x, y) = (x - i32::from(m.dx), y - i32::from(m.dy));
                                assert!(pk.in_square(x, y), "{t:?}: witness leaves the square");
                                pk.offset_index(x, y)
                            };
                            let (k2, l2) = (moved(wk), moved(wl));
                            assert!(sp.comp[p2 * n + k2 as usize].has(l2), "{t:?} target");
                            checked += 1;
                        }
                    }
                }
                assert!(checked > 1000, "{checked}");
            }
        }
    }

    /// The tables stay exactly what they were: a checksum of every distance of every table
    /// (all pairings) under each tension rule, at reach 3 and 5, with an obstacle, toward a
    /// configuration and a body cell, with a level cap and under time costs, against the
    /// values recorded before the shapes were built lazily and in parallel.
    #[test]
    fn tables_keep_their_recorded_distances() {
        use crate::Limits;
        fn fnv(h: &mut u64, v: u64) {
            for b in v.to_le_bytes() {
                *h ^= u64::from(b);
                *h = h.wrapping_mul(0x100_0000_01b3);
            }
        }
        let world = obstacle_world();
        let term = Termination::start(Budget::default());
        let mut got = Vec::new();
        for reach in [3.0, 5.0] {
            let env = Env::new(world.clone(), Robot::new(reach));
            let pk = Packing::new(&env).expect("packs");
            let goal = Config::default_stance(Cell::new(3, 7));
            let window = (Cell::new(0, 0), Cell::new(11, 10));
            for t in [Tension::Box, Tension::Spanning, Tension::Free] {
                let shapes = PatternShapes::with_tension(&pk, env.reach_sq(), t).expect("shapes");
                let cells = CellMask::new(&MoveGen::new(
                    &Problem::new(env.clone(), Profile::paper(), goal, goal),
                    pk,
                ));
                let mut specs = vec![
                    TableSpec::new(PatternGoal::Config(goal), window, ALL_PAIRINGS),
                    TableSpec {
                        cap: Some(6),
                        ..TableSpec::new(PatternGoal::Body(Cell::new(9, 8)), window, &[1])
                    },
                ];
                if reach == 3.0 {
                    specs.push(TableSpec {
                        cost: TableCost::time(Limits::defaults(env.robot()), &pk),
                        ..TableSpec::new(PatternGoal::Config(goal), window, TIME_PAIRINGS)
                    });
                }
                for spec in &specs {
                    let (tab, _) = Patterns::build_spec(&pk, &shapes, &cells, spec, 2, &term)
                        .expect("tables");
                    let mut h = 0xcbf2_9ce4_8422_2325u64;
                    for d in tab.all_distances().iter().flatten() {
                        fnv(&mut h, d.map_or(u64::MAX, u64::from));
                    }
                    got.push(h);
                }
            }
        }
        let want: [u64; 15] = [
            0x79e488cc71b0489e,
            0xeef66c7f2d4839a2,
            0xe68885788bef78bc,
            0xb1b94ff8d8f77291,
            0xf66d087637990442,
            0xd8afb4718d0cdc47,
            0x4306bcd245e0c0e1,
            0xaefbb0b5aab68802,
            0xfd737f08d59a64d4,
            0x6c63d5896cf5ec6f,
            0x63650d4b4759d902,
            0x0bca80c2c7a0a6ee,
            0xd8f3b39976ce1be4,
            0x333b53e386379527,
            0x59e707eb85103560,
        ];
        assert_eq!(got, want);
    }
}

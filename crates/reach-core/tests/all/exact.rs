//! The exact planners: independent counts, fast moves against the constraint checks,
//! optimal lengths cross-checked, heuristic admissibility, bounds, budgets, pinned node
//! counts, and every plan through the independent checker.

use crate::support::{env, stance, tables};
use reach_core::exact::moves::MoveGen;
use reach_core::exact::packing::{Node, Packing};
use reach_core::guide::BodyRoute;
use reach_core::plan::check_plan;
use reach_core::plan::PlanFile;
use reach_core::planner::{
    planner_by_name, AStar, Bfs, BfsTree, Budget, Greedy, GreedyRecover, HeuristicKind, Hybrid,
    Iddfs, Limit, Outcome, Planner, PlannerSettings, Problem, Quality, Status, WAStar,
    PLANNER_NAMES,
};
use reach_core::scenario::Scenario;
use reach_core::{Cell, Config, Env, Limb, Profile, Robot, World};
use std::collections::{HashMap, VecDeque};

use crate::support;

fn problem(env: Env, start: Config, goal: Config) -> Problem {
    Problem::new(env, Profile::paper(), start, goal)
}

/// Solves and checks the plan with the independent checker; returns the outcome.
fn solve_checked(planner: &dyn Planner, p: &Problem, budget: &Budget) -> Outcome {
    let o = planner.solve(p, budget);
    let report = check_plan(&PlanFile::new("test", p, planner.name(), &o))
        .unwrap_or_else(|v| panic!("{} plan fails the checker: {v}", planner.name()));
    assert_eq!(
        report.reached_goal,
        o.status.is_solved(),
        "{}",
        planner.name()
    );
    o
}

/// Legal configurations counted with the constraint checks only: every placement of four
/// distinct feet within reach of the body, judged by `Profile::is_legal`.
fn count_with_checks(env: &Env, body: Option<Cell>) -> u64 {
    let profile = Profile::paper();
    let mut n = 0;
    for by in 0..env.world().height {
        for bx in 0..env.world().width {
            let b = Cell::new(bx, by);
            if body.is_some_and(|c| c != b) {
                continue;
            }
            let cells: Vec<Cell> = env.cells_within_reach(b).filter(|&c| c != b).collect();
            for &f1 in &cells {
                for &f2 in &cells {
                    if f2 == f1 {
                        continue;
                    }
                    for &f3 in &cells {
                        if f3 == f1 || f3 == f2 {
                            continue;
                        }
                        for &f4 in &cells {
                            if f4 == f1 || f4 == f2 || f4 == f3 {
                                continue;
                            }
                            let cfg = Config::new([f1, f2, f3, f4], b);
                            n += u64::from(profile.is_legal(env, &cfg));
                        }
                    }
                }
            }
        }
    }
    n
}

/// The same count through the fast path's tables (pairwise compatibility, then the full
/// shape and the cells' freedom).
fn count_with_fast_tables(env: &Env, body: Option<Cell>) -> u64 {
    let p = problem(env.clone(), stance(1, 1), stance(1, 1));
    let pk = Packing::new(env).expect("packs");
    let moves = MoveGen::new(&p, pk);
    let t = moves.shapes().expect("fast path");
    let mut n = 0;
    for bi in 0..pk.cells() as u32 {
        let b = pk.cell(bi);
        if body.is_some_and(|c| c != b) || !moves.free_index(bi) {
            continue;
        }
        let ok = |o: u32| {
            let (dx, dy) = pk.offset(o);
            let c = b.offset(dx, dy);
            env.inside(c) && moves.free_index(pk.cell_index(c))
        };
        let d: Vec<u32> = t.disc.iter().copied().filter(|&o| ok(o)).collect();
        for &o1 in &d {
            for &o2 in d.iter().filter(|&&o| t.pair_ok(0, o1, 1, o)) {
                for &o3 in d
                    .iter()
                    .filter(|&&o| t.pair_ok(0, o1, 2, o) && t.pair_ok(1, o2, 2, o))
                {
                    for &o4 in &d {
                        n += u64::from(t.shape_ok(&[o1, o2, o3, o4]));
                    }
                }
            }
        }
    }
    n
}

#[test]
fn legal_configuration_counts_match_the_targets_on_5x5() {
    let e = env(5, 5, &[], 5.0);
    assert_eq!(count_with_checks(&e, Some(Cell::new(2, 2))), 13_360);
    assert_eq!(count_with_checks(&e, Some(Cell::new(1, 1))), 7_962);
    assert_eq!(count_with_checks(&e, None), 86_648);
    assert_eq!(count_with_fast_tables(&e, Some(Cell::new(2, 2))), 13_360);
    assert_eq!(count_with_fast_tables(&e, Some(Cell::new(1, 1))), 7_962);
    assert_eq!(count_with_fast_tables(&e, None), 86_648);
}

#[test]
fn legal_configuration_count_6x6_fast_tables() {
    assert_eq!(count_with_fast_tables(&env(6, 6, &[], 5.0), None), 709_332);
}

/// The third count, from the pattern tables' completion masks; and the target figure for
/// the cluttered world.
#[test]
fn legal_configuration_counts_from_completion_masks() {
    use reach_core::exact::patterns::PatternShapes;
    let count = |e: Env| {
        let p = problem(e, stance(1, 1), stance(1, 1));
        let moves = MoveGen::new(&p, Packing::new(&p.env).unwrap());
        PatternShapes::new(&moves).unwrap().count_legal(&moves)
    };
    assert_eq!(count(env(5, 5, &[], 5.0)), 86_648);
    assert_eq!(count(env(6, 6, &[], 5.0)), 709_332);
    let cluttered = scenario("cluttered.ron").problem();
    assert_eq!(count(cluttered.env), 1_333_700_484);
}

/// About a minute in a debug build: `cargo test --release -- --ignored`.
#[test]
#[ignore = "slow in debug builds; the fast-table count of the same world runs always"]
fn legal_configuration_count_6x6_with_checks() {
    assert_eq!(count_with_checks(&env(6, 6, &[], 5.0), None), 709_332);
}

/// Configurations reachable from `start` (breadth-first; the fast moves, which the test
/// below compares with the profile), in order.
fn reachable(p: &Problem, limit: usize) -> Vec<u64> {
    let pk = Packing::new(&p.env).expect("packs");
    let moves = MoveGen::new(p, pk);
    let start = pk.encode(&p.start).expect("encodes");
    let mut seen = HashMap::from([(start, ())]);
    let mut order = vec![start];
    let mut queue = VecDeque::from([start]);
    let mut out = Vec::new();
    while let Some(k) = queue.pop_front() {
        if order.len() >= limit {
            break;
        }
        out.clear();
        moves.successors(k, None, &mut out);
        for n in &out {
            if seen.insert(n.key(), ()).is_none() {
                order.push(n.key());
                queue.push_back(n.key());
            }
        }
    }
    order
}

/// The fast successor generator gives exactly the moves `Profile::check_move` accepts, over
/// every cell of the grid (not only the candidates either generator considers).
#[test]
fn fast_moves_agree_with_the_profile() {
    // Sparse anchors: about two cells in three, and the start's feet.
    let mut sparse = World::empty(8, 8);
    let mut anchors: Vec<Cell> = (0..64)
        .map(|i| Cell::new(i % 8, i / 8))
        .filter(|c| (c.x * 7 + c.y * 3) % 3 != 0)
        .collect();
    anchors.extend(stance(1, 1).feet);
    sparse.anchors = Some(anchors);
    let worlds = [
        env(7, 7, &[((3, 3), (4, 4))], 3.0),
        env(8, 6, &[((0, 4), (2, 6))], 2.5),
        env(9, 9, &[((5, 1), (6, 3))], 5.0),
        Env::new(sparse, Robot::new(3.0)),
    ];
    let mut checked = 0;
    for e in worlds {
        let p = problem(e, stance(1, 1), stance(1, 1));
        let pk = Packing::new(&p.env).expect("packs");
        let fast = MoveGen::new(&p, pk);
        assert!(fast.shapes().is_some(), "paper profile uses the fast path");
        let states = reachable(&p, 20_000);
        for (i, &key) in states.iter().enumerate() {
            if i % 37 != 0 {
                continue;
            }
            let cur = pk.decode(key);
            let mut got = Vec::new();
            fast.successors(key, None, &mut got);
            let mut got: Vec<u64> = got.iter().map(|n| n.key()).collect();
            got.sort_unstable();
            let mut want = Vec::new();
            for limb in Limb::ALL {
                for y in -1..=p.env.world().height {
                    for x in -1..=p.env.world().width {
                        let c = Cell::new(x, y);
                        if c != cur.get(limb) && p.profile.check_move(&p.env, &cur, limb, c).is_ok()
                        {
                            want.push(pk.encode(&cur.with(limb, c)).expect("legal packs"));
                        }
                    }
                }
            }
            want.sort_unstable();
            assert_eq!(got, want, "successors of {cur}");
            checked += 1;
        }
    }
    assert!(checked > 300, "{checked}");
}

#[test]
fn skipping_the_last_part_drops_only_that_part() {
    let p = problem(env(7, 7, &[], 3.0), stance(2, 2), stance(2, 2));
    let pk = Packing::new(&p.env).expect("packs");
    let m = MoveGen::new(&p, pk);
    let key = pk.encode(&p.start).expect("packs");
    let (mut all, mut some) = (Vec::new(), Vec::new());
    m.successors(key, None, &mut all);
    m.successors(key, Some(Limb::Foot1), &mut some);
    let others = all.iter().filter(|n| n.last() != Some(Limb::Foot1)).count();
    assert_eq!(some.len(), others);
    assert!(some.len() < all.len());
}

/// Exact distance to the goal of every configuration that can reach it (moves are
/// reversible under the paper's state-only rules, so a search from the goal gives them;
/// the fast moves are used, checked against the profile above).
fn distances_to_goal(p: &Problem) -> HashMap<u64, u32> {
    let pk = Packing::new(&p.env).expect("packs");
    let moves = MoveGen::new(p, pk);
    let goal = pk.encode(&p.goal).expect("packs");
    let mut d = HashMap::from([(goal, 0u32)]);
    let mut queue = VecDeque::from([goal]);
    let mut out = Vec::new();
    while let Some(k) = queue.pop_front() {
        let dk = d[&k];
        out.clear();
        moves.successors(k, None, &mut out);
        for n in &out {
            d.entry(n.key()).or_insert_with(|| {
                queue.push_back(n.key());
                dk + 1
            });
        }
    }
    d
}

/// The first configuration at exactly `d` actions from `start`, in breadth-first order.
fn goal_at_distance(e: &Env, start: Config, d: u32) -> Config {
    let p = problem(e.clone(), start, start);
    let pk = Packing::new(e).expect("packs");
    let moves = MoveGen::new(&p, pk);
    let s = pk.encode(&start).expect("packs");
    let mut depth = HashMap::from([(s, 0u32)]);
    let mut queue = VecDeque::from([s]);
    let mut out = Vec::new();
    while let Some(k) = queue.pop_front() {
        let dk = depth[&k];
        out.clear();
        moves.successors(k, None, &mut out);
        for n in &out {
            if depth.contains_key(&n.key()) {
                continue;
            }
            if dk + 1 == d {
                return pk.decode(n.key());
            }
            depth.insert(n.key(), dk + 1);
            queue.push_back(n.key());
        }
    }
    panic!("nothing at distance {d}");
}

/// Exact distance of every reachable configuration to the nearest one with the body on
/// `body` (breadth-first from all of those at once).
fn distances_to_body(p: &Problem, body: Cell) -> HashMap<u64, u32> {
    let pk = Packing::new(&p.env).expect("packs");
    let moves = MoveGen::new(p, pk);
    let all = distances_to_goal(p);
    let mut d: HashMap<u64, u32> = all
        .keys()
        .filter(|&&k| pk.decode(k).body == body)
        .map(|&k| (k, 0))
        .collect();
    let mut queue: VecDeque<u64> = d.keys().copied().collect();
    let mut out = Vec::new();
    while let Some(k) = queue.pop_front() {
        let dk = d[&k];
        out.clear();
        moves.successors(k, None, &mut out);
        for n in &out {
            d.entry(n.key()).or_insert_with(|| {
                queue.push_back(n.key());
                dk + 1
            });
        }
    }
    d
}

/// The segment tables of `hybrid` (goal: any stance on a body cell; bodies kept in a
/// window) never overestimate within the window either.
#[test]
fn body_goal_tables_are_admissible_in_their_window() {
    use reach_core::exact::patterns::{PatternGoal, PatternShapes, Patterns, ALL_PAIRINGS};
    use reach_core::planner::Termination;
    let e = env(8, 6, &[((4, 0), (5, 2))], 2.0);
    let p = problem(e, stance(2, 2), stance(6, 3));
    let pk = Packing::new(&p.env).unwrap();
    let moves = MoveGen::new(&p, pk);
    let shapes = PatternShapes::new(&moves).expect("paper profile");
    let term = Termination::start(Budget::default());
    let whole = (Cell::new(0, 0), Cell::new(7, 5));
    for window in [whole, (Cell::new(1, 1), Cell::new(7, 4))] {
        let target = Cell::new(6, 3);
        let tables = Patterns::build(
            &moves,
            &shapes,
            PatternGoal::Body(target),
            window,
            ALL_PAIRINGS,
            &term,
        )
        .expect("within budget");
        let mut windowed = MoveGen::new(&p, pk);
        windowed.set_window(Some(window));
        let sub = problem(p.env.clone(), p.start, p.goal);
        let d = if window == whole {
            distances_to_body(&p, target)
        } else {
            // Distances with the body kept in the window, by a search over windowed moves.
            let mut d = HashMap::new();
            let (mut queue, mut out) = (VecDeque::new(), Vec::new());
            for (&k, _) in distances_to_body(&sub, target).iter() {
                if pk.decode(k).body == target {
                    d.insert(k, 0u32);
                    queue.push_back(k);
                }
            }
            while let Some(k) = queue.pop_front() {
                let dk = d[&k];
                out.clear();
                windowed.successors(k, None, &mut out);
                for n in &out {
                    d.entry(n.key()).or_insert_with(|| {
                        queue.push_back(n.key());
                        dk + 1
                    });
                }
            }
            d
        };
        let mut positive = 0;
        for (&k, &dk) in &d {
            let h = tables.h(&pk, k).expect("reaches the body cell");
            assert!(h <= dk, "{}: h {h} > {dk}", pk.decode(k));
            positive += usize::from(h > 0);
        }
        assert!(positive > d.len() / 2, "{positive} of {}", d.len());
    }
}

/// Small problems with known optima (reach 2 keeps iterative deepening quick).
fn small_problems() -> Vec<(&'static str, Problem)> {
    let e6 = env(6, 6, &[((4, 4), (5, 5))], 2.0);
    let s6 = stance(2, 2);
    let e7 = env(7, 7, &[], 3.0);
    vec![
        (
            "6x6 r2 d3",
            problem(e6.clone(), s6, goal_at_distance(&e6, s6, 3)),
        ),
        (
            "6x6 r2 d5",
            problem(e6.clone(), s6, goal_at_distance(&e6, s6, 5)),
        ),
        (
            "7x7 r3 d4",
            problem(
                e7.clone(),
                stance(3, 3),
                goal_at_distance(&e7, stance(3, 3), 4),
            ),
        ),
        (
            "5x5 r2",
            problem(env(5, 5, &[], 2.0), stance(1, 1), stance(2, 2)),
        ),
        (
            "6x5 r2",
            problem(env(6, 5, &[], 2.0), stance(1, 1), stance(4, 3)),
        ),
        (
            "7x6 r2 wall",
            problem(
                env(7, 6, &[((3, 0), (4, 2))], 2.0),
                stance(1, 1),
                stance(5, 1),
            ),
        ),
        (
            "6x6 r3",
            problem(env(6, 6, &[], 3.0), stance(1, 1), stance(3, 4)),
        ),
    ]
}

#[test]
fn optimal_lengths_agree_across_bfs_iddfs_and_astar() {
    let budget = Budget::default();
    let mut lengths = Vec::new();
    for (name, p) in small_problems() {
        let exact = distances_to_goal(&p);
        let start = Packing::new(&p.env).unwrap().encode(&p.start).unwrap();
        let optimum = exact[&start] as usize;
        let planners: Vec<Box<dyn Planner>> = vec![
            Box::new(Bfs),
            Box::new(Iddfs { max_depth: None }),
            Box::new(AStar {
                heuristic: HeuristicKind::Parts,
                max_depth: None,
                tables: tables(),
            }),
            Box::new(AStar {
                tables: tables(),
                ..AStar::default()
            }),
            Box::new(BfsTree { max_depth: 6 }),
        ];
        for planner in &planners {
            // The uninformed tree searches only where they finish quickly in debug builds.
            let deep = match planner.name() {
                "bfs-tree" => optimum > 4,
                "iddfs" => optimum > 5,
                _ => false,
            };
            if deep {
                continue;
            }
            let o = solve_checked(planner.as_ref(), &p, &budget);
            assert!(
                matches!(
                    o.status,
                    Status::Solved {
                        quality: Quality::Optimal
                    }
                ),
                "{name} {}: {}",
                planner.name(),
                o.status
            );
            assert_eq!(o.steps.len(), optimum, "{name} {}", planner.name());
        }
        lengths.push(optimum);
    }
    assert_eq!(lengths, [3, 5, 4, 7, 17, 25, 9]);
}

/// Both heuristics never overestimate and drop by at most 1 per action, on every state
/// that can reach the goal; the pattern bound is at least the per-part one on average.
#[test]
fn heuristics_are_admissible_and_consistent() {
    use reach_core::exact::heuristic::parts;
    use reach_core::exact::patterns::{PatternGoal, PatternShapes, Patterns, ALL_PAIRINGS};
    use reach_core::planner::Termination;
    let mut problems = small_problems();
    problems.push((
        "5x5 r5",
        problem(env(5, 5, &[], 5.0), stance(1, 1), stance(3, 3)),
    ));
    for (name, p) in problems {
        let d = distances_to_goal(&p);
        let pk = Packing::new(&p.env).unwrap();
        let moves = MoveGen::new(&p, pk);
        let w = &p.env.world();
        let window = (Cell::new(0, 0), Cell::new(w.width - 1, w.height - 1));
        let term = Termination::start(Budget::default());
        let shapes = PatternShapes::new(&moves).expect("paper profile");
        let tables = Patterns::build(
            &moves,
            &shapes,
            PatternGoal::Config(p.goal),
            window,
            ALL_PAIRINGS,
            &term,
        )
        .expect("within budget");
        let (mut sum_p, mut sum_t, mut out) = (0u64, 0u64, Vec::new());
        for (&k, &dk) in &d {
            let cfg = pk.decode(k);
            let hp = parts(&p.env, &cfg, &p.goal);
            let ht = tables.h(&pk, k).expect("reaches the goal");
            assert!(hp <= dk && ht <= dk, "{name}: {cfg}: h {hp}/{ht} > {dk}");
            sum_p += u64::from(hp);
            sum_t += u64::from(ht);
            out.clear();
            moves.successors(k, None, &mut out);
            for n in &out {
                let h2 = tables.h(&pk, n.key()).expect("reaches the goal");
                assert!(ht <= h2 + 1, "{name}: inconsistent at {cfg}");
            }
        }
        assert!(sum_t >= sum_p, "{name}: patterns {sum_t} < parts {sum_p}");
    }
}

fn scenario(name: &str) -> Scenario {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenarios")
        .join(name);
    Scenario::load(&path).expect("scenario loads")
}

/// Pinned search effort on the paper's Figure 10 world (deterministic, never timed).
#[test]
fn astar_on_empty10_pins_its_counts() {
    use reach_core::exact::patterns::{PatternGoal, PatternShapes, Patterns, ALL_PAIRINGS};
    let p = scenario("empty10.ron").problem();
    let pk = Packing::new(&p.env).unwrap();
    let moves = MoveGen::new(&p, pk);
    let shapes = PatternShapes::new(&moves).expect("paper profile");
    let window = (Cell::new(0, 0), Cell::new(9, 9));
    let term = reach_core::planner::Termination::start(Budget::default());
    let tables = Patterns::build(
        &moves,
        &shapes,
        PatternGoal::Config(p.goal),
        window,
        ALL_PAIRINGS,
        &term,
    )
    .expect("within budget");
    let start = pk.encode(&p.start).unwrap();
    assert_eq!(
        tables.h(&pk, start),
        Some(11),
        "h(start), the target figure"
    );
    let o = solve_checked(&AStar::default(), &p, &Budget::default());
    assert_eq!(
        o.status,
        Status::Solved {
            quality: Quality::Optimal
        }
    );
    assert_eq!(o.steps.len(), 13);
    assert_eq!(
        (o.stats.expanded, o.stats.generated, o.stats.duplicates),
        // Two pairings (the diagonal one left out): 5,617 expansions with all three.
        // Foot fibers leave out 159,066 of the duplicates (466,736 generated without).
        // Partial expansion: 2 nodes expanded twice, and the successors above the `f`
        // being expanded are neither stored nor looked up, so are not met as duplicates
        // (6,212, 307,742 and 57,670 with whole expansions).
        (6_214, 307_875, 4_337)
    );
    let w = solve_checked(&WAStar::default(), &p, &Budget::default());
    assert_eq!(w.steps.len(), 13);
    assert!(
        matches!(w.status, Status::Solved { quality: Quality::Bounded { factor } } if factor <= 1.5)
    );
    // At weight 1 wastar is A* seeded by greedy: astar's tables, and the seed's bound only
    // prunes (52,668 expansions when it read the top and bottom pairs alone).
    let w1 = WAStar {
        weight: 1.0,
        ..WAStar::default()
    };
    let w1 = solve_checked(&w1, &p, &Budget::default());
    assert_eq!(w1.steps.len(), 13);
    assert!(
        w1.stats.expanded <= o.stats.expanded,
        "{}",
        w1.stats.expanded
    );
    let hybrid = Hybrid {
        inflate: 0,
        ..Hybrid::default()
    };
    let h = solve_checked(&hybrid, &p, &Budget::default());
    assert_eq!(h.steps.len(), 13);
}

#[test]
fn wastar_stays_within_its_bound_and_never_loses_to_greedy() {
    for (name, p) in small_problems() {
        let optimum = Bfs.solve(&p, &Budget::default()).steps.len() as f64;
        let seed = Greedy {
            inflate: 0,
            ..Greedy::default()
        };
        let greedy = seed.solve(&p, &Budget::default());
        for weight in [1.0, 1.5, 3.0] {
            let planner = WAStar {
                weight,
                seed: seed.clone(),
                tables: tables(),
                ..WAStar::default()
            };
            let o = solve_checked(&planner, &p, &Budget::default());
            let len = o.steps.len() as f64;
            assert!(
                len <= weight * optimum,
                "{name} w={weight}: {len} > {weight} x {optimum}"
            );
            if greedy.status.is_solved() {
                assert!(
                    o.steps.len() <= greedy.steps.len(),
                    "{name}: worse than greedy"
                );
            }
            if let Status::Solved {
                quality: Quality::Bounded { factor },
            } = o.status
            {
                assert!(factor <= weight && len <= factor * optimum + 1e-9, "{name}");
            }
        }
    }
}

#[test]
fn budgets_stop_every_search_and_say_so() {
    let p = scenario("empty10.ron").problem();
    let planners: Vec<Box<dyn Planner>> = vec![
        Box::new(BfsTree::default()),
        Box::new(Bfs),
        Box::new(Iddfs::default()),
        Box::new(AStar::default()),
    ];
    let few = Budget {
        max_expansions: Some(50),
        ..Budget::default()
    };
    let mut bounds = Vec::new();
    for planner in &planners {
        let o = planner.solve(&p, &few);
        let Status::BudgetExhausted {
            limit: Limit::Expansions,
            lower_bound,
        } = o.status
        else {
            panic!("{}: {}", planner.name(), o.status);
        };
        assert_eq!(o.stats.expanded, 50, "{}", planner.name());
        assert!(o.steps.is_empty());
        bounds.push(lower_bound);
    }
    // The breadth-first searches are still at depth 1, iterative deepening runs its
    // second iteration, A* has expanded nodes with f = 12.
    assert_eq!(bounds, [Some(2), Some(2), Some(2), Some(12)]);
    let tiny = Budget {
        max_memory_mb: Some(1),
        ..Budget::default()
    };
    for planner in [&Bfs as &dyn Planner, &BfsTree::default()] {
        let o = planner.solve(&p, &tiny);
        assert!(
            matches!(
                o.status,
                Status::BudgetExhausted {
                    limit: Limit::Memory,
                    ..
                }
            ),
            "{}: {}",
            planner.name(),
            o.status
        );
    }
    let instant = Budget {
        max_seconds: Some(1e-9),
        ..Budget::default()
    };
    let o = AStar::default().solve(&p, &instant);
    assert!(matches!(
        o.status,
        Status::BudgetExhausted {
            limit: Limit::Seconds,
            ..
        }
    ));
}

#[test]
fn infeasible_and_invalid_problems_are_told_apart() {
    // A wall across the grid: the goal side cannot be reached.
    let walled = problem(
        env(9, 5, &[((4, 0), (5, 5))], 2.0),
        stance(1, 1),
        stance(7, 2),
    );
    for planner in [&Bfs as &dyn Planner, &AStar::default()] {
        let o = planner.solve(&walled, &Budget::default());
        assert_eq!(
            o.status,
            Status::Infeasible { max_depth: None },
            "{}",
            planner.name()
        );
    }
    let o = Iddfs { max_depth: Some(3) }.solve(&walled, &Budget::default());
    assert_eq!(o.status, Status::Infeasible { max_depth: Some(3) });
    let o = BfsTree { max_depth: 2 }.solve(&walled, &Budget::default());
    assert_eq!(o.status, Status::Infeasible { max_depth: Some(2) });
    let bad_start = problem(env(5, 5, &[], 2.0), stance(0, 0), stance(2, 2));
    let bad_goal = problem(env(5, 5, &[], 2.0), stance(2, 2), stance(4, 4));
    for name in PLANNER_NAMES {
        let settings = PlannerSettings {
            name: name.to_string(),
            ..PlannerSettings::default()
        };
        let planner = planner_by_name(&settings).expect("registered");
        assert_eq!(planner.name(), *name);
        let o = planner.solve(&bad_start, &Budget::default());
        assert!(
            matches!(o.status, Status::InvalidStart(_)),
            "{name}: {}",
            o.status
        );
        let o = planner.solve(&bad_goal, &Budget::default());
        assert!(
            matches!(o.status, Status::InvalidGoal(_)),
            "{name}: {}",
            o.status
        );
    }
}

#[test]
fn settings_parse_with_defaults_and_refuse_bad_values() {
    let text = |planner: &str| {
        format!(
            "Scenario(name: \"s\", world: (width: 5, height: 5), robot: (max_reach: 2.0), \
             start: (body: (1, 1)), goal: (body: (2, 2)), planner: {planner})"
        )
    };
    let sc = Scenario::from_ron(&text("(name: \"wastar\", weight: 2.0, max_depth: 30)"), "s")
        .expect("parses");
    let s = &sc.planner;
    assert_eq!((s.weight, s.max_depth, s.inflate), (Some(2.0), Some(30), 2));
    assert!(s.validate().is_ok());
    let typo = Scenario::from_ron(&text("(name: \"astar\", wieght: 2.0)"), "s");
    assert!(typo.unwrap_err().to_string().contains("wieght"));
    let bad = PlannerSettings {
        weight: Some(0.5),
        ..PlannerSettings::default()
    };
    assert_eq!(
        bad.validate().unwrap_err(),
        "`planner.weight` is 0.5; it must be a number from 1 to 1000"
    );
}

#[test]
fn bfs_tree_reproduces_the_blow_up() {
    // Without duplicate detection the tree holds every path: same plan, more nodes.
    let e = env(6, 6, &[], 2.0);
    let p = problem(
        e.clone(),
        stance(2, 2),
        goal_at_distance(&e, stance(2, 2), 4),
    );
    let o = solve_checked(&BfsTree { max_depth: 6 }, &p, &Budget::default());
    let g = solve_checked(&Bfs, &p, &Budget::default());
    assert_eq!((o.steps.len(), g.steps.len()), (4, 4));
    assert_eq!(
        (o.stats.expanded, o.stats.generated, o.stats.duplicates),
        (179, 1_535, 0)
    );
    assert_eq!(
        (g.stats.expanded, g.stats.generated, g.stats.duplicates),
        (106, 910, 613)
    );
    // A goal beyond the depth limit: the whole tree to depth 4, against the distinct
    // configurations within 4 actions.
    let far = problem(
        e.clone(),
        stance(2, 2),
        goal_at_distance(&e, stance(2, 2), 6),
    );
    let t = BfsTree { max_depth: 4 }.solve(&far, &Budget::default());
    assert_eq!(t.status, Status::Infeasible { max_depth: Some(4) });
    let within4 = distances_to_goal(&problem(e, stance(2, 2), stance(2, 2)))
        .values()
        .filter(|&&d| d <= 4)
        .count();
    assert_eq!((t.stats.generated, within4), (12_352, 481));
}

#[test]
fn hybrid_segments_end_on_their_subgoal_bodies() {
    let p = scenario("cluttered.ron").problem();
    let o = solve_checked(&Hybrid::default(), &p, &Budget::default());
    assert!(o.status.is_solved());
    let bodies: Vec<Cell> = o.steps.iter().map(|s| s.state.body).collect();
    for sg in &o.subgoals {
        assert!(bodies.contains(&sg.body) || p.start.body == sg.body);
    }
    assert!(o.steps.len() <= 62, "{}", o.steps.len());
    assert_eq!(o.steps.len(), 57);
}

#[test]
fn nodes_carry_the_last_part_but_compare_by_configuration() {
    let a = Node::new(42, Some(Limb::Foot3));
    assert_eq!(a, Node::new(42, None));
    assert_eq!(a.last(), Some(Limb::Foot3));
}

mod random_worlds {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

        /// On random worlds (size, one obstacle, reach), along a random walk, the fast
        /// successors are exactly the moves `Profile::check_move` accepts.
        #[test]
        fn fast_moves_agree_with_the_profile_on_random_worlds(
            w in 5i32..9, h in 5i32..9,
            ox in 0i32..9, oy in 0i32..9, ow in 0i32..3, oh in 0i32..3,
            reach in prop::sample::select(vec![2.0, 2.5, 3.0, 4.0, 5.0]),
            walk in prop::collection::vec(any::<u16>(), 1..8),
        ) {
            let e = env(w, h, &[((ox, oy), (ox + ow, oy + oh))], reach);
            let start = stance(w / 2, h / 2);
            let p = problem(e, start, start);
            prop_assume!(p.profile.is_legal(&p.env, &start));
            let pk = Packing::new(&p.env).expect("packs");
            let fast = MoveGen::new(&p, pk);
            prop_assert!(fast.shapes().is_some());
            let mut key = pk.encode(&start).expect("packs");
            for step in walk {
                let cur = pk.decode(key);
                let mut got = Vec::new();
                fast.successors(key, None, &mut got);
                let mut keys: Vec<u64> = got.iter().map(|n| n.key()).collect();
                keys.sort_unstable();
                let mut want = Vec::new();
                for limb in Limb::ALL {
                    for y in 0..h {
                        for x in 0..w {
                            let c = Cell::new(x, y);
                            if c != cur.get(limb)
                                && p.profile.check_move(&p.env, &cur, limb, c).is_ok()
                            {
                                want.push(pk.encode(&cur.with(limb, c)).expect("packs"));
                            }
                        }
                    }
                }
                want.sort_unstable();
                prop_assert_eq!(&keys, &want, "successors of {}", cur);
                if got.is_empty() {
                    break;
                }
                key = got[step as usize % got.len()].key();
            }
        }
    }
}

#[test]
fn wastar_is_seeded_by_the_greedy_plan_the_scenario_configures() {
    // cluttered.ron gives greedy the reference's body path, subgoals and hind-foot measure:
    // the seed of wastar follows them too. Stopped after one expansion, wastar keeps its
    // seed, which must be greedy's plan.
    let mut sc = support::scenario("cluttered.ron");
    let greedy = planner_by_name(&sc.planner)
        .unwrap()
        .solve(&sc.problem(), &Budget::default());
    assert!(greedy.status.is_solved());
    sc.planner.name = "wastar".into();
    let stop = Budget {
        max_expansions: Some(1),
        ..Budget::default()
    };
    let wastar = planner_by_name(&sc.planner)
        .unwrap()
        .solve(&sc.problem(), &stop);
    assert!(
        matches!(wastar.status, Status::SeedKept { .. }),
        "{}",
        wastar.status
    );
    assert_eq!(wastar.body_route, Some(BodyRoute::Given));
    assert_eq!(wastar.body_path, greedy.body_path);
    assert_eq!(wastar.steps, greedy.steps);
}

#[test]
fn a_world_too_large_to_pack_is_its_own_status() {
    // 200 x 200 cells take 16 bits, four feet with a reach of 23 cells 4 x 12 more: over
    // the 61 bits of a packed configuration. A wall 60 cells thick with a corridor one cell
    // high: the body path runs through the corridor, where no stance fits, so the gait gets
    // stuck there.
    let e = env(
        200,
        200,
        &[((70, 0), (130, 100)), ((70, 101), (130, 200))],
        23.0,
    );
    let p = problem(e, stance(40, 100), stance(160, 100));
    for name in ["bfs-tree", "bfs", "iddfs", "astar", "wastar", "hybrid"] {
        let settings = PlannerSettings {
            name: name.into(),
            ..PlannerSettings::default()
        };
        let o = planner_by_name(&settings)
            .unwrap()
            .solve(&p, &Budget::default());
        assert_eq!(o.status.code(), "too_large", "{name}: {}", o.status);
        assert_eq!(
            o.status.to_string(),
            "a 200x200 grid with a reach of 23 cells is too large for the exact searches: \
             its configurations do not fit their 61-bit packing (greedy has no such limit)"
        );
        assert!(o.steps.is_empty(), "{name}");
    }
    // Without a packing greedy-recover has no recovery: stuck is stuck, not a memory limit.
    let greedy = Greedy::default().solve(&p, &Budget::default());
    assert_eq!(greedy.status.code(), "stuck", "{}", greedy.status);
    let recover = GreedyRecover::default().solve(&p, &Budget::default());
    assert_eq!(recover.status.code(), "stuck", "{}", recover.status);
    assert_eq!(recover.stats.recoveries, 0, "no recovery can run");
}

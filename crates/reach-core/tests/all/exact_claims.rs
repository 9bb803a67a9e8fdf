//! Every claim an exact planner prints, checked under both profiles against exact distances
//! from an independent breadth-first search: `optimal` lengths, `bounded` factors, `no plan`
//! (with and without a depth), lower bounds of exhausted budgets. Many small worlds, starts
//! and goals, including worlds where the fewest actions under `strict` move the body twice
//! in a row (so the paper's "never the same part twice" pruning would lose them).

use crate::support::{env, stance, tables};
use reach_core::exact::moves::MoveGen;
use reach_core::exact::packing::Packing;
use reach_core::exact::patterns::{PatternShapes, Tension};
use reach_core::plan::check_plan;
use reach_core::plan::PlanFile;
use reach_core::planner::{
    AStar, Auto, Bfs, BfsTree, Budget, Greedy, HeuristicKind, Hybrid, Iddfs, Outcome, Planner,
    Problem, Quality, Status, WAStar,
};
use reach_core::{Cell, Config, Env, Limb, Profile, ProfileName};
use std::collections::{HashMap, VecDeque};

/// The greedy seed of `wastar` on these small worlds: no inflation.
fn seed() -> Greedy {
    Greedy {
        inflate: 0,
        ..Greedy::default()
    }
}

/// Exact distances from `start` to every configuration within `far` actions (all it can
/// reach when `far` is `u32::MAX`), by a breadth-first search that asks
/// `Profile::check_move` about every candidate move and skips nothing: a foot may go to any
/// cell within reach of the body, the body to any cell within reach of foot1 (a legal move
/// keeps every foot within reach, so nothing legal is left out).
fn distances_from(e: &Env, profile: &Profile, start: Config, far: u32) -> HashMap<Config, u32> {
    let mut d = HashMap::from([(start, 0u32)]);
    let mut queue = VecDeque::from([start]);
    while let Some(c) = queue.pop_front() {
        let dc = d[&c];
        if dc >= far {
            continue;
        }
        for limb in Limb::ALL {
            let around = if limb == Limb::Body {
                c.feet[0]
            } else {
                c.body
            };
            for to in e.cells_within_reach(around) {
                if to == c.get(limb) || profile.check_move(e, &c, limb, to).is_err() {
                    continue;
                }
                let next = c.with(limb, to);
                d.entry(next).or_insert_with(|| {
                    queue.push_back(next);
                    dc + 1
                });
            }
        }
    }
    d
}

/// Checks what `o` claims about the problem whose exact optimum is `optimum` (`None`: no
/// plan exists). Returns a description of the first false claim.
fn false_claim(p: &Problem, name: &str, o: &Outcome, optimum: Option<u32>) -> Option<String> {
    let file = PlanFile::new("claims", p, name, o);
    if let Err(v) = check_plan(&file) {
        return Some(format!("plan fails the checker: {v}"));
    }
    let len = o.steps.len() as f64;
    let reached = file.reached_goal;
    let says = |what: &str| Some(format!("{what}; optimum {optimum:?}, status {}", o.status));
    if let (Some(b), Some(opt)) = (o.lower_bound, optimum) {
        if b > opt {
            return says(&format!("a lower bound of {b}"));
        }
    }
    match (&o.status, optimum) {
        (Status::Solved { .. }, _) if !reached => says("solved but the plan ends off the goal"),
        (Status::Solved { .. }, None) => says("a plan where none exists"),
        (Status::Solved { quality }, Some(opt)) => match quality {
            Quality::Optimal if o.steps.len() != opt as usize => {
                says(&format!("optimal with {} actions", o.steps.len()))
            }
            Quality::Bounded { factor } if len > factor * f64::from(opt) + 1e-9 => {
                says(&format!("within {factor} with {} actions", o.steps.len()))
            }
            _ => None,
        },
        (Status::Infeasible { max_depth: None }, Some(_)) => says("no plan, yet one exists"),
        (Status::Infeasible { max_depth: Some(d) }, Some(opt)) if opt <= *d => {
            says(&format!("no plan within {d}"))
        }
        (
            Status::BudgetExhausted {
                lower_bound: Some(b),
                ..
            },
            Some(opt),
        ) if opt < *b => says(&format!("any plan has at least {b}")),
        (Status::SeedKept { .. }, _) if !reached => says("a kept seed that ends off the goal"),
        (
            Status::SeedKept {
                factor: Some(f), ..
            },
            Some(opt),
        ) if len > f * f64::from(opt) + 1e-9 => says(&format!("seed within {f}")),
        _ => None,
    }
}

/// The planners whose claims are checked, with budgets that keep the tree searches short.
fn planners(optimum: Option<u32>) -> Vec<Box<dyn Planner>> {
    let d = optimum.unwrap_or(3);
    vec![
        Box::new(Bfs),
        Box::new(Iddfs { max_depth: None }),
        Box::new(Iddfs {
            max_depth: Some(d.saturating_sub(1).max(1)),
        }),
        Box::new(BfsTree {
            max_depth: d.min(4),
        }),
        Box::new(BfsTree {
            max_depth: d.saturating_sub(1).clamp(1, 4),
        }),
        Box::new(AStar {
            tables: tables(),
            ..AStar::default()
        }),
        Box::new(AStar {
            heuristic: HeuristicKind::Parts,
            max_depth: None,
            tables: tables(),
        }),
        Box::new(AStar {
            heuristic: HeuristicKind::Patterns,
            max_depth: Some(d.saturating_sub(1)),
            tables: tables(),
        }),
        Box::new(WAStar {
            seed: seed(),
            tables: tables(),
            ..WAStar::default()
        }),
        Box::new(WAStar {
            weight: 3.0,
            seed: seed(),
            tables: tables(),
            ..WAStar::default()
        }),
        Box::new(WAStar {
            weight: 1.0,
            seed: seed(),
            all_pairings: true,
            tables: tables(),
            ..WAStar::default()
        }),
        Box::new(Hybrid {
            inflate: 0,
            tables: tables(),
            ..Hybrid::default()
        }),
        Box::new(Auto {
            inflate: 0,
            ..Auto::default()
        }),
    ]
}

/// Goals for one start: a few reachable configurations at each distance up to `far`
/// (picked by a fixed stride), and the legal configurations given in `unreachable`.
fn goals(d: &HashMap<Config, u32>, far: u32, per: usize) -> Vec<(Config, Option<u32>)> {
    let mut by_dist: Vec<Vec<Config>> = vec![Vec::new(); far as usize + 1];
    for (&c, &k) in d {
        if k >= 1 && k <= far {
            by_dist[k as usize].push(c);
        }
    }
    let mut out = Vec::new();
    for (k, mut cs) in by_dist.into_iter().enumerate() {
        cs.sort();
        let stride = (cs.len() / per).max(1);
        out.extend(
            cs.into_iter()
                .step_by(stride)
                .take(per)
                .map(|c| (c, Some(k as u32))),
        );
    }
    out
}

struct Case {
    name: &'static str,
    env: Env,
    starts: Vec<Config>,
    /// Distances are searched exhaustively up to here (goals lie within it).
    far: u32,
    /// Legal configurations that cannot be reached (the far side of a wall).
    unreachable: Vec<Config>,
}

/// A start and goal in an empty 8x6 world, reach 3.5, where the fewest actions under
/// `strict` are two body moves in a row: the straight translation from (4, 2) to (3, 1)
/// loses tension half-way (the legs no longer span the plane), through (4, 1) it does not.
/// Under `paper` one body move does it. Found by a search over random configurations.
fn two_body_moves() -> (Env, Config, Config) {
    let feet = [(3, 2), (4, 4), (2, 0), (6, 0)].map(|(x, y)| Cell::new(x, y));
    let start = Config::new(feet, Cell::new(4, 2));
    (
        env(8, 6, &[], 3.5),
        start,
        start.with(Limb::Body, Cell::new(3, 1)),
    )
}

fn cases(far: u32) -> Vec<Case> {
    let (e, start, _) = two_body_moves();
    vec![
        Case {
            name: "empty 5x5 r2",
            env: env(5, 5, &[], 2.0),
            starts: vec![stance(1, 1), stance(2, 2)],
            far,
            unreachable: vec![],
        },
        Case {
            name: "6x5 r2 block",
            env: env(6, 5, &[((3, 2), (4, 3))], 2.0),
            starts: vec![stance(1, 1), stance(4, 1)],
            far,
            unreachable: vec![],
        },
        Case {
            name: "6x6 r2.5 corner",
            env: env(6, 6, &[((0, 4), (2, 6))], 2.5),
            starts: vec![stance(1, 1), stance(4, 4)],
            far,
            unreachable: vec![],
        },
        Case {
            name: "9x5 r2 wall",
            env: env(9, 5, &[((4, 0), (5, 5))], 2.0),
            starts: vec![stance(1, 1)],
            far,
            unreachable: vec![stance(7, 2), stance(7, 3)],
        },
        Case {
            name: "8x6 r3.5 two body moves",
            env: e,
            starts: vec![start],
            far: 2,
            unreachable: vec![],
        },
    ]
}

/// Runs every planner on every goal of every case under `profile`; returns the false claims
/// and how many outcomes of each status were checked.
fn check_all(
    profile: ProfileName,
    far: u32,
    per: usize,
) -> (Vec<String>, HashMap<&'static str, usize>) {
    check_all_loaded(profile, far, per, None)
}

/// [`check_all`] with `load` (N) on the body of every case's robot.
fn check_all_loaded(
    profile: ProfileName,
    far: u32,
    per: usize,
    load: Option<[f64; 2]>,
) -> (Vec<String>, HashMap<&'static str, usize>) {
    let budget = Budget {
        max_expansions: Some(20_000),
        ..Budget::default()
    };
    let one_expansion = Budget {
        max_expansions: Some(1),
        ..Budget::default()
    };
    let mut wrong = Vec::new();
    let mut checked = HashMap::new();
    for mut case in cases(far) {
        if load.is_some() {
            let mut robot = *case.env.robot();
            robot.motion.load = load;
            case.env = Env::new(case.env.world().clone(), robot);
        }
        let rules = Profile::new(profile);
        for &start in &case.starts {
            if !rules.is_legal(&case.env, &start) {
                continue;
            }
            let whole = !case.unreachable.is_empty();
            let d = distances_from(
                &case.env,
                &rules,
                start,
                if whole { u32::MAX } else { case.far },
            );
            let mut gs = goals(&d, case.far, per);
            // Every goal that moves the body alone: where one translation is refused, only
            // body moves in a row reach it that fast.
            let mut body_only: Vec<(Config, Option<u32>)> = d
                .iter()
                .filter(|&(c, &k)| k >= 2 && k <= case.far && c.feet == start.feet)
                .map(|(&c, &k)| (c, Some(k)))
                .collect();
            body_only.sort_by_key(|&(c, _)| c);
            gs.extend(body_only);
            for &u in &case.unreachable {
                if rules.is_legal(&case.env, &u) {
                    assert!(!d.contains_key(&u), "{}: {u} is reachable", case.name);
                    gs.push((u, None));
                }
            }
            for (goal, optimum) in gs {
                let p = Problem::new(case.env.clone(), Profile::new(profile), start, goal);
                // Weighted A* stopped at once: whatever it keeps (its greedy seed) and the
                // bound it states are checked too.
                let seeded: Box<dyn Planner> = Box::new(WAStar {
                    seed: seed(),
                    tables: tables(),
                    ..WAStar::default()
                });
                let runs = planners(optimum)
                    .into_iter()
                    .map(|pl| (pl, budget))
                    .chain([(seeded, one_expansion)]);
                for (planner, budget) in runs {
                    let o = planner.solve(&p, &budget);
                    *checked.entry(o.status.code()).or_insert(0) += 1;
                    if let Some(why) = false_claim(&p, planner.name(), &o, optimum) {
                        wrong.push(format!(
                            "{profile} {} {start} -> {goal}: {}: {why}",
                            case.name,
                            planner.name()
                        ));
                    }
                }
            }
        }
    }
    (wrong, checked)
}

/// Asserts that no claim was false and that each status was checked at least as often as
/// `at_least` says (so the worlds keep exercising every kind of claim).
fn assert_all_hold(
    (wrong, checked): (Vec<String>, HashMap<&'static str, usize>),
    at_least: [(&str, usize); 4],
) {
    assert!(
        wrong.is_empty(),
        "{} false claims:\n{}",
        wrong.len(),
        wrong.join("\n")
    );
    for (code, n) in at_least {
        assert!(checked.get(code) >= Some(&n), "{checked:?}");
    }
}

/// The least counts per status under `strict` (with or without a load).
const STRICT_AT_LEAST: [(&str, usize); 4] = [
    ("optimal", 500),
    ("bounded", 1),
    ("infeasible", 150),
    ("budget_exhausted", 10),
];

#[test]
fn every_claim_holds_under_paper() {
    assert_all_hold(
        check_all(ProfileName::Paper, 5, 3),
        [
            ("optimal", 500),
            ("bounded", 5),
            ("infeasible", 200),
            ("budget_exhausted", 30),
        ],
    );
}

#[test]
fn every_claim_holds_under_strict() {
    assert_all_hold(check_all(ProfileName::Strict, 4, 3), STRICT_AT_LEAST);
}

/// Under the Mars load the Stanford group uses (38.6 N on the body, 30 N booms) the strict
/// rules hold the load instead of demanding force closure, and the pattern tables keep
/// their completions to it (`Tension::Load`): every claim still holds.
#[test]
fn every_claim_holds_under_strict_with_a_mars_load() {
    let load = Some([0.0, -38.6]);
    assert_all_hold(
        check_all_loaded(ProfileName::Strict, 4, 3, load),
        STRICT_AT_LEAST,
    );
}

/// The pattern tables take the tension rule of the problem's profile: `strict` allows
/// configurations `paper` refuses (and the reverse), so the paper's box rule is never used
/// for it; its tables keep positive spanning, or under a load the load held (admissible:
/// see `docs/search.md` and the exhaustive checks in `tests/all/exact.rs` and
/// `exact/patterns/mod.rs`).
#[test]
fn pattern_tables_take_the_profiles_tension_rule() {
    let e = env(6, 6, &[], 2.0);
    for (profile, rule) in [
        (Profile::paper(), Tension::Box),
        (Profile::strict(), Tension::Spanning),
    ] {
        let p = Problem::new(e.clone(), profile, stance(2, 2), stance(3, 3));
        let moves = MoveGen::new(&p, Packing::new(&p.env).unwrap());
        assert_eq!(PatternShapes::new(&moves).map(|s| s.tension()), Some(rule));
    }
    // Under a load: the load held, not force closure (a body hanging below its feet holds a
    // downward load with every boom pulling up, which positive spanning would refuse).
    let mut robot = *e.robot();
    robot.motion.load = Some([0.0, -38.6]);
    let loaded = Env::new(e.world().clone(), robot);
    let p = Problem::new(loaded, Profile::strict(), stance(2, 2), stance(3, 3));
    let moves = MoveGen::new(&p, Packing::new(&p.env).unwrap());
    let tension = PatternShapes::new(&moves).map(|s| s.tension());
    assert!(matches!(tension, Some(Tension::Load(_))), "{tension:?}");
}

/// The pinned world: under `strict` two body moves in a row are the only plan of two
/// actions, and every exact planner must find it (and say optimal) or say nothing false.
#[test]
fn strict_optimum_with_two_body_moves_in_a_row_is_found() {
    let (e, start, goal) = two_body_moves();
    let strict = Profile::strict();
    assert!(strict
        .check_move(&e, &start, Limb::Body, goal.body)
        .is_err());
    let via = start.with(Limb::Body, Cell::new(4, 1));
    assert!(strict.check_move(&e, &start, Limb::Body, via.body).is_ok());
    assert!(strict.check_move(&e, &via, Limb::Body, goal.body).is_ok());
    assert!(Profile::paper()
        .check_move(&e, &start, Limb::Body, goal.body)
        .is_ok());
    let p = Problem::new(e, strict, start, goal);
    let exact: Vec<Box<dyn Planner>> = vec![
        Box::new(Bfs),
        Box::new(Iddfs { max_depth: None }),
        Box::new(BfsTree { max_depth: 2 }),
        Box::new(AStar::default()),
    ];
    for planner in exact {
        let o = planner.solve(&p, &Budget::default());
        assert_eq!(
            o.status,
            Status::Solved {
                quality: Quality::Optimal
            },
            "{}",
            planner.name()
        );
        let limbs: Vec<Limb> = o.steps.iter().map(|s| s.limb).collect();
        assert_eq!(limbs, [Limb::Body, Limb::Body], "{}", planner.name());
        assert!(check_plan(&PlanFile::new("claims", &p, planner.name(), &o)).is_ok());
    }
}

//! Every registered planner on random small worlds: whatever it returns passes the
//! independent checker, the same input gives the same plan, byte for byte, and a status
//! that claims a plan tells the truth.
//!
//! The goal is a few random legal actions away from the start, so a plan of at most that
//! many actions exists and every exact planner, even the tree searches, must find one
//! within its budget: a plan that claims success (`optimal`, `bounded`, `feasible`) must
//! reach the goal, the optimal planners must agree on its length (and it can be no longer
//! than the walk), and a bounded plan must keep its bound.

use proptest::prelude::*;
use reach_core::plan::check_plan;
use reach_core::plan::{PlanEncoding, PlanFile};
use reach_core::planner::{
    planner_with_tables, Budget, PlannerSettings, Quality, Status, TableCache, PLANNER_NAMES,
};
use reach_core::scenario::Scenario;
use reach_core::{Cell, Config, Env, Limb, Profile, ProfileName, Rect, RenderSettings};
use reach_core::{Robot, Stance, World};

/// The planners that search the whole configuration space (the others follow a guide).
const EXACT: &[&str] = &["bfs-tree", "bfs", "iddfs", "astar", "wastar", "hybrid"];

/// Most actions between start and goal: the tree searches (`bfs-tree`, `iddfs`) grow with
/// the branching factor to this power, and the branching factor with the reach, so a
/// reach of 5 cells gets one action fewer.
const MAX_WALK: usize = 4;

/// Enough for every exact planner on these worlds, with a wide margin: over 600 cases the
/// most any of them expanded was 2,853 (`iddfs`; `bfs-tree` 2,819, `bfs` 2,747, `astar`,
/// `wastar` and `hybrid` at most 5).
const EXACT_EXPANSIONS: u64 = 100_000;

/// A world of 5 to 9 cells a side with at most two small obstacles.
fn world() -> impl Strategy<Value = World> {
    (
        5i32..10,
        5i32..10,
        prop::collection::vec((0i32..7, 0i32..7, 1i32..3, 1i32..3), 0..3),
    )
        .prop_map(|(w, h, obs)| {
            let obstacles = obs
                .into_iter()
                .map(|(x, y, dx, dy)| {
                    let (x, y) = (x % (w - 1), y % (h - 1));
                    Rect::new(Cell::new(x, y), Cell::new((x + dx).min(w), (y + dy).min(h)))
                })
                .collect();
            World {
                width: w,
                height: h,
                obstacles,
                anchors: None,
                stations: Vec::new(),
                grasp: None,
            }
        })
}

/// Body cells whose default stance is legal in the world.
fn legal_bodies(env: &Env, profile: &Profile) -> Vec<Cell> {
    let world = env.world();
    (0..world.width)
        .flat_map(|x| (0..world.height).map(move |y| Cell::new(x, y)))
        .filter(|&b| profile.is_legal(env, &Config::default_stance(b)))
        .collect()
}

/// Every legal action from `cfg`: a part moved to another cell of the grid, judged by the
/// profile's state and motion rules.
fn legal_moves(env: &Env, profile: &Profile, cfg: &Config) -> Vec<Config> {
    let world = env.world();
    let cells: Vec<Cell> = (0..world.width)
        .flat_map(|x| (0..world.height).map(move |y| Cell::new(x, y)))
        .collect();
    Limb::ALL
        .iter()
        .flat_map(|&limb| cells.iter().map(move |&to| (limb, to)))
        .filter(|&(limb, to)| to != cfg.get(limb))
        .filter(|&(limb, to)| profile.check_move(env, cfg, limb, to).is_ok())
        .map(|(limb, to)| cfg.with(limb, to))
        .collect()
}

/// The configuration a walk of legal actions reaches from `start` (each step picks one of
/// the legal actions; a walk stops early where none is left) and its number of actions.
fn walk(
    env: &Env,
    profile: &Profile,
    start: Config,
    picks: &[prop::sample::Index],
) -> (Config, usize) {
    let mut cfg = start;
    let mut taken = 0;
    for pick in picks {
        let next = legal_moves(env, profile, &cfg);
        if next.is_empty() {
            break;
        }
        cfg = *pick.get(&next);
        taken += 1;
    }
    (cfg, taken)
}

fn scenario(
    world: World,
    robot: Robot,
    start: Cell,
    goal: Config,
    planner: &str,
    profile: ProfileName,
) -> Scenario {
    Scenario {
        name: "prop".into(),
        start: Stance {
            body: start,
            feet: None,
        },
        goal: Stance {
            body: goal.body,
            feet: Some(goal.feet),
        },
        world,
        robot,
        constraints: profile,
        planner: PlannerSettings {
            name: planner.into(),
            inflate: 0,
            ..PlannerSettings::default()
        },
        render: RenderSettings::default(),
    }
}

/// Whether the status claims that the plan reaches the goal.
fn claims_success(status: &Status) -> bool {
    matches!(status.code(), "optimal" | "bounded" | "feasible")
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 128, ..ProptestConfig::default() })]

    #[test]
    fn every_planner_returns_checkable_deterministic_truthful_plans(
        world in world(),
        reach in prop::sample::select(vec![2.0, 3.0, 5.0]),
        s in any::<prop::sample::Index>(),
        picks in prop::collection::vec(any::<prop::sample::Index>(), 0..=MAX_WALK),
        profile in prop::sample::select(ProfileName::ALL.to_vec()),
    ) {
        let robot = Robot::new(reach);
        let env = Env::new(world.clone(), robot);
        let rules = Profile::new(profile);
        let bodies = legal_bodies(&env, &rules);
        prop_assume!(!bodies.is_empty());
        let start = *s.get(&bodies);
        let picks = &picks[..picks.len().min(if reach < 5.0 { MAX_WALK } else { MAX_WALK - 1 })];
        let (goal, walked) = walk(&env, &rules, Config::default_stance(start), picks);
        let tables = TableCache::new();
        // (planner, actions) of every plan that claims to be optimal.
        let mut optimal: Vec<(&str, usize)> = Vec::new();
        let mut bounded: Vec<(&str, usize, f64)> = Vec::new();
        for name in PLANNER_NAMES {
            let sc = scenario(world.clone(), robot, start, goal, name, profile);
            prop_assert!(sc.validate("prop").is_ok(), "{}: {:?}", name, sc.validate("prop"));
            let planner = planner_with_tables(&sc.planner, &tables).unwrap();
            let exact = EXACT.contains(name);
            // The greedy planners' nodes are cheap gait steps; the exact planners expand
            // every legal move of every part.
            let expansions = if exact { EXACT_EXPANSIONS } else { 3_000 };
            let budget = Budget {
                max_expansions: Some(expansions),
                max_seconds: None,
                max_memory_mb: Some(256),
            };
            let run = || {
                let o = planner.solve(&sc.problem(), &budget);
                let mut f = PlanFile::from_outcome(&sc, planner.name(), &o);
                f.stats.seconds = 0.0;
                (o.status, f)
            };
            let ((status, a), (_, b)) = (run(), run());
            let report = match check_plan(&a) {
                Ok(r) => r,
                Err(v) => panic!("{name}: invalid plan: {v}"),
            };
            prop_assert_eq!(
                a.to_string(PlanEncoding::Json),
                b.to_string(PlanEncoding::Json),
                "{} not deterministic", name
            );
            if exact {
                // A plan of `walked` actions exists: an exact planner must find one.
                prop_assert!(
                    claims_success(&status),
                    "{}: {} ({} expansions) on a goal {} actions away",
                    name, status, a.stats.expanded, walked
                );
            }
            if claims_success(&status) {
                prop_assert!(
                    report.reached_goal,
                    "{}: says {} but its {} actions end at {}, not the goal {}",
                    name, status.code(), report.steps,
                    a.configurations().last().unwrap(), goal
                );
            }
            match status {
                Status::Solved { quality: Quality::Optimal } => optimal.push((name, report.steps)),
                Status::Solved { quality: Quality::Bounded { factor } } => {
                    bounded.push((name, report.steps, factor))
                }
                _ => {}
            }
        }
        if let Some(&(first, len)) = optimal.first() {
            prop_assert!(len <= walked, "{}: {} actions, but a walk of {} reaches the goal", first, len, walked);
            for &(other, l) in &optimal {
                prop_assert_eq!(l, len, "optimal plans differ: {} has {}, {} has {}", first, len, other, l);
            }
            for &(name, l, factor) in &bounded {
                prop_assert!(
                    l as f64 <= factor * len as f64 + 1e-9,
                    "{}: {} actions, more than {} x the optimal {}", name, l, factor, len
                );
            }
        }
    }
}

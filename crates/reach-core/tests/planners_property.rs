//! Every registered planner on random small worlds: whatever it returns passes the
//! independent checker, and the same input gives the same plan, byte for byte.

use proptest::prelude::*;
use reach_core::plan::check_plan;
use reach_core::plan::{PlanEncoding, PlanFile};
use reach_core::planner::{planner_by_name, Budget, PlannerSettings, PLANNER_NAMES};
use reach_core::scenario::Scenario;
use reach_core::Stance;
use reach_core::{Cell, ProfileName, Rect, RenderSettings, Robot, World};

fn world() -> impl Strategy<Value = World> {
    (
        6i32..14,
        6i32..14,
        prop::collection::vec((0i32..12, 0i32..12, 1i32..4, 1i32..4), 0..3),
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
            }
        })
}

/// Body cells whose default stance is legal in the world.
fn legal_bodies(world: &World, reach: f64, profile: ProfileName) -> Vec<Cell> {
    let env = reach_core::Env::new(world.clone(), Robot::new(reach));
    let p = reach_core::Profile::new(profile);
    (0..world.width)
        .flat_map(|x| (0..world.height).map(move |y| Cell::new(x, y)))
        .filter(|&b| p.is_legal(&env, &reach_core::Config::default_stance(b)))
        .collect()
}

fn scenario(
    world: World,
    reach: f64,
    s: Cell,
    g: Cell,
    planner: &str,
    profile: ProfileName,
) -> Scenario {
    Scenario {
        name: "prop".into(),
        start: Stance {
            body: s,
            feet: None,
        },
        goal: Stance {
            body: g,
            feet: None,
        },
        world,
        robot: Robot::new(reach),
        constraints: profile,
        planner: PlannerSettings {
            name: planner.into(),
            inflate: 0,
            ..PlannerSettings::default()
        },
        render: RenderSettings::default(),
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn every_planner_returns_checkable_deterministic_plans(
        world in world(),
        reach in prop::sample::select(vec![2.0, 3.0, 5.0]),
        s in any::<prop::sample::Index>(),
        g in any::<prop::sample::Index>(),
        profile in prop::sample::select(ProfileName::ALL.to_vec()),
    ) {
        let bodies = legal_bodies(&world, reach, profile);
        prop_assume!(!bodies.is_empty());
        let (s, g) = (*s.get(&bodies), *g.get(&bodies));
        for name in PLANNER_NAMES {
            let sc = scenario(world.clone(), reach, s, g, name, profile);
            if sc.validate("prop").is_err() {
                continue; // illegal start or goal: the scenario loader refuses it
            }
            let planner = planner_by_name(&sc.planner).unwrap();
            // The exact planners expand far costlier nodes (every legal move of every part),
            // and debug builds are slow: a smaller budget keeps the suite quick.
            let expansions = if name.starts_with("greedy") { 3_000 } else { 100 };
            let budget = Budget { max_expansions: Some(expansions), max_seconds: None, max_memory_mb: Some(256) };
            let run = || {
                let o = planner.solve(&sc.problem(), &budget);
                let mut f = PlanFile::from_outcome(&sc, planner.name(), &o);
                f.stats.seconds = 0.0;
                f
            };
            let (a, b) = (run(), run());
            if let Err(v) = check_plan(&a) {
                panic!("{name}: invalid plan: {v}");
            }
            prop_assert_eq!(a.to_string(PlanEncoding::Json), b.to_string(PlanEncoding::Json), "{} not deterministic", name);
        }
    }
}

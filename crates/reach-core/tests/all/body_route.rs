//! The body path falls back to less inflation and then to the cells the body can stand on,
//! says which it used, and "no body path" only where no plan exists.

use reach_bench::generate::{generate, GenSettings};
use reach_bench::rng::SplitMix64;
use reach_core::guide::{body_path, route_body, BodyMoves, BodyRoute};
use reach_core::plan::check_plan;
use reach_core::plan::PlanFile;
use reach_core::planner::{
    planner_by_name, AStar, Bfs, Budget, Greedy, GreedyRecover, Hybrid, Outcome, Planner,
    PlannerSettings, Status,
};
use reach_core::scenario::Scenario;
use reach_core::Stance;
use reach_core::World;
use reach_core::{Cell, Config, Env, Limb, Profile, ProfileName, Rect, RenderSettings, Robot};

/// The planners that follow a body path.
fn body_path_planners(inflate: u32) -> Vec<Box<dyn Planner>> {
    vec![
        Box::new(Greedy {
            inflate,
            ..Greedy::default()
        }),
        Box::new(GreedyRecover {
            inflate,
            ..GreedyRecover::default()
        }),
        Box::new(Hybrid {
            inflate,
            ..Hybrid::default()
        }),
    ]
}

fn scenario(world: World, reach: f64, profile: ProfileName, start: Cell, goal: Cell) -> Scenario {
    Scenario {
        name: "t".into(),
        world,
        robot: Robot::new(reach),
        start: Stance {
            body: start,
            feet: None,
        },
        goal: Stance {
            body: goal,
            feet: None,
        },
        constraints: profile,
        planner: PlannerSettings::default(),
        render: RenderSettings::default(),
    }
}

fn checked(sc: &Scenario, planner: &dyn Planner, o: &Outcome) {
    let plan = PlanFile::from_outcome(sc, planner.name(), o);
    let report = check_plan(&plan).unwrap_or_else(|v| panic!("{}: {v}", planner.name()));
    assert_eq!(
        report.reached_goal,
        o.status.is_solved(),
        "{}",
        planner.name()
    );
}

#[test]
fn the_mirror_image_of_empty10_is_planned_not_refused() {
    // Body (8, 1) to (1, 8) with inflate 2: start and goal lie in the grown border, so the
    // reference's rule has no path; astar proves a plan exists.
    let sc = scenario(
        World::empty(10, 10),
        5.0,
        ProfileName::Paper,
        Cell::new(8, 1),
        Cell::new(1, 8),
    );
    let p = sc.problem();
    assert!(body_path(&p.env, p.start.body, p.goal.body, 2).is_none());
    assert!(body_path(&p.env, p.start.body, p.goal.body, 1).is_none());
    assert!(AStar::default()
        .solve(&p, &Budget::default())
        .status
        .is_solved());
    for planner in body_path_planners(2) {
        let o = planner.solve(&p, &Budget::default());
        assert_eq!(
            o.body_route,
            Some(BodyRoute::Inflated(0)),
            "{}",
            planner.name()
        );
        assert!(o.status.is_solved(), "{}: {}", planner.name(), o.status);
        checked(&sc, planner.as_ref(), &o);
    }
}

#[test]
fn random_maps_that_inflation_refused_get_a_body_path() {
    // Fresh seeds, without the generator's route check: many starts or goals lie within 2
    // cells of the border or an obstacle. None is refused now; each map says which level
    // its path came from, and every plan, partial or not, checks.
    let settings = GenSettings {
        routable: false,
        ..GenSettings::default()
    };
    let mut refused_before = 0;
    let mut levels = std::collections::BTreeMap::new();
    for seed in 91_000..91_030 {
        let sc = generate(&settings, seed).expect("generates");
        let p = sc.problem();
        if body_path(&p.env, p.start.body, p.goal.body, 2).is_some() {
            continue;
        }
        refused_before += 1;
        for planner in [
            Box::new(Greedy::default()) as Box<dyn Planner>,
            Box::new(GreedyRecover::default()),
        ] {
            let o = planner.solve(&p, &Budget::default());
            assert_ne!(
                o.status,
                Status::NoBodyPath,
                "seed {seed} {}",
                planner.name()
            );
            let route = o.body_route.expect("a route");
            assert_ne!(route, BodyRoute::Inflated(2), "seed {seed}");
            *levels.entry(route.to_string()).or_insert(0) += 1;
            checked(&sc, planner.as_ref(), &o);
        }
    }
    // Measured on these seeds (pinned so the test keeps meaning something).
    assert_eq!(refused_before, 24, "{levels:?}");
}

/// A `width x 7` world with a wall of blocked columns `x0..x1` over its whole height.
fn walled(width: i32, x0: i32, x1: i32) -> World {
    World {
        width,
        height: 7,
        obstacles: vec![Rect::new(Cell::new(x0, 0), Cell::new(x1, 7))],
        anchors: None,
        stations: Vec::new(),
        grasp: None,
    }
}

#[test]
fn under_paper_the_body_path_jumps_a_wall_one_body_move_can_jump() {
    // Reach 3 under the bounding-box rule: a body move changes x by at most 2, so it can
    // pass one blocked column, and a plan exists (astar finds it).
    let sc = scenario(
        walled(8, 3, 4),
        3.0,
        ProfileName::Paper,
        Cell::new(1, 3),
        Cell::new(6, 3),
    );
    let p = sc.problem();
    let moves = BodyMoves::of(&p.profile, p.env.robot().reach_cells());
    assert_eq!(moves.max_jump, 1);
    let routed = route_body(&p.env, &p.profile, p.start.body, p.goal.body, 2).expect("route");
    assert_eq!(routed.route, BodyRoute::Hops);
    // The cells passed over are not on the path: it hops from x = 2 to x = 4.
    assert!(routed.path.iter().all(|&c| !p.env.blocked(c)));
    assert!(routed.path.windows(2).any(|w| w[0].linf(w[1]) == 2));
    assert!(AStar::default()
        .solve(&p, &Budget::default())
        .status
        .is_solved());
    for planner in body_path_planners(2) {
        let o = planner.solve(&p, &Budget::default());
        assert_eq!(o.body_route, Some(BodyRoute::Hops), "{}", planner.name());
        checked(&sc, planner.as_ref(), &o);
    }
}

#[test]
fn no_body_path_only_where_no_plan_exists() {
    // Two blocked columns are more than a reach-3 body move can jump under `paper`; one is
    // already a wall under `strict`, where the body translates through free space. In both
    // cases breadth-first search proves that no plan exists.
    for (world, profile) in [
        (walled(9, 3, 5), ProfileName::Paper),
        (walled(8, 3, 4), ProfileName::Strict),
    ] {
        let goal = Cell::new(world.width - 2, 3);
        let sc = scenario(world, 3.0, profile, Cell::new(1, 3), goal);
        let p = sc.problem();
        assert!(
            route_body(&p.env, &p.profile, p.start.body, p.goal.body, 2).is_none(),
            "{profile}"
        );
        for planner in body_path_planners(2) {
            let o = planner.solve(&p, &Budget::default());
            assert_eq!(o.status, Status::NoBodyPath, "{profile} {}", planner.name());
        }
        assert_eq!(
            Bfs.solve(&p, &Budget::default()).status,
            Status::Infeasible { max_depth: None },
            "{profile}"
        );
    }
}

#[test]
fn a_goal_just_above_an_obstacle_routes_over_cells() {
    // The reference routes a cell as its lower-left corner point, so the row just above an
    // obstacle is closed even at inflate 0, though the body may stand there.
    let world = World {
        width: 12,
        height: 12,
        obstacles: vec![Rect::new(Cell::new(5, 0), Cell::new(7, 3))],
        anchors: None,
        stations: Vec::new(),
        grasp: None,
    };
    let mut sc = scenario(
        world,
        5.0,
        ProfileName::Paper,
        Cell::new(6, 9),
        Cell::new(6, 3),
    );
    sc.goal.feet = Some([(5, 4), (7, 4), (4, 2), (7, 2)].map(Cell::from));
    sc.validate("t").expect("a legal goal");
    let p = sc.problem();
    assert!(body_path(&p.env, p.start.body, p.goal.body, 0).is_none());
    let routed = route_body(&p.env, &p.profile, p.start.body, p.goal.body, 2).expect("route");
    assert_eq!(routed.route, BodyRoute::Cells);
    // The greedy gait follows the body route (auto, the default, need not).
    sc.planner.name = "greedy".into();
    let planner = planner_by_name(&sc.planner).unwrap();
    let o = planner.solve(&p, &Budget::default());
    assert_eq!(o.body_route, Some(BodyRoute::Cells));
    assert_ne!(o.status, Status::NoBodyPath);
    checked(&sc, planner.as_ref(), &o);
}

#[test]
fn a_paper_body_move_changes_each_coordinate_by_less_than_the_reach() {
    // The bound the `hops` level rests on, sampled: random legal configurations around a
    // body, every legal body move from them.
    let env = Env::new(World::empty(16, 16), Robot::new(4.0));
    let profile = Profile::new(ProfileName::Paper);
    let bound = i64::from(BodyMoves::of(&profile, 4).max_jump) + 1;
    assert_eq!(bound, 3);
    let mut rng = SplitMix64::new(7);
    let body = Cell::new(8, 8);
    let near: Vec<Cell> = env
        .cells_within_reach(body)
        .filter(|&c| c != body)
        .collect();
    let (mut legal, mut moves, mut longest) = (0, 0, 0);
    while legal < 300 {
        let pick = |rng: &mut SplitMix64| near[rng.range(0, near.len() as i64 - 1) as usize];
        let cfg = Config::new(
            [
                pick(&mut rng),
                pick(&mut rng),
                pick(&mut rng),
                pick(&mut rng),
            ],
            body,
        );
        if !profile.is_legal(&env, &cfg) {
            continue;
        }
        legal += 1;
        for to in env.cells_within_reach(cfg.feet[0]) {
            if to != body && profile.check_move(&env, &cfg, Limb::Body, to).is_ok() {
                moves += 1;
                longest = longest.max(to.linf(body));
                assert!(to.linf(body) <= bound, "{cfg} -> {to}");
            }
        }
    }
    assert!(
        moves > 300 && longest == bound,
        "{moves} moves, longest {longest}"
    );
}

#[test]
fn the_time_budget_stops_the_body_path_search() {
    // A wall no move crosses on a large grid: deciding it takes the searches through every
    // level; with no time left the planners say the budget ran out, not "no body path".
    let world = World {
        width: 300,
        height: 300,
        obstacles: vec![Rect::new(Cell::new(150, 0), Cell::new(160, 300))],
        anchors: None,
        stations: Vec::new(),
        grasp: None,
    };
    let sc = scenario(
        world,
        5.0,
        ProfileName::Paper,
        Cell::new(5, 5),
        Cell::new(290, 290),
    );
    let p = sc.problem();
    let stopped = reach_core::guide::route_body_within(
        &p.env,
        &p.profile,
        p.start.body,
        p.goal.body,
        2,
        &|| true,
    );
    assert_eq!(stopped, Err(reach_core::guide::Stopped));
    let budget = Budget {
        max_seconds: Some(1e-9),
        ..Budget::default()
    };
    for planner in body_path_planners(2) {
        let o = planner.solve(&p, &budget);
        assert!(
            matches!(o.status, Status::BudgetExhausted { .. }),
            "{}: {}",
            planner.name(),
            o.status
        );
    }
}

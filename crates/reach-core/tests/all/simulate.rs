//! The simulator: the slip rate of a grasp matches its strength distribution (Monte Carlo,
//! within three standard errors); weaker grasps never raise the success rate on the same
//! seeds; the same seed gives the same trials.

use reach_core::planner::{planner_by_name, Budget, PlannerSettings};
use reach_core::simulate::{
    normal_cdf, planned_loads, trials_csv, Replan, Settings, Simulator, Strength, Summary,
};
use reach_core::{PlanFile, Scenario};

// Under a downward load the three gripping booms of a foot move carry a few newtons.
const LOADED: &str = r#"Scenario(
    name: "loaded",
    world: (width: 14, height: 8),
    robot: (max_reach: 4.0, load: (0.0, -3.0)),
    start: (body: (3, 4)),
    goal: (body: (10, 4)),
)"#;

fn plan(sc: &Scenario) -> PlanFile {
    let astar = planner_by_name(&PlannerSettings {
        name: "astar".into(),
        ..PlannerSettings::default()
    })
    .unwrap();
    let o = astar.solve(&sc.problem(), &Budget::default());
    assert!(o.status.reaches_goal());
    PlanFile::from_outcome(sc, "astar", &o)
}

fn settings(trials: u32, mean: f64, sd: f64) -> Settings {
    Settings {
        trials,
        seed: 11,
        replan: Replan::Never,
        max_replans: 0,
        strength: Some(Strength { mean, sd }),
    }
}

#[test]
fn the_slip_rate_of_one_action_matches_the_strength_distribution() {
    let sc = Scenario::from_ron(LOADED, "loaded").unwrap();
    let mut one = plan(&sc);
    // The first action alone: three (or four) grasps loaded, each slipping with
    // probability Phi((tension - mean) / sd).
    one.steps.truncate(1);
    one.goal = one.steps[0].state;
    one.reached_goal = true;
    let traj = one.trajectory().unwrap();
    let (load, held) = planned_loads(&traj)[0];
    assert!(held);
    let moving = one.steps[0].limb.foot_index();
    let top = (0..4)
        .filter(|&i| Some(i) != moving)
        .map(|i| load[i])
        .fold(0.0, f64::max);
    assert!(top > 0.5, "the load is felt: {load:?}");
    let (mean, sd) = (top * 1.1, top * 0.2);
    let expected: f64 = (0..4)
        .filter(|&i| Some(i) != moving)
        .map(|i| 1.0 - normal_cdf((load[i] - mean) / sd))
        .product();
    let n = 20_000;
    let s = settings(n, mean, sd);
    let trials = Simulator::new(&one, &s).unwrap().run();
    let rate = Summary::of(&trials).success_rate;
    let se = (expected * (1.0 - expected) / f64::from(n)).sqrt();
    assert!(
        (rate - expected).abs() <= 3.0 * se,
        "success {rate}, expected {expected} +- {se}"
    );
    assert!(expected > 0.05 && expected < 0.95, "{expected}");
}

#[test]
fn weaker_grasps_never_raise_the_success_rate_on_the_same_seeds() {
    let sc = Scenario::from_ron(LOADED, "loaded").unwrap();
    let p = plan(&sc);
    let traj = p.trajectory().unwrap();
    let top = planned_loads(&traj)
        .iter()
        .flat_map(|(l, _)| *l)
        .fold(0.0, f64::max);
    let mut last: Option<Vec<bool>> = None;
    for factor in [2.0, 1.5, 1.2, 1.0, 0.8] {
        let s = settings(2_000, top * factor, top * 0.2);
        let wins: Vec<bool> = Simulator::new(&p, &s)
            .unwrap()
            .run()
            .iter()
            .map(|t| t.success)
            .collect();
        if let Some(stronger) = &last {
            for (k, (&w, &st)) in wins.iter().zip(stronger).enumerate() {
                assert!(!w || st, "trial {k} succeeds with weaker grasps only");
            }
        }
        last = Some(wins);
    }
}

#[test]
fn the_same_seed_gives_the_same_trials_and_re_plans_recover() {
    let sc = Scenario::from_ron(LOADED, "loaded").unwrap();
    let p = plan(&sc);
    let traj = p.trajectory().unwrap();
    let top = planned_loads(&traj)
        .iter()
        .flat_map(|(l, _)| *l)
        .fold(0.0, f64::max);
    let s = Settings {
        replan: Replan::Planner {
            settings: PlannerSettings {
                name: "astar".into(),
                ..PlannerSettings::default()
            },
            budget: Budget {
                max_expansions: Some(100_000),
                ..Budget::default()
            },
        },
        max_replans: 5,
        ..settings(300, top * 1.3, top * 0.2)
    };
    let a = Simulator::new(&p, &s).unwrap().run();
    let b = Simulator::new(&p, &s).unwrap().run();
    assert_eq!(trials_csv(&a), trials_csv(&b));
    let never = Simulator::new(
        &p,
        &Settings {
            replan: Replan::Never,
            ..s.clone()
        },
    )
    .unwrap()
    .run();
    let (with, without) = (Summary::of(&a), Summary::of(&never));
    assert!(with.slips > 0 && with.replans > 0, "{with:?}");
    assert!(
        with.success_rate >= without.success_rate,
        "{with:?} vs {without:?}"
    );
    // Every executed trial is a legal plan in the world that lost its slipped anchors.
    for t in a.iter().filter(|t| t.success) {
        assert_eq!(t.steps.last().unwrap().state, p.goal);
    }
}

//! The plan library: every answer checked by the independent checker and against
//! exhaustive search (`bfs`) on small worlds; damaged files refused; another world, robot or
//! profile refused; an update equal to a rebuild.

use reach_core::library::{Library, LibraryError};
use reach_core::planner::{planner_by_name, Budget, PlannerSettings, TableCache};
use reach_core::{check_plan, PlanFile, Problem, Rect, Scenario};

const SMALL: &str = r#"Scenario(
    name: "three-stations",
    world: (
        width: 12, height: 7,
        obstacles: [(min: (5, 0), max: (7, 2))],
        stations: [
            (name: "a", body: (2, 3)),
            (name: "b", body: (9, 3)),
            (name: "c", body: (5, 4)),
        ],
    ),
    robot: (max_reach: 3.0),
    start: (body: (2, 3)),
    goal: (body: (9, 3)),
)"#;

fn small() -> Scenario {
    Scenario::from_ron(SMALL, "small").unwrap()
}

fn build(sc: &Scenario) -> Library {
    Library::build(sc, Budget::default(), &TableCache::new())
        .unwrap()
        .0
}

/// The fewest actions by breadth-first search over every configuration.
fn bfs_len(sc: &Scenario, problem: &Problem) -> Option<usize> {
    let _ = sc;
    let bfs = planner_by_name(&PlannerSettings {
        name: "bfs".into(),
        ..PlannerSettings::default()
    })
    .unwrap();
    let o = bfs.solve(problem, &Budget::default());
    o.status.reaches_goal().then_some(o.steps.len())
}

fn checked(sc: &Scenario, problem: &Problem, o: &reach_core::Outcome) {
    let plan = PlanFile::new(&sc.name, problem, "library", o);
    let report = check_plan(&plan).expect("the checker accepts the library's plan");
    assert!(report.reached_goal);
}

#[test]
fn station_answers_are_optimal_and_checked() {
    let sc = small();
    let lib = build(&sc);
    assert_eq!(lib.entries.len(), 6);
    let tables = TableCache::new();
    for a in &sc.world.stations {
        for b in &sc.world.stations {
            if a == b {
                continue;
            }
            let mut p = sc.problem();
            p.start = a.config();
            p.goal = b.config();
            let ans = lib.answer(&p, Budget::default(), &tables).unwrap().unwrap();
            assert_eq!(ans.via, None);
            checked(&sc, &p, &ans.outcome);
            let best = bfs_len(&sc, &p).unwrap();
            assert_eq!(ans.outcome.steps.len(), best, "{} -> {}", a.name, b.name);
            assert_eq!(ans.outcome.lower_bound, Some(best as u32));
        }
    }
}

#[test]
fn answers_from_other_configurations_state_a_true_bound() {
    let sc = small();
    let lib = build(&sc);
    let tables = TableCache::new();
    for body in [(3, 3), (4, 4), (8, 4), (1, 4)] {
        let mut p = sc.problem();
        p.start = reach_core::Config::default_stance(reach_core::Cell::new(body.0, body.1));
        p.goal = sc.world.stations[1].config();
        if p.validate().is_err() {
            continue;
        }
        let ans = lib.answer(&p, Budget::default(), &tables).unwrap().unwrap();
        checked(&sc, &p, &ans.outcome);
        let best = bfs_len(&sc, &p).unwrap();
        let lb = ans.outcome.lower_bound.unwrap() as usize;
        assert!(
            lb <= best && best <= ans.outcome.steps.len(),
            "{body:?}: {lb} <= {best} <= {}",
            ans.outcome.steps.len()
        );
    }
}

#[test]
fn a_goal_that_is_no_station_is_refused() {
    let sc = small();
    let lib = build(&sc);
    let mut p = sc.problem();
    p.goal = reach_core::Config::default_stance(reach_core::Cell::new(3, 3));
    let e = lib
        .answer(&p, Budget::default(), &TableCache::new())
        .unwrap_err();
    assert!(e.to_string().starts_with("the goal ((2, 4), (4, 4), (2, 2), (4, 2); (3, 3)) is not a station of the library; its stations are a, b, c") || e.to_string().contains("is not a station of the library; its stations are a, b, c"), "{e}");
}

#[test]
fn a_tampered_or_truncated_file_is_refused() {
    let lib = build(&small());
    let bytes = lib.to_bytes();
    assert_eq!(Library::from_bytes(&bytes, "f").unwrap(), lib);
    let mut changed = bytes.clone();
    let k = changed.len() - 10;
    changed[k] = if changed[k] == b'1' { b'2' } else { b'1' };
    let e = Library::from_bytes(&changed, "f").unwrap_err().to_string();
    assert!(e.starts_with("f: checksum mismatch (header "), "{e}");
    assert!(e.ends_with("the file was changed"), "{e}");
    let e = Library::from_bytes(&bytes[..bytes.len() - 7], "f")
        .unwrap_err()
        .to_string();
    assert!(e.contains("the file is truncated or was changed"), "{e}");
    let e = Library::from_bytes(b"reachbot-plan/1\n{}", "f")
        .unwrap_err()
        .to_string();
    assert_eq!(
        e,
        "f: format is \"reachbot-plan/1\"; this tool reads \"reachbot-library/1\""
    );
}

#[test]
fn another_world_robot_or_profile_is_refused_by_name() {
    let sc = small();
    let lib = build(&sc);
    lib.matches(&sc).unwrap();
    let mut other = sc.clone();
    other.robot.max_reach = 4.0;
    let e = lib.matches(&other).unwrap_err();
    assert!(
        matches!(e, LibraryError::Mismatch { what: "robot", .. }),
        "{e}"
    );
    let mut other = sc.clone();
    other.constraints = reach_core::ProfileName::Strict;
    assert_eq!(
        lib.matches(&other).unwrap_err().to_string(),
        "the library was built for another profile: `paper`, the scenario's is `strict`; build one for this scenario with `reach library build`"
    );
    let mut other = sc.clone();
    other.world.obstacles.push(Rect::new(
        reach_core::Cell::new(0, 6),
        reach_core::Cell::new(1, 7),
    ));
    let e = lib.matches(&other).unwrap_err();
    assert!(
        matches!(e, LibraryError::Mismatch { what: "world", .. }),
        "{e}"
    );
}

#[test]
fn an_update_equals_a_rebuild() {
    let sc = small();
    let lib = build(&sc);
    // An obstacle added above the corridor: it breaks some stored plans, not all.
    let mut changed = sc.clone();
    changed.world.obstacles.push(Rect::new(
        reach_core::Cell::new(7, 5),
        reach_core::Cell::new(9, 7),
    ));
    changed.validate("changed").unwrap();
    let tables = TableCache::new();
    let (updated, work) = lib.update(&changed, Budget::default(), &tables).unwrap();
    let rebuilt = build(&changed);
    assert_eq!(work.kept + work.recomputed, 6);
    assert!(work.full_reason.is_none());
    assert_eq!(updated.entries.len(), rebuilt.entries.len());
    for (u, r) in updated.entries.iter().zip(&rebuilt.entries) {
        assert_eq!((&u.from, &u.to, u.reachable), (&r.from, &r.to, r.reachable));
        // Both optimal: the same length (astar may break ties between optima differently).
        assert_eq!(u.steps.len(), r.steps.len(), "{} -> {}", u.from, u.to);
    }
    // Removing that obstacle again may add moves: every entry is planned again.
    let (_, work) = updated.update(&sc, Budget::default(), &tables).unwrap();
    assert_eq!(work.recomputed, 6);
    assert!(work.full_reason.unwrap().contains("was removed or moved"));
}

// Fuzz harness bodies, shared by the fuzz targets (fuzz/fuzz_targets/*.rs) and by the test
// that replays the committed corpora (tests/all/fuzz_corpus.rs), so both run
// exactly the same code. Each must return normally on every input: any panic is a bug.

/// The scenario parser and validator on arbitrary text: parse, validate, and for a valid
/// scenario build its problem and check its start and goal again.
pub fn scenario(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(s) = reach_core::Scenario::from_ron(text, "fuzz.ron") {
        let p = s.problem();
        assert!(
            p.profile.is_legal(&p.env, &p.start),
            "validated start must be legal"
        );
        assert!(
            p.profile.is_legal(&p.env, &p.goal),
            "validated goal must be legal"
        );
    }
}

/// The plan reader and checker on arbitrary JSON and RON: the first byte picks the encoding.
pub fn plan_check(data: &[u8]) {
    use reach_core::{PlanEncoding, PlanFile};
    let Some((&sel, rest)) = data.split_first() else {
        return;
    };
    let Ok(text) = std::str::from_utf8(rest) else {
        return;
    };
    let enc = if sel % 2 == 0 {
        PlanEncoding::Json
    } else {
        PlanEncoding::Ron
    };
    if let Ok(plan) = PlanFile::parse(text, enc, "fuzz") {
        let _ = reach_core::check_plan(&plan);
        // A plan that parsed must survive a round trip through both encodings.
        for e in [PlanEncoding::Json, PlanEncoding::Ron] {
            let again = PlanFile::parse(&plan.to_string(e), e, "again").expect("round trip parses");
            assert_eq!(again.steps, plan.steps);
        }
    }
}

/// Pattern shapes (the reach-only part of the pattern tables) shared by every input of the
/// `planners` target, as a long-lived caller would share them: built once per reach, not
/// once per input.
fn fuzz_tables() -> &'static reach_core::TableCache {
    static TABLES: std::sync::OnceLock<reach_core::TableCache> =
        std::sync::OnceLock::new();
    TABLES.get_or_init(reach_core::TableCache::new)
}

/// Search budget of the fuzzed planner: expansions and memory only, so that a solve is
/// deterministic (no wall clock) and small enough for hundreds of inputs a second.
const FUZZ_EXPANSIONS: u64 = 250;

/// Budget of the reference `bfs` whose answer the fuzzed planner's claims are checked
/// against.
const REFERENCE_EXPANSIONS: u64 = 400;

/// The planners that search configurations exhaustively (or partly so: `wastar`'s search,
/// `hybrid`'s segments) get worlds of 3..8 cells a side (3..5 at reach 5 and more), where a
/// search of a few hundred expansions settles many problems; the greedy family 3..16.
fn exact_family(name: &str) -> bool {
    !matches!(name, "greedy" | "greedy-recover")
}

/// A registered planner (chosen by a byte) on an arbitrary small world, profile, reach, start
/// and goal, with a small deterministic budget. What must hold:
/// - it returns (no panic), and the same outcome when run again on the same problem (for
///   inputs whose byte 8 has its top bit set);
/// - it says `invalid_start` (`invalid_goal`) exactly when the start (goal) breaks a rule;
/// - any plan it returns passes the independent checker;
/// - its claims agree with `bfs` (the plain exact search) wherever `bfs` settles the problem
///   within its budget: an `optimal` plan has the fewest actions, a `bounded` one at most
///   its factor times as many, any plan at least as many; "no plan exists" (`infeasible`,
///   `no_body_path`) only where `bfs` proves it, "none within d actions" only where the
///   fewest is more than d, a budget's lower bound at most the fewest.
pub fn planners(data: &[u8]) {
    use reach_core::{planner_with_tables, Budget, Outcome, PlannerSettings, Problem, Quality, Status, PLANNER_NAMES};
    use reach_core::{Cell, Config, Env, Profile, ProfileName, Rect, Robot, World};
    if data.len() < 9 {
        return;
    }
    let name = PLANNER_NAMES[usize::from(data[8]) % PLANNER_NAMES.len()];
    let reach_eighths = data[2] % 40;
    let reach = 1.0 + f64::from(reach_eighths) / 8.0;
    // Reach 5 (the widest pattern masks, 121 of 128 bits) makes the pattern tables of the
    // exact family several times dearer: its worlds stop at 5 cells a side.
    let side = match (exact_family(name), reach_eighths >= 32) {
        (false, _) => 14,
        (true, false) => 6,
        (true, true) => 3,
    };
    let w = 3 + i32::from(data[0] % side);
    let h = 3 + i32::from(data[1] % side);
    // Bodies one cell in from the border, where the default stance's feet are on the grid:
    // obstacles and the rules still make many ends illegal.
    let inner = |b: u8, side: i32| 1 + i32::from(b) % (side - 2);
    let start = Cell::new(inner(data[3], w), inner(data[4], h));
    let goal = Cell::new(inner(data[5], w), inner(data[6], h));
    let mut obstacles = Vec::new();
    for c in data[9..].chunks_exact(4).take(4) {
        let (x0, y0) = (i32::from(c[0]) % w, i32::from(c[1]) % h);
        let (x1, y1) = (x0 + 1 + i32::from(c[2]) % 4, y0 + 1 + i32::from(c[3]) % 4);
        obstacles.push(Rect::new(
            Cell::new(x0, y0),
            Cell::new(x1.min(w), y1.min(h)),
        ));
    }
    let world = World {
        width: w,
        height: h,
        obstacles,
        anchors: None,
        stations: Vec::new(),
        grasp: None,
    };
    let robot = Robot::new(reach);
    let profiles = ProfileName::ALL;
    let profile_name = profiles[usize::from(data[7] >> 2) % profiles.len()];
    let settings = PlannerSettings {
        name: name.to_string(),
        inflate: u32::from(data[7] % 3),
        ..PlannerSettings::default()
    };
    let planner = planner_with_tables(&settings, fuzz_tables()).expect("registered");
    let problem = Problem::new(
        Env::new(world, robot),
        Profile::new(profile_name),
        Config::default_stance(start),
        Config::default_stance(goal),
    );
    let budget = |expansions| Budget {
        max_expansions: Some(expansions),
        max_seconds: None,
        max_memory_mb: Some(64),
    };
    // Wall time is the one field allowed to differ between two runs.
    let timeless = |mut o: Outcome| {
        o.stats.seconds = 0.0;
        o
    };
    let outcome = timeless(planner.solve(&problem, &budget(FUZZ_EXPANSIONS)));
    // Byte 8's top bit (the planner is its low bits) asks for a second solve: half the
    // inputs check determinism, at half the cost of checking it on all.
    if data[8] & 0x80 != 0 {
        let again = timeless(planner.solve(&problem, &budget(FUZZ_EXPANSIONS)));
        assert!(
            outcome == again,
            "{name} is not deterministic:\n{outcome:?}\n{again:?}"
        );
    }

    let start_ok = problem.profile.is_legal(&problem.env, &problem.start);
    let goal_ok = problem.profile.is_legal(&problem.env, &problem.goal);
    let status = &outcome.status;
    assert_eq!(
        matches!(status, Status::InvalidStart(_)),
        !start_ok,
        "{name}: {status}"
    );
    assert_eq!(
        matches!(status, Status::InvalidGoal(_)),
        start_ok && !goal_ok,
        "{name}: {status}"
    );
    let file = reach_core::PlanFile::new("fuzz", &problem, planner.name(), &outcome);
    if status.reaches_goal() || !outcome.steps.is_empty() {
        if let Err(v) = reach_core::check_plan(&file) {
            panic!("{name} made an invalid plan ({status}): {v}");
        }
    }
    // Past 8 cells a side (the greedy family's larger worlds) `bfs` rarely settles a
    // problem within its budget: no reference there.
    if !start_ok || !goal_ok || w > 8 || h > 8 {
        return;
    }

    // The fewest actions, where `bfs` settles it: Some(n), or None when no plan exists.
    let reference = if name == "bfs" {
        outcome.clone()
    } else {
        let bfs = PlannerSettings {
            name: "bfs".into(),
            ..PlannerSettings::default()
        };
        let bfs = planner_with_tables(&bfs, fuzz_tables()).expect("registered");
        bfs.solve(&problem, &budget(REFERENCE_EXPANSIONS))
    };
    let fewest = match reference.status {
        Status::Solved {
            quality: Quality::Optimal,
        } => Some(reference.steps.len()),
        Status::Infeasible { max_depth: None } => None,
        _ => return,
    };
    let n = outcome.steps.len();
    let claim = format!("{name} says {status} with {n} actions; bfs: {fewest:?}");
    match fewest {
        None => assert!(!status.reaches_goal(), "{claim}"),
        Some(m) => {
            if status.reaches_goal() {
                assert!(n >= m, "{claim}");
            }
            match *status {
                Status::Solved {
                    quality: Quality::Optimal,
                } => assert_eq!(n, m, "{claim}"),
                Status::Solved {
                    quality: Quality::Bounded { factor },
                } => {
                    assert!(n as f64 <= factor * m as f64 + 1e-9, "{claim}")
                }
                Status::SeedKept {
                    factor: Some(factor),
                    ..
                } => {
                    assert!(n as f64 <= factor * m as f64 + 1e-9, "{claim}")
                }
                Status::Infeasible { max_depth: None } | Status::NoBodyPath => {
                    panic!("{claim}")
                }
                Status::Infeasible { max_depth: Some(d) } => assert!(m > d as usize, "{claim}"),
                Status::BudgetExhausted {
                    lower_bound: Some(b),
                    ..
                } => {
                    assert!(m >= b as usize, "{claim}")
                }
                _ => {}
            }
        }
    }
}

/// `reach diff`'s PNG reading on arbitrary bytes: decode within the limits; a decoded frame
/// compared with itself differs nowhere, and its diff image is three frames wide.
pub fn diff_png(data: &[u8]) {
    if let Ok(frame) = reach_render::png::decode(data, "fuzz.png") {
        assert_eq!(reach_render::diff::count_differing(&frame, &frame, 0), 0);
        if u64::from(frame.width) * u64::from(frame.height) <= 1 << 20 {
            let d = reach_render::diff::diff_image(&frame, &frame, 0);
            assert_eq!(d.width, frame.width * 3);
        }
    }
}

// Fuzz harness bodies, shared by the fuzz targets (fuzz/fuzz_targets/*.rs) and by the test
// that replays the committed corpora (crates/reach-core/tests/fuzz_corpus.rs), so both run
// exactly the same code. Each must return normally on every input: any panic is a bug.

/// The scenario parser and validator on arbitrary text: parse, validate, and for a valid
/// scenario build its problem and check its start and goal again.
pub fn scenario(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else { return };
    if let Ok(s) = reach_core::scenario::Scenario::from_ron(text, "fuzz.ron") {
        let p = s.problem();
        assert!(p.profile.is_legal(&p.env, &p.start), "validated start must be legal");
        assert!(p.profile.is_legal(&p.env, &p.goal), "validated goal must be legal");
    }
}

/// The plan reader and checker on arbitrary JSON and RON: the first byte picks the encoding.
pub fn plan_check(data: &[u8]) {
    use reach_core::plan::{PlanEncoding, PlanFile};
    let Some((&sel, rest)) = data.split_first() else { return };
    let Ok(text) = std::str::from_utf8(rest) else { return };
    let enc = if sel % 2 == 0 { PlanEncoding::Json } else { PlanEncoding::Ron };
    if let Ok(plan) = PlanFile::parse(text, enc, "fuzz") {
        let _ = reach_core::plan::check_plan(&plan);
        // A plan that parsed must survive a round trip through both encodings.
        for e in [PlanEncoding::Json, PlanEncoding::Ron] {
            let again = PlanFile::parse(&plan.to_string(e), e, "again").expect("round trip parses");
            assert_eq!(again.steps, plan.steps);
        }
    }
}

/// A registered planner (chosen by a byte) on an arbitrary small world with a small budget:
/// whatever it returns must be a plan the checker accepts.
pub fn planners(data: &[u8]) {
    use reach_core::planner::{planner_by_name, Budget, PlannerSettings, PLANNER_NAMES};
    use reach_core::{Cell, Config, Env, Profile, ProfileName, Rect, Robot, World};
    if data.len() < 9 {
        return;
    }
    let w = 3 + i32::from(data[0] % 14);
    let h = 3 + i32::from(data[1] % 14);
    let reach = 1.0 + f64::from(data[2] % 40) / 8.0;
    let start = Cell::new(i32::from(data[3]) % w, i32::from(data[4]) % h);
    let goal = Cell::new(i32::from(data[5]) % w, i32::from(data[6]) % h);
    let mut obstacles = Vec::new();
    for c in data[9..].chunks_exact(4).take(4) {
        let (x0, y0) = (i32::from(c[0]) % w, i32::from(c[1]) % h);
        let (x1, y1) = (x0 + 1 + i32::from(c[2]) % 4, y0 + 1 + i32::from(c[3]) % 4);
        obstacles.push(Rect::new(Cell::new(x0, y0), Cell::new(x1.min(w), y1.min(h))));
    }
    let world = World { width: w, height: h, obstacles, anchors: None };
    let robot = Robot::new(reach);
    let profiles = ProfileName::ALL;
    let profile_name = profiles[usize::from(data[7] >> 2) % profiles.len()];
    let name = PLANNER_NAMES[usize::from(data[8]) % PLANNER_NAMES.len()];
    let settings = PlannerSettings {
        name: name.to_string(),
        inflate: u32::from(data[7] % 3),
        ..PlannerSettings::default()
    };
    let planner = planner_by_name(&settings).expect("registered");
    let problem = reach_core::planner::Problem::new(
        Env::new(world.clone(), robot),
        Profile::new(profile_name),
        Config::default_stance(start),
        Config::default_stance(goal),
    );
    let budget = Budget { max_expansions: Some(2_000), max_seconds: Some(0.5), max_memory_mb: Some(64) };
    let outcome = planner.solve(&problem, &budget);
    let scenario = reach_core::scenario::Scenario {
        name: "fuzz".into(),
        world,
        robot,
        start: reach_core::Stance { body: start, feet: None },
        goal: reach_core::Stance { body: goal, feet: None },
        constraints: profile_name,
        planner: settings,
        render: Default::default(),
    };
    let file = reach_core::plan::PlanFile::from_outcome(&scenario, planner.name(), &outcome);
    if outcome.status.is_solved() || !outcome.steps.is_empty() {
        if let Err(v) = reach_core::plan::check_plan(&file) {
            panic!("{name} made an invalid plan: {v}");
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

//! Runs planners on scenarios and prints one line each (status, actions, statistics,
//! peak resident memory), after checking every plan with the independent checker.
//!
//! `cargo run --release -p reach-core --example exact -- SCENARIO... [-p astar,wastar]
//! [--max-seconds S] [--max-memory-mb M] [--max-expansions N] [--weight W] [--max-depth D]
//! [--empty N]` (`--empty N`: an empty N x N world, body (1,1) to (N-2,N-2), reach 5).

use reach_core::plan::check_plan;
use reach_core::plan::PlanFile;
use reach_core::planner::{planner_by_name, Budget, PlannerSettings};
use reach_core::scenario::Scenario;
use reach_core::Stance;
use reach_core::{Cell, Robot, World};

fn empty(n: i32) -> Scenario {
    let text = format!(
        "Scenario(name: \"empty{n}\", world: (width: {n}, height: {n}, obstacles: []), \
         robot: (max_reach: 5.0), start: (body: (1, 1)), goal: (body: ({m}, {m})), \
         planner: (name: \"greedy\", inflate: 0))",
        m = n - 2
    );
    let mut sc = Scenario::from_ron(&text, "empty").expect("empty scenario");
    sc.start = Stance {
        body: Cell::new(1, 1),
        feet: None,
    };
    let _ = (World::empty(n, n), Robot::new(5.0));
    sc
}

fn peak_rss_mb() -> f64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("VmHWM:"))
                .and_then(|l| l.split_whitespace().nth(1)?.parse::<f64>().ok())
        })
        .map_or(0.0, |kb| kb / 1024.0)
}

/// CPU seconds (user + system) used by this process so far.
fn cpu_seconds() -> f64 {
    std::fs::read_to_string("/proc/self/stat")
        .ok()
        .and_then(|s| {
            let rest = s.rsplit_once(')')?.1.split_whitespace().collect::<Vec<_>>();
            let ticks: f64 =
                rest.get(11)?.parse::<f64>().ok()? + rest.get(12)?.parse::<f64>().ok()?;
            Some(ticks / 100.0)
        })
        .unwrap_or(0.0)
}

fn main() {
    let mut args = std::env::args().skip(1);
    let mut scenarios = Vec::new();
    let mut planners = vec!["astar".to_string()];
    let mut budget = Budget::default();
    let (mut weight, mut max_depth) = (None, None);
    while let Some(a) = args.next() {
        let mut val = || args.next().expect("value");
        match a.as_str() {
            "-p" => planners = val().split(',').map(String::from).collect(),
            "--max-seconds" => budget.max_seconds = Some(val().parse().expect("f64")),
            "--max-memory-mb" => budget.max_memory_mb = Some(val().parse().expect("u64")),
            "--max-expansions" => budget.max_expansions = Some(val().parse().expect("u64")),
            "--weight" => weight = Some(val().parse().expect("f64")),
            "--max-depth" => max_depth = Some(val().parse().expect("u32")),
            "--empty" => scenarios.push(empty(val().parse().expect("i32"))),
            path => scenarios.push(Scenario::load(std::path::Path::new(path)).expect("loads")),
        }
    }
    for sc in &scenarios {
        for name in &planners {
            let settings = PlannerSettings {
                name: name.clone(),
                inflate: sc.planner.inflate,
                budget,
                weight,
                max_depth,
                ..sc.planner.clone()
            };
            let planner = planner_by_name(&settings).expect("planner");
            let problem = sc.problem();
            let cpu = cpu_seconds();
            let o = planner.solve(&problem, &budget);
            let cpu = cpu_seconds() - cpu;
            let plan = PlanFile::from_outcome(sc, name, &o);
            let check = match check_plan(&plan) {
                Ok(r) => format!("ok reached={}", r.reached_goal),
                Err(v) => format!("FAILED {v}"),
            };
            let s = &o.stats;
            println!(
                "{} {name}: {} | actions {} | expanded {} generated {} duplicates {} depth {} peak_visited {} | {:.3} s (cpu {cpu:.2} s) | rss {:.0} MB | check {check}",
                sc.name, o.status, o.steps.len(), s.expanded, s.generated, s.duplicates, s.depth,
                s.peak_visited, s.seconds, peak_rss_mb()
            );
        }
    }
}

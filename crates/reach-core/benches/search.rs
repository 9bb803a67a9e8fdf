//! Criterion benchmark of the exact planners next to greedy: empty n x n worlds (body
//! (1, 1) to (n-2, n-2), reach 5) and the paper's two scenarios.
//!
//! Slow searches (A* proving the cluttered optimum, breadth-first search on large empty
//! worlds, the tree searches beyond 5x5) run once each through the `exact` example instead;
//! set `REACH_BENCH_HEAVY=1` to include cluttered A* here (about 15 s a sample).
//! `cargo bench -p reach-core --bench search -- --warm-up-time 1 --measurement-time 3`

use criterion::{criterion_group, criterion_main, Criterion};
use reach_core::planner::{planner_by_name, Budget, PlannerSettings, Problem};
use reach_core::scenario::Scenario;
use std::path::Path;
use std::time::Duration;

fn scenario(name: &str) -> Scenario {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenarios")
        .join(name);
    Scenario::load(&path).expect("scenario loads")
}

fn empty(n: i32) -> Scenario {
    let text = format!(
        "Scenario(name: \"empty{n}\", world: (width: {n}, height: {n}), \
         robot: (max_reach: 5.0), start: (body: (1, 1)), goal: (body: ({m}, {m})), \
         planner: (name: \"greedy\", inflate: 0))",
        m = n - 2
    );
    Scenario::from_ron(&text, "bench").expect("empty scenario")
}

fn run(c: &mut Criterion, group: &str, sc: &Scenario, planners: &[&str]) {
    let problem: Problem = sc.problem();
    let mut g = c.benchmark_group(group);
    g.sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3));
    for &name in planners {
        let settings = PlannerSettings {
            name: name.into(),
            ..sc.planner.clone()
        };
        let planner = planner_by_name(&settings).expect("planner");
        g.bench_function(name, |b| {
            b.iter(|| planner.solve(&problem, &Budget::default()))
        });
    }
    g.finish();
}

fn search(c: &mut Criterion) {
    for n in 5..=10 {
        let mut planners = vec!["greedy", "astar", "wastar", "hybrid"];
        if n <= 6 {
            planners.push("bfs");
        }
        if n == 5 {
            planners.extend(["iddfs", "bfs-tree"]);
        }
        run(c, &format!("search/empty{n}"), &empty(n), &planners);
    }
    let mut cluttered = vec!["greedy", "hybrid", "wastar"];
    if std::env::var_os("REACH_BENCH_HEAVY").is_some() {
        cluttered.push("astar");
    }
    run(
        c,
        "search/cluttered",
        &scenario("cluttered.ron"),
        &cluttered,
    );
}

criterion_group!(benches, search);
criterion_main!(benches);

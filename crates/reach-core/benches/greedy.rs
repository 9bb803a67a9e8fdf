//! Criterion benchmark: the paper's full greedy pipeline on the cluttered 40x40 scenario
//! (A* body path + line-of-sight subgoals + fixed-gait greedy).

use criterion::{criterion_group, criterion_main, Criterion};
use reach_core::planner::{planner_by_name, Budget};
use reach_core::scenario::Scenario;
use std::path::Path;

fn scenario(name: &str) -> Scenario {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenarios")
        .join(name);
    Scenario::load(&path).expect("scenario loads")
}

fn greedy_pipeline(c: &mut Criterion) {
    for name in ["cluttered.ron", "empty10.ron"] {
        let sc = scenario(name);
        let problem = sc.problem();
        let planner = planner_by_name(&sc.planner).expect("planner");
        c.bench_function(&format!("greedy_pipeline/{name}"), |b| {
            b.iter(|| planner.solve(&problem, &Budget::default()))
        });
    }
}

criterion_group!(benches, greedy_pipeline);
criterion_main!(benches);

//! Criterion benchmark: timing a whole plan (every action's motion, and the tension checks
//! that find its violations), sampling it, and one body move's path parameterisation.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use reach_core::motion::{action_duration, BodyPath, Limits, Trajectory};
use reach_core::planner::{planner_by_name, Budget};
use reach_core::scenario::Scenario;
use reach_core::{Config, Limb};
use std::path::Path;

fn plan(name: &str, planner: &str) -> (reach_core::Robot, Config, Vec<Config>) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenarios")
        .join(name);
    let mut sc = Scenario::load(&path).expect("scenario loads");
    sc.planner.name = planner.into();
    let p = planner_by_name(&sc.planner).expect("planner");
    let o = p.solve(&sc.problem(), &Budget::default());
    assert!(o.status.is_solved(), "{name}");
    let states = o.steps.iter().map(|s| s.state).collect();
    (sc.robot, sc.start.config(), states)
}

/// One solve of the tensions most likely to hold (four booms, the Stanford group's robot on
/// a Mars wall, one weak grasp), and the least-effort solve it starts from.
fn tension_solve(c: &mut Criterion) {
    use reach_core::motion::{hold, most_likely_hold, GraspStrength, TensionBounds};
    let n = |x: f64, y: f64| {
        let l = (x * x + y * y).sqrt();
        [x / l, y / l]
    };
    let dirs = [n(-1.5, 3.5), n(2.5, 3.5), n(-2.5, -1.5), n(3.5, -0.5)];
    let load = [0.0, -10.4 * 3.71];
    let b = TensionBounds {
        lo: 0.4,
        hi: 30.0,
        total: 0.4,
    };
    let mut g = [GraspStrength::default_for(30.0); 4];
    g[1] = GraspStrength {
        mean: 22.0,
        sd: 3.0,
    };
    c.bench_function("tension/most_likely_hold", |bch| {
        bch.iter(|| most_likely_hold(black_box(&dirs), black_box(load), b, &g).unwrap())
    });
    c.bench_function("tension/hold", |bch| {
        bch.iter(|| hold(black_box(&dirs), black_box(load), b).unwrap())
    });
}

fn motion(c: &mut Criterion) {
    for (name, planner) in [
        ("cluttered.ron", "greedy"),
        ("cluttered-strict.ron", "greedy-recover"),
    ] {
        let (robot, start, states) = plan(name, planner);
        let lim = Limits::defaults(&robot);
        let label = name.trim_end_matches(".ron");
        c.bench_function(&format!("trajectory/{label}"), |b| {
            b.iter(|| Trajectory::new(lim, black_box(start), black_box(&states)).unwrap())
        });
        let tr = Trajectory::new(lim, start, &states).unwrap();
        c.bench_function(&format!("sample_10hz/{label}"), |b| {
            b.iter(|| tr.to_file(black_box(10.0)).unwrap())
        });
        // One body move: the first of the plan.
        let mut from = start;
        for s in &states {
            if from.diff(s) == vec![Limb::Body] {
                break;
            }
            from = *s;
        }
        let to = states
            .iter()
            .find(|s| from.diff(s) == vec![Limb::Body])
            .expect("a body move")
            .body;
        c.bench_function(&format!("body_path/{label}"), |b| {
            b.iter(|| BodyPath::new(&lim, black_box(&from.feet), from.body, to).duration())
        });
        c.bench_function(&format!("action_duration_body/{label}"), |b| {
            b.iter(|| action_duration(&lim, black_box(&from), Limb::Body, to))
        });
    }
}

criterion_group!(benches, tension_solve, motion);
criterion_main!(benches);

//! Criterion benchmark: the cost of the strict rules next to the paper's, per configuration
//! and per body move (the exact sweep), on the cluttered world.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use reach_core::scenario::Scenario;
use reach_core::{Cell, Config, Limb, Profile, ProfileName};
use std::path::Path;

fn cluttered() -> Scenario {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/cluttered.ron");
    Scenario::load(&path).expect("scenario loads")
}

fn rules(c: &mut Criterion) {
    let env = cluttered().problem().env;
    // A spread stance next to obstacle #1 (8,8)-(16,12), legal under both profiles.
    let cfg = Config::new(
        [
            Cell::new(4, 16),
            Cell::new(9, 16),
            Cell::new(4, 11),
            Cell::new(8, 13),
        ],
        Cell::new(6, 14),
    );
    for name in ProfileName::ALL {
        let profile = Profile::new(name);
        assert!(profile.is_legal(&env, &cfg), "{name}");
        c.bench_function(&format!("state_check/{name}"), |b| {
            b.iter(|| profile.check(&env, black_box(&cfg)))
        });
        let to = Cell::new(7, 15);
        c.bench_function(&format!("body_move_check/{name}"), |b| {
            b.iter(|| profile.check_move(&env, black_box(&cfg), Limb::Body, to))
        });
    }
}

criterion_group!(benches, rules);
criterion_main!(benches);

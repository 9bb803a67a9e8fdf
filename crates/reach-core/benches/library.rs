//! Criterion benchmark: a plan library's answer to a station-to-station query (the stored
//! optimum, re-checked in the query's world), on the station scenario, in-process.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use reach_core::library::Library;
use reach_core::planner::{Budget, TableCache};
use reach_core::Scenario;
use std::path::Path;

fn station_query(c: &mut Criterion) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/station.ron");
    let sc = Scenario::load(&path).expect("the station scenario loads");
    let tables = TableCache::new();
    let (lib, _) = Library::build(&sc, Budget::default(), &tables).expect("the library builds");
    let problem = sc.problem();
    // The scenario's start and goal are both stations: the answer is the stored optimum.
    let first = lib
        .answer(&problem, Budget::default(), &tables)
        .expect("answers")
        .expect("a plan");
    assert!(first.via.is_none(), "a station-to-station query");
    c.bench_function("library/station_to_station", |b| {
        b.iter(|| {
            lib.answer(black_box(&problem), Budget::default(), &tables)
                .expect("answers")
                .expect("a plan")
        })
    });
}

criterion_group!(benches, station_query);
criterion_main!(benches);

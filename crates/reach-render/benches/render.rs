//! Rendering speed: one frame, its PNG, and the whole cluttered animation (every frame
//! drawn and encoded as PNG, and the GIF), all in memory.
//!
//! `cargo bench -p reach-render --bench render -- --warm-up-time 1 --measurement-time 3`

use criterion::{criterion_group, criterion_main, Criterion};
use reach_core::planner_by_name;
use reach_core::PlanFile;
use reach_core::Scenario;
use reach_render::frame::{render_frame, render_frame_into};
use reach_render::gif_anim::GifWriter;
use reach_render::{output, png, Frame, Scene};
use std::hint::black_box;
use std::path::Path;

fn scene(name: &str) -> Scene {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let sc = Scenario::load(&root.join(format!("scenarios/{name}.ron"))).expect("scenario");
    let planner = planner_by_name(&sc.planner).expect("planner");
    let outcome = planner.solve(&sc.problem(), &sc.planner.budget);
    Scene::from_plan(&PlanFile::from_outcome(&sc, planner.name(), &outcome))
}

fn bench(c: &mut Criterion) {
    let s = scene("cluttered");
    let mid = s.frame_count() / 2;
    let mut buf = Frame::blank(s.settings.width, s.settings.height).unwrap();
    c.bench_function("cluttered/one frame (draw)", |b| {
        b.iter(|| render_frame_into(&s, black_box(mid), &mut buf).unwrap())
    });
    let f = render_frame(&s, mid).unwrap();
    c.bench_function("cluttered/one frame (PNG encode)", |b| {
        b.iter(|| png::encode(black_box(&f)).unwrap())
    });
    c.bench_function("cluttered/animation (all frames, PNGs, GIF)", |b| {
        b.iter(|| {
            let mut gif =
                GifWriter::new(Vec::new(), buf.width, buf.height, output::timing(&s)).unwrap();
            let mut png_bytes = 0;
            for i in 0..s.frame_count() {
                render_frame_into(&s, i, &mut buf).unwrap();
                png_bytes += png::encode(&buf).unwrap().len();
                gif.push(&buf).unwrap();
            }
            (png_bytes, gif.finish().unwrap().len())
        })
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10);
    targets = bench
}
criterion_main!(benches);

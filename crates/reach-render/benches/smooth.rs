//! Smooth-animation speed: the cluttered plan (the scenario's own planner) sampled at the
//! default 15 fps and speed 50 (about 446 frames, 30 s of animation), every frame drawn
//! and added to the GIF, with and without PNG encoding, all in memory; and its timeline.
//!
//! `cargo bench -p reach-render --bench smooth -- --warm-up-time 1 --measurement-time 5`

use criterion::{criterion_group, criterion_main, Criterion};
use reach_core::planner_by_name;
use reach_core::PlanFile;
use reach_core::Scenario;
use reach_core::{Limits, Trajectory};
use reach_render::gif_anim::GifWriter;
use reach_render::smooth::{self, SmoothOptions, SmoothScene};
use reach_render::{png, timeline, Frame};
use std::hint::black_box;
use std::path::Path;

fn plan(name: &str) -> PlanFile {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let sc = Scenario::load(&root.join(format!("scenarios/{name}.ron"))).expect("scenario");
    let planner = planner_by_name(&sc.planner).expect("planner");
    let outcome = planner.solve(&sc.problem(), &sc.planner.budget);
    PlanFile::from_outcome(&sc, planner.name(), &outcome)
}

fn bench(c: &mut Criterion) {
    let plan = plan("cluttered");
    let states: Vec<_> = plan.steps.iter().map(|s| s.state).collect();
    let traj = Trajectory::new(Limits::defaults(&plan.robot), plan.start, &states).unwrap();
    let s = SmoothScene::new(&plan, &traj, SmoothOptions::default()).unwrap();
    let n = s.frame_count();
    let mut buf = Frame::blank(s.scene.settings.width, s.scene.settings.height).unwrap();
    c.bench_function(
        &format!("cluttered/smooth GIF ({n} frames drawn, GIF)"),
        |b| {
            b.iter(|| {
                let mut gif =
                    GifWriter::new(Vec::new(), buf.width, buf.height, s.timing()).unwrap();
                for i in 0..n {
                    smooth::render_frame_into(&s, i, &mut buf).unwrap();
                    gif.push(&buf).unwrap();
                }
                gif.finish().unwrap().len()
            })
        },
    );
    c.bench_function(
        &format!("cluttered/smooth GIF and PNGs ({n} frames drawn, PNG-encoded, GIF)"),
        |b| {
            b.iter(|| {
                let mut gif =
                    GifWriter::new(Vec::new(), buf.width, buf.height, s.timing()).unwrap();
                let mut png_bytes = 0;
                for i in 0..n {
                    smooth::render_frame_into(&s, i, &mut buf).unwrap();
                    png_bytes += png::encode(&buf).unwrap().len();
                    gif.push(&buf).unwrap();
                }
                (png_bytes, gif.finish().unwrap().len())
            })
        },
    );
    c.bench_function("cluttered/timeline (sample, plot)", |b| {
        b.iter(|| timeline::plot(black_box(&traj), "cluttered").unwrap())
    });
    c.bench_function("cluttered/trajectory (timing the plan)", |b| {
        b.iter(|| {
            Trajectory::new(
                Limits::defaults(&plan.robot),
                plan.start,
                black_box(&states),
            )
            .unwrap()
        })
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10);
    targets = bench
}
criterion_main!(benches);

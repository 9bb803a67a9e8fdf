//! The smooth animation and the timeline: what the frames show, how the GIF is timed,
//! that the output is deterministic, and the errors.

use crate::common;

use reach_core::Limb;
use reach_core::PlanFile;
use reach_core::{Limits, Trajectory};
use reach_render::frame::render_frame;
use reach_render::output::{frame_name, Targets};
use reach_render::pose::Pose;
use reach_render::smooth::{self, SmoothOptions, SmoothScene};
use reach_render::style::{BODY, FEET};
use reach_render::{png, timeline, Frame, RenderError, Scene, Viewport};

fn trajectory(plan: &PlanFile) -> Trajectory {
    let states: Vec<_> = plan.steps.iter().map(|s| s.state).collect();
    Trajectory::new(Limits::defaults(&plan.robot), plan.start, &states).expect("one move a step")
}

fn viewport(scene: &Scene) -> Viewport {
    let s = &scene.settings;
    Viewport::fit(
        s.width,
        s.height,
        scene.world.width as u32,
        scene.world.height as u32,
        s.y_down,
    )
}

fn colour_at(f: &Frame, vp: &Viewport, p: (f64, f64)) -> [u8; 3] {
    let (x, y) = vp.pixel(p.0, p.1);
    f.pixel(x as u32, y as u32)
}

fn rgb(c: plotters::style::RGBColor) -> [u8; 3] {
    [c.0, c.1, c.2]
}

/// The stepwise animation is the smooth one sampled at the action boundaries: at the start,
/// at every action's end and at the plan's end the smooth frame is the stepwise frame of
/// that configuration, pixel for pixel (ghosts included).
#[test]
fn at_every_action_boundary_the_smooth_frame_is_the_stepwise_frame() {
    let plan = common::plan("empty10");
    let traj = trajectory(&plan);
    let s = SmoothScene::new(&plan, &traj, SmoothOptions::default()).unwrap();
    let mut buf = Frame::blank(s.scene.settings.width, s.scene.settings.height).unwrap();
    let mut times = vec![0.0];
    times.extend(traj.actions.iter().map(|a| a.end_s()));
    assert_eq!(times.len(), s.scene.frame_count());
    for (k, &t) in times.iter().enumerate() {
        smooth::render_at(&s, t, &mut buf).unwrap();
        assert!(
            buf == render_frame(&s.scene, k).unwrap(),
            "t = {t} s (after action {k}) differs from stepwise frame {k}"
        );
    }
    // The first and last frames of the animation are those instants.
    assert_eq!(s.times()[0], 0.0);
    assert_eq!(*s.times().last().unwrap(), traj.total_s());
    assert!(smooth::render_frame(&s, s.frame_count() - 1).unwrap() == buf);
}

/// Mid-swivel the moving foot is off its old cell, lifted at its boom's retracted tip; mid
/// body move the body square is half-way between its cells.
#[test]
fn frames_between_boundaries_show_the_motion() {
    let plan = common::plan("empty10");
    let traj = trajectory(&plan);
    let s = SmoothScene::new(&plan, &traj, SmoothOptions::default()).unwrap();
    let vp = viewport(&s.scene);
    let mut buf = Frame::blank(s.scene.settings.width, s.scene.settings.height).unwrap();

    let foot = traj
        .actions
        .iter()
        .find(|a| a.moving_boom().is_some())
        .unwrap();
    let i = foot.moving_boom().unwrap();
    let swivel = foot.phases[2];
    let t = swivel.start_s + swivel.duration_s / 2.0;
    smooth::render_at(&s, t, &mut buf).unwrap();
    let pose = s.pose_at(t);
    assert!(pose.feet[i].lifted);
    assert_eq!(colour_at(&buf, &vp, pose.feet[i].tip), rgb(FEET[i]));
    // Only the lifted square (LIFTED_SIDE^2 = 0.36 of a cell) has the foot's colour.
    let area = buf
        .rgb
        .chunks_exact(3)
        .filter(|p| *p == rgb(FEET[i]))
        .count() as f64
        / (vp.scale * vp.scale);
    assert!((0.2..0.5).contains(&area), "{area} cells of foot colour");
    // The retracted boom is boom_min long.
    let (sx, sy) = pose.shoulder(i);
    let (tx, ty) = pose.feet[i].tip;
    let len = ((tx - sx).powi(2) + (ty - sy).powi(2)).sqrt();
    assert!((len - traj.limits.boom_min).abs() < 1e-9, "{len}");

    let body = traj.actions.iter().find(|a| a.limb == Limb::Body).unwrap();
    let t = body.start_s + body.duration_s / 2.0;
    smooth::render_at(&s, t, &mut buf).unwrap();
    let (a, b) = (body.from.body, body.to.body);
    let mid = (
        f64::from(a.x + b.x) / 2.0 + 0.5,
        f64::from(a.y + b.y) / 2.0 + 0.5,
    );
    let pose = s.pose_at(t);
    assert!(
        (pose.body.0 + 0.5 - mid.0).abs() < 0.05 && (pose.body.1 + 0.5 - mid.1).abs() < 0.05,
        "a symmetric ramp is half-way at half time: {:?} vs {mid:?}",
        pose.body
    );
    assert_eq!(colour_at(&buf, &vp, mid), rgb(BODY));
    assert!(pose.feet.iter().all(|f| !f.lifted));
    assert_eq!(Pose::of_config(&body.to), s.pose_at(body.end_s()));
}

/// Decodes a GIF: the number of frames and their delays.
fn gif_delays(bytes: &[u8]) -> Vec<u16> {
    let mut dec = gif::DecodeOptions::new()
        .read_info(bytes)
        .expect("gif header");
    let mut delays = Vec::new();
    while let Some(f) = dec.read_next_frame().expect("gif frame") {
        delays.push(f.delay);
    }
    delays
}

#[test]
fn the_gif_has_a_frame_per_sample_at_a_constant_delay_and_holds_the_last() {
    let plan = common::plan("empty10");
    let traj = trajectory(&plan);
    let options = SmoothOptions {
        fps: 20,
        speed: 40.0,
    };
    let s = SmoothScene::new(&plan, &traj, options).unwrap();
    let n = (traj.total_s() / 2.0).ceil() as usize + 1;
    assert_eq!(s.frame_count(), n);
    let dir = common::scratch("smooth-gif");
    let gif = dir.join("a.gif");
    let targets = Targets {
        frames_dir: None,
        gif: Some(gif.clone()),
    };
    let r = smooth::render_animation(&s, &targets, |_, _| {}).unwrap();
    assert_eq!(r.frames, n);
    let bytes = std::fs::read(&gif).unwrap();
    assert_eq!(r.gif_bytes, bytes.len() as u64);
    let delays = gif_delays(&bytes);
    assert_eq!(delays.len(), n);
    assert!(delays[..n - 1].iter().all(|&d| d == 5), "1/20 s a frame");
    let hold = s.scene.settings.hold_last_ms.div_ceil(10) as u16;
    assert_eq!(delays[n - 1], hold);
}

#[test]
fn smooth_gifs_and_frames_are_identical_bytes_every_time() {
    let plan = common::plan("empty10");
    let traj = trajectory(&plan);
    let s = SmoothScene::new(&plan, &traj, SmoothOptions::default()).unwrap();
    let dirs = [
        common::scratch("smooth-det-a"),
        common::scratch("smooth-det-b"),
    ];
    for d in &dirs {
        let targets = Targets {
            frames_dir: Some(d.join("frames")),
            gif: Some(d.join("a.gif")),
        };
        let r = smooth::render_animation(&s, &targets, |_, _| {}).unwrap();
        assert_eq!(r.frames, s.frame_count());
        assert_eq!(r.frame_files.len(), s.frame_count());
        // A freshly built trajectory and scene give the same bytes as well.
        let again = trajectory(&plan);
        assert_eq!(again, traj);
        timeline::write(&d.join("t.png"), &again, "t").unwrap();
    }
    let read = |p: std::path::PathBuf| std::fs::read(p).unwrap();
    assert!(read(dirs[0].join("a.gif")) == read(dirs[1].join("a.gif")));
    assert!(read(dirs[0].join("t.png")) == read(dirs[1].join("t.png")));
    for i in 0..s.frame_count() {
        let name = frame_name(i);
        assert!(
            read(dirs[0].join("frames").join(&name)) == read(dirs[1].join("frames").join(&name)),
            "{name}"
        );
    }
    // The PNGs on disk are the frames drawn in memory.
    let mid = s.frame_count() / 2;
    let f = png::read(&dirs[0].join("frames").join(frame_name(mid))).unwrap();
    assert!(f == smooth::render_frame(&s, mid).unwrap());
}

#[test]
fn a_trajectory_of_another_plan_is_refused() {
    let plan = common::plan("empty10");
    let mut states: Vec<_> = plan.steps.iter().map(|s| s.state).collect();
    let lim = Limits::defaults(&plan.robot);
    states.pop();
    let short = Trajectory::new(lim, plan.start, &states).unwrap();
    let e = SmoothScene::new(&plan, &short, SmoothOptions::default()).unwrap_err();
    assert!(
        matches!(e, RenderError::TrajectoryMismatch { step: 0 }),
        "{e}"
    );
    // Same length, another last state.
    let other = plan_with_last_state_moved(&plan);
    let traj = trajectory(&plan);
    let e = SmoothScene::new(&other, &traj, SmoothOptions::default()).unwrap_err();
    let n = plan.steps.len();
    assert_eq!(
        e.to_string(),
        format!("the trajectory does not belong to the plan: step {n} ends elsewhere")
    );
}

/// The plan with its last configuration moved one cell (only the trajectory check reads it).
fn plan_with_last_state_moved(plan: &PlanFile) -> PlanFile {
    let mut other = plan.clone();
    let last = &mut other.steps.last_mut().unwrap().state;
    last.body = reach_core::Cell::new(last.body.x + 1, last.body.y);
    other
}

#[test]
fn more_frames_than_the_cap_are_refused_with_a_speed_that_fits() {
    let plan = common::plan("empty10");
    let traj = trajectory(&plan);
    let slow = SmoothOptions {
        fps: 15,
        speed: 0.2,
    };
    let e = SmoothScene::new(&plan, &traj, slow).unwrap_err();
    let RenderError::SmoothTooLong { min_speed, .. } = e else {
        panic!("{e}");
    };
    let msg = e.to_string();
    assert!(msg.starts_with("the smooth animation would have "), "{msg}");
    assert!(
        msg.ends_with(&format!("play it at speed {min_speed} or more")),
        "{msg}"
    );
    let fits = SmoothOptions {
        speed: min_speed,
        ..slow
    };
    let s = SmoothScene::new(&plan, &traj, fits).unwrap();
    assert!(s.frame_count() <= reach_core::MAX_FRAMES);
}

/// A plan without actions is one frame: the start, held.
#[test]
fn a_plan_without_actions_is_its_start() {
    let mut plan = common::plan("empty10");
    plan.steps.clear();
    let traj = trajectory(&plan);
    let s = SmoothScene::new(&plan, &traj, SmoothOptions::default()).unwrap();
    assert_eq!(s.times(), &[0.0]);
    let f = smooth::render_frame(&s, 0).unwrap();
    assert!(f == render_frame(&s.scene, 0).unwrap());
    assert!(matches!(
        smooth::render_frame(&s, 1),
        Err(RenderError::NoSuchFrame { index: 1, count: 1 })
    ));
}

/// The timeline marks the actions that break the model, and only those: the paper's
/// `empty10` plan breaks it (steps 3 to 16, `docs/motion.md`), a strict plan does not.
#[test]
fn the_timeline_marks_the_actions_that_break_the_model() {
    let red = rgb(timeline::VIOLATION);
    // Below the title and legend (whose key has the colour too).
    let count = |f: &Frame| {
        let below = 80 * f.width as usize * 3;
        f.rgb[below..].chunks_exact(3).filter(|p| *p == red).count()
    };
    let plan = common::plan("empty10");
    let traj = trajectory(&plan);
    assert!(!traj.violations.is_empty());
    let f = timeline::plot(&traj, &timeline::title("empty10", &traj)).unwrap();
    assert_eq!((f.width, f.height), (timeline::WIDTH, timeline::HEIGHT));
    assert!(count(&f) > 1000, "{} red pixels", count(&f));
    let strict = common::plan_with("empty10-strict", "greedy-recover");
    let traj = trajectory(&strict);
    assert!(traj.violations.is_empty());
    let f = timeline::plot(&traj, "strict").unwrap();
    assert_eq!(count(&f), 0);
}

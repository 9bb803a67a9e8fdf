//! The smooth animation and the timeline of a scenario, end to end (plan, trajectory under
//! the default motion model, GIF, optional frame PNGs, timeline), until the command line
//! wires them: the harness the budget of `docs/rendering.md` is timed with.
//!
//! ```text
//! cargo run --release -p reach-render --example smooth -- SCENARIO.ron OUT_DIR \
//!     [--planner NAME] [--fps N] [--speed X] [--frames]
//! ```
//!
//! Writes `OUT_DIR/NAME.smooth.gif`, `OUT_DIR/NAME.timeline.png` and, with `--frames`,
//! `OUT_DIR/NAME/smooth/0000.png ...`; prints the figures.

use reach_core::planner_by_name;
use reach_core::PlanFile;
use reach_core::Scenario;
use reach_core::{Limits, Trajectory};
use reach_render::output::Targets;
use reach_render::smooth::{self, SmoothOptions, SmoothScene};
use reach_render::timeline;
use std::path::PathBuf;
use std::process::ExitCode;

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("smooth: {e}");
            ExitCode::from(2)
        }
    }
}

fn run() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let usage =
        "usage: smooth SCENARIO.ron OUT_DIR [--planner NAME] [--fps N] [--speed X] [--frames]";
    let scenario = PathBuf::from(args.next().ok_or(usage)?);
    let out = PathBuf::from(args.next().ok_or(usage)?);
    let (mut planner_name, mut options, mut frames) = (None, SmoothOptions::default(), false);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--planner" => planner_name = Some(args.next().ok_or(usage)?),
            "--fps" => options.fps = args.next().ok_or(usage)?.parse()?,
            "--speed" => options.speed = args.next().ok_or(usage)?.parse()?,
            "--frames" => frames = true,
            _ => return Err(usage.into()),
        }
    }
    let mut sc = Scenario::load(&scenario)?;
    if let Some(p) = planner_name {
        sc.planner.name = p;
    }
    let planner = planner_by_name(&sc.planner)?;
    let outcome = planner.solve(&sc.problem(), &sc.planner.budget);
    let plan = PlanFile::from_outcome(&sc, planner.name(), &outcome);
    let states: Vec<_> = plan.steps.iter().map(|s| s.state).collect();
    let traj = Trajectory::new(Limits::defaults(&plan.robot), plan.start, &states)?;
    let scene = SmoothScene::new(&plan, &traj, options)?;
    let name = &plan.scenario;
    let gif = out.join(format!("{name}.smooth.gif"));
    let targets = Targets {
        frames_dir: frames.then(|| out.join(name).join("smooth")),
        gif: Some(gif.clone()),
    };
    let rendered = smooth::render_animation(&scene, &targets, |_, _| {})?;
    let tl = timeline::path_beside(&out.join(format!("{name}.gif")));
    timeline::write(&tl, &traj, &timeline::title(name, &traj))?;
    let mean = |foot: bool| {
        let d: Vec<f64> = traj
            .actions
            .iter()
            .filter(|a| a.moving_boom().is_some() == foot)
            .map(|a| a.duration_s)
            .collect();
        d.iter().sum::<f64>() / d.len().max(1) as f64
    };
    println!(
        "{name}: foot moves {:.1} s, body moves {:.1} s on average",
        mean(true),
        mean(false)
    );
    println!(
        "{name}: {} steps, {:.1} s of motion, {} violations; {} frames at {} fps, speed {} \
         ({:.1} s of animation); {} {} bytes; {}",
        plan.steps.len(),
        traj.total_s(),
        traj.violations.len(),
        rendered.frames,
        options.fps,
        options.speed,
        traj.total_s() / options.speed,
        gif.display(),
        rendered.gif_bytes,
        tl.display()
    );
    Ok(())
}

//! `reach render`, `reach run` and `reach diff`: drawing plans and comparing frames.

use crate::exit;
use crate::plan_cmd::{exit_code, plan_loaded, plan_scenario, PlannerArgs};
use anyhow::{bail, Result};
use clap::Args;
use reach_core::OutputSet;
use reach_core::{Input, PlanFile};
use reach_render::diff::compare_dirs;
use reach_render::output::{self, render_animation, Targets};
use reach_render::smooth::{self, SmoothOptions};
use reach_render::timeline::path_beside;
use reach_render::Scene;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// `reach render` arguments.
#[derive(Args, Debug)]
pub struct RenderArgs {
    /// A plan file (.json or .ron) or a scenario (.ron, planned first).
    pub input: PathBuf,
    /// Animated GIF to write. Without -o, --frames and --svg: out/NAME.gif.
    #[arg(short, long, value_name = "FILE.gif")]
    pub output: Option<PathBuf>,
    /// Folder for the frame PNGs (0000.png, 0001.png, ...).
    #[arg(long, value_name = "DIR")]
    pub frames: Option<PathBuf>,
    /// Overview figure (world, body path, subgoals, start and goal) as SVG.
    #[arg(long, value_name = "FILE.svg")]
    pub svg: Option<PathBuf>,
    /// Delay of each GIF frame in milliseconds, instead of the plan's (stepwise only: the
    /// smooth animation's delay is 1 / fps).
    #[arg(long, value_name = "MS", conflicts_with = "smooth")]
    pub frame_ms: Option<u32>,
    #[command(flatten)]
    pub smooth: SmoothArgs,
    #[command(flatten)]
    pub planner: PlannerArgs,
}

/// The smooth animation's flags, shared by `reach render` and `reach run`.
#[derive(Args, Debug, Clone, Default)]
pub struct SmoothArgs {
    /// Draw the smooth animation: frames sampled in time from the plan's trajectory under
    /// its robot's physical model (booms retracting and swinging, the body gliding), and the
    /// timeline figure beside the GIF (NAME.timeline.png). Without it: one frame per action.
    #[arg(long)]
    pub smooth: bool,
    /// Frames per second of animation, 1 to 50 (default 15); each GIF frame lasts 1 / fps.
    #[arg(long, value_name = "N", requires = "smooth")]
    pub fps: Option<u32>,
    /// Seconds of motion per second of animation (default 50: the paper's cluttered climb
    /// plays in about 30 s); frames = execution time / speed * fps, plus the last.
    #[arg(
        long,
        value_name = "X",
        requires = "smooth",
        allow_negative_numbers = true
    )]
    pub speed: Option<f64>,
}

impl SmoothArgs {
    /// The options asked for, checked; `None` for the stepwise animation.
    fn options(&self) -> Result<Option<SmoothOptions>> {
        if !self.smooth {
            return Ok(None);
        }
        let d = SmoothOptions::default();
        let o = SmoothOptions {
            fps: self.fps.unwrap_or(d.fps),
            speed: self.speed.unwrap_or(d.speed),
        };
        o.check()?;
        Ok(Some(o))
    }
}

/// `reach run` arguments.
#[derive(Args, Debug)]
pub struct RunArgs {
    /// Scenario file (.ron).
    pub scenario: PathBuf,
    /// Output folder: OUT/NAME.gif, OUT/NAME/frames/0000.png ..., OUT/NAME.plan.json.
    #[arg(long, value_name = "DIR", default_value = "out")]
    pub out: PathBuf,
    #[command(flatten)]
    pub smooth: SmoothArgs,
    #[command(flatten)]
    pub planner: PlannerArgs,
}

/// `reach diff` arguments.
#[derive(Args, Debug)]
pub struct DiffArgs {
    /// Folder of expected frame PNGs.
    pub expected: PathBuf,
    /// Folder of actual frame PNGs (compared by file name).
    pub actual: PathBuf,
    /// Largest per-channel difference (0-255) still counted as equal.
    #[arg(long, value_name = "N", default_value_t = 0)]
    pub tolerance: u8,
    /// Folder for diff images (expected | actual | changed pixels), one per differing frame.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
}

/// A plan to draw and the exit code its planning earned (0 for a plan file).
struct Loaded {
    plan: PlanFile,
    code: u8,
}

/// Reads a plan file, or plans a scenario (a `.ron` file is read once, within the file cap,
/// and told from a scenario by parsing).
fn load(path: &Path, planner: &PlannerArgs) -> Result<Loaded> {
    let scenario = match reach_core::read_input(path).map_err(exit::input_error)? {
        Input::Plan(plan) => {
            return Ok(Loaded {
                plan: *plan,
                code: exit::SUCCESS,
            })
        }
        Input::Scenario(s) => *s,
    };
    let planned = plan_loaded(scenario, &path.display().to_string(), planner)?;
    if !planned.outcome.status.is_solved() {
        eprintln!(
            "reach: warning: {}: {}; drawing the plan as far as it goes",
            path.display(),
            planned.outcome.status
        );
    }
    Ok(Loaded {
        code: exit_code(&planned.outcome.status),
        plan: planned.plan,
    })
}

/// Draws the animation (stepwise, or smooth with `smooth` options) into `targets` (staged
/// paths) and returns the one-line summary, naming the final paths `shown`.
fn draw(
    plan: &PlanFile,
    scene: &Scene,
    smooth: Option<SmoothOptions>,
    targets: &Targets,
    shown: &Targets,
    started: Instant,
) -> Result<String> {
    let name = &plan.scenario;
    let (rendered, timeline, about) = match smooth {
        None => {
            let bar = crate::progress::bar(scene.frame_count(), "rendering", "frames", false);
            let r = render_animation(scene, targets, |done, _| bar.set_position(done as u64))?;
            bar.finish_and_clear();
            (r, None, String::new())
        }
        Some(o) => {
            // The number of frames is known once the plan is timed.
            let bar = crate::progress::bar(0, "rendering", "frames", false);
            let r = smooth::render_plan(plan, o, targets, |done, total| {
                bar.set_length(total as u64);
                bar.set_position(done as u64)
            })?;
            bar.finish_and_clear();
            let traj = &r.trajectory;
            if let Some(first) = traj.violations.first() {
                eprintln!(
                    "reach: warning: {name}: the plan breaks its robot's physical model in {} place{} (first: {first}); `reach trajectory` lists them",
                    traj.violations.len(),
                    if traj.violations.len() == 1 { "" } else { "s" }
                );
            }
            let about = format!(
                " (smooth: {:.1} s of motion at speed {} and {} fps)",
                traj.total_s(),
                o.speed,
                o.fps
            );
            (r.rendered, r.timeline, about)
        }
    };
    let mut line = format!("{name}: {} frames{about}", rendered.frames);
    if let Some(gif) = &shown.gif {
        line.push_str(&format!(
            ", {} {:.0} KiB",
            gif.display(),
            rendered.gif_bytes as f64 / 1024.0
        ));
    }
    if let Some(dir) = &shown.frames_dir {
        line.push_str(&format!(", frames in {}", dir.display()));
    }
    if let (Some(_), Some(gif)) = (&timeline, &shown.gif) {
        line.push_str(&format!(", timeline {}", path_beside(gif).display()));
    }
    line.push_str(&format!(", {:.2} s", started.elapsed().as_secs_f64()));
    Ok(line)
}

/// Whether a path ends in the extension (any case).
fn has_extension(path: &Path, ext: &str) -> bool {
    path.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case(ext))
}

/// Longest GIF frame delay: GIF stores delays as 16-bit hundredths of a second.
const MAX_FRAME_MS: u32 = 655_350;

/// Checks the output flags before any work, so a bad flag never costs a plan.
fn check_outputs(args: &RenderArgs) -> Result<()> {
    if let Some(o) = &args.output {
        if !has_extension(o, "gif") {
            bail!(
                "{}: the animation is written as GIF: -o takes a .gif file",
                o.display()
            );
        }
    }
    if let Some(svg) = &args.svg {
        if !has_extension(svg, "svg") {
            bail!("{}: --svg takes a .svg file", svg.display());
        }
    }
    if let Some(ms) = args.frame_ms {
        if !(10..=MAX_FRAME_MS).contains(&ms) {
            bail!("--frame-ms {ms}: a GIF frame delay must be between 10 and {MAX_FRAME_MS} ms");
        }
    }
    Ok(())
}

/// Runs `reach render`: the GIF (with its timeline), the frames and the SVG asked for are
/// one output set, written all or nothing.
pub fn render(args: &RenderArgs) -> Result<u8> {
    let started = Instant::now();
    check_outputs(args)?;
    let smooth = args.smooth.options()?;
    let loaded = load(&args.input, &args.planner)?;
    let mut scene = Scene::from_plan(&loaded.plan);
    if let Some(ms) = args.frame_ms {
        scene.settings.frame_ms = ms;
    }
    let name = loaded.plan.scenario.clone();
    let nothing_asked = args.output.is_none() && args.frames.is_none() && args.svg.is_none();
    let shown = Targets {
        frames_dir: args.frames.clone(),
        gif: if nothing_asked {
            Some(PathBuf::from("out").join(format!("{name}.gif")))
        } else {
            args.output.clone()
        },
    };
    let timeline = shown.gif.as_deref().map(path_beside);
    let finals: Vec<&Path> = [
        shown.gif.as_deref(),
        timeline.as_deref(),
        shown.frames_dir.as_deref(),
        args.svg.as_deref(),
    ]
    .into_iter()
    .flatten()
    .collect();
    let set = OutputSet::begin(&finals)?;
    let targets = Targets {
        frames_dir: shown
            .frames_dir
            .as_ref()
            .map(|p| set.stage(p).to_path_buf()),
        gif: shown.gif.as_ref().map(|p| set.stage(p).to_path_buf()),
    };
    let mut lines = Vec::new();
    if let Some(svg) = &args.svg {
        output::write_svg(set.stage(svg), &scene)?;
        lines.push(format!("{name}: overview figure {}", svg.display()));
    }
    if targets.gif.is_some() || targets.frames_dir.is_some() {
        lines.push(draw(
            &loaded.plan,
            &scene,
            smooth,
            &targets,
            &shown,
            started,
        )?);
    }
    crate::interrupt::during_commit(|| set.commit())?;
    for l in lines {
        println!("{l}");
    }
    Ok(loaded.code)
}

/// Runs `reach run`: plan, then write OUT/NAME.plan.json, OUT/NAME.gif (and its timeline
/// with --smooth) and OUT/NAME/frames/ as one output set, all or nothing.
pub fn run(args: &RunArgs) -> Result<u8> {
    let started = Instant::now();
    let smooth = args.smooth.options()?;
    let planned = plan_scenario(&args.scenario, &args.planner)?;
    let name = planned.scenario.name.clone();
    let plan_path = args.out.join(format!("{name}.plan.json"));
    let shown = Targets {
        frames_dir: Some(args.out.join(&name).join("frames")),
        gif: Some(args.out.join(format!("{name}.gif"))),
    };
    let gif = args.out.join(format!("{name}.gif"));
    let frames = args.out.join(&name).join("frames");
    let set = OutputSet::begin([&plan_path, &gif, &path_beside(&gif), &frames])?;
    planned.plan.save(set.stage(&plan_path))?;
    if !planned.outcome.status.is_solved() {
        eprintln!(
            "reach: warning: {name}: {}; drawing the plan as far as it goes",
            planned.outcome.status
        );
    }
    let scene = Scene::from_plan(&planned.plan);
    let targets = Targets {
        frames_dir: Some(set.stage(&frames).to_path_buf()),
        gif: Some(set.stage(&gif).to_path_buf()),
    };
    let line = draw(&planned.plan, &scene, smooth, &targets, &shown, started)?;
    crate::interrupt::during_commit(|| set.commit())?;
    println!("{line}");
    Ok(exit_code(&planned.outcome.status))
}

/// Runs `reach diff`: exit 0 equal, 1 some frame differs, 2 frames missing, extra, of
/// another size or unreadable (or a folder unreadable).
pub fn diff(args: &DiffArgs) -> Result<u8> {
    let report = compare_dirs(
        &args.expected,
        &args.actual,
        args.tolerance,
        args.out.as_deref(),
    )?;
    print!("{}", report.table());
    Ok(report.exit_code())
}

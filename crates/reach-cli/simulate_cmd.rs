//! `reach simulate`: execute a plan many times with grasps that may slip (`docs/simulate.md`).

use anyhow::{bail, Context, Result};
use clap::Args;
use reach_core::write_atomic;
use reach_core::Library;
use reach_core::OutputSet;
use reach_core::PlanFile;
use reach_core::{
    trials_csv, Replan, SimulationEvent as Event, SimulationSettings as Settings,
    SimulationSummary as Summary, Simulator, Strength, Trial,
};
use reach_core::{Budget, PlannerSettings};
use reach_render::bars::{write_plot, BarChart, BarRow};
use reach_render::output::{render_animation, Targets};
use reach_render::Scene;
use std::path::{Path, PathBuf};

/// `reach simulate` arguments.
#[derive(Args, Debug)]
pub struct SimulateArgs {
    /// The plan file (.json or .ron) to execute.
    pub plan: PathBuf,
    /// Number of trials.
    #[arg(long, default_value_t = 1000, value_name = "N")]
    pub trials: u32,
    /// Seed of the grasp strengths (the same seed gives the same files).
    #[arg(long, default_value_t = 0, value_name = "S")]
    pub seed: u64,
    /// Re-plan from this plan library (the plan's goal must be one of its stations).
    #[arg(long, value_name = "FILE")]
    pub library: Option<PathBuf>,
    /// Without a library: the planner that re-plans (default `auto`).
    #[arg(long, value_name = "NAME", default_value = "auto")]
    pub replan_planner: String,
    /// Without a library: seconds each re-plan may take (a clock-limited `auto` may return
    /// other plans on another machine; a library, `--no-replan` or an exact planner that
    /// finishes within it keep the files byte-identical).
    #[arg(long, default_value_t = 0.5, value_name = "X")]
    pub replan_seconds: f64,
    /// Never re-plan: a slip the robot survives ends the trial unsuccessfully.
    #[arg(long)]
    pub no_replan: bool,
    /// Most re-plans per trial.
    #[arg(long, default_value_t = 10, value_name = "N")]
    pub max_replans: u32,
    /// Mean grasp strength (N) instead of the robot's tension_max.
    #[arg(long, value_name = "N")]
    pub grasp_mean: Option<f64>,
    /// Standard deviation of grasp strength (N) instead of tension_max / 5.
    #[arg(long, value_name = "N")]
    pub grasp_sd: Option<f64>,
    /// Output folder: DIR/trials.csv, DIR/summary.md, DIR/success.png; written as a whole and
    /// moved into place when complete, replacing the folder of an earlier run.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Also draw trial K as DIR/trial-K.gif, its slips and re-plans named in the title.
    #[arg(long, value_name = "K")]
    pub animate: Option<u32>,
}

/// Writes one output file: one function, so the outputs can move to a staged output set.
fn write_output(path: &Path, bytes: &[u8]) -> Result<()> {
    write_atomic(path, bytes).with_context(|| format!("{}: cannot write", path.display()))
}

fn events_text(t: &Trial) -> String {
    let parts: Vec<String> = t
        .events
        .iter()
        .map(|e| match e {
            Event::Slip {
                action,
                limb,
                anchor,
                tension,
                strength,
            } => format!(
                "slip of {limb} at {anchor} after {action} actions ({tension:.2} N > {strength:.2} N)"
            ),
            Event::Fall { action } => format!("fall after {action} actions"),
            Event::Replan { action, actions } => {
                format!("re-grasp and re-plan after {action} actions ({actions} actions)")
            }
            Event::Stranded { action } => format!("stranded after {action} actions"),
        })
        .collect();
    if parts.is_empty() {
        "no slip".into()
    } else {
        parts.join("; ")
    }
}

fn summary_md(plan: &PlanFile, args: &SimulateArgs, s: &Summary, replan: &str) -> String {
    format!(
        "# Simulation of {}\n\n\
         | | |\n|---|---|\n\
         | plan | {} ({} actions, planner `{}`) |\n\
         | trials | {} (seed {}) |\n\
         | re-planning | {replan} |\n\
         | success rate | {:.1}% |\n\
         | mean execution time | {:.3} s |\n\
         | 95th-percentile execution time | {:.3} s |\n\
         | slips | {} |\n\
         | re-plans | {} |\n\
         | falls | {} |\n",
        plan.scenario,
        args.plan.display(),
        plan.steps.len(),
        plan.planner,
        s.trials,
        args.seed,
        100.0 * s.success_rate,
        s.mean_s,
        s.p95_s,
        s.slips,
        s.replans,
        s.falls
    )
}

/// Runs `reach simulate`.
pub fn run(args: &SimulateArgs) -> Result<u8> {
    let plan = PlanFile::load(&args.plan)?;
    if args.trials == 0 {
        bail!("--trials must be at least 1");
    }
    if !args.replan_seconds.is_finite() || args.replan_seconds <= 0.0 {
        bail!(
            "--replan-seconds is {}; it must be a positive number",
            args.replan_seconds
        );
    }
    let lim = plan.robot.motion_limits()?;
    let strength = match (args.grasp_mean, args.grasp_sd) {
        (None, None) => None,
        (m, sd) => {
            let s = Strength {
                mean: m.unwrap_or(lim.tension_max),
                sd: sd.unwrap_or(lim.tension_max / 5.0),
            };
            if !s.mean.is_finite() || !s.sd.is_finite() || s.sd <= 0.0 {
                bail!("--grasp-mean must be a number and --grasp-sd a positive number");
            }
            Some(s)
        }
    };
    let (replan, about) = if args.no_replan {
        (Replan::Never, "none".to_string())
    } else if let Some(path) = &args.library {
        let library = Library::load(path)?;
        let budget = Budget {
            max_expansions: Some(200_000),
            ..Budget::default()
        };
        let about = format!("library {}", path.display());
        (
            Replan::Library {
                library: Box::new(library),
                budget,
            },
            about,
        )
    } else {
        let settings = PlannerSettings {
            name: args.replan_planner.clone(),
            ..PlannerSettings::default()
        };
        reach_core::planner_by_name(&settings).context("--replan-planner")?;
        let budget = Budget {
            max_seconds: Some(args.replan_seconds),
            ..Budget::default()
        };
        let about = format!(
            "`{}`, {} s per re-plan",
            args.replan_planner, args.replan_seconds
        );
        (Replan::Planner { settings, budget }, about)
    };
    let settings = Settings {
        trials: args.trials,
        seed: args.seed,
        replan,
        max_replans: args.max_replans,
        strength,
    };
    let mut sim = Simulator::new(&plan, &settings)?;
    let trials = sim.run();
    let summary = Summary::of(&trials);
    // The folder is one output set: staged whole and moved into place when every file
    // is written, so a killed run leaves the previous folder (or none).
    let set = OutputSet::begin([&args.out])?;
    let out = set.stage(&args.out).to_path_buf();
    std::fs::create_dir_all(&out)
        .with_context(|| format!("{}: cannot create the folder", args.out.display()))?;
    write_output(&out.join("trials.csv"), trials_csv(&trials).as_bytes())?;
    write_output(
        &out.join("summary.md"),
        summary_md(&plan, args, &summary, &about).as_bytes(),
    )?;
    let row = BarRow {
        label: format!("{} ({})", plan.scenario, plan.planner),
        share: summary.success_rate,
        median_seconds: median(&trials),
        p95_seconds: summary.p95_s,
    };
    write_plot(
        &out.join("success.png"),
        &BarChart {
            title: "Execution with slipping grasps",
            share_caption: "success rate",
            time_caption: "execution time (s): median, 95th percentile",
            rows: std::slice::from_ref(&row),
        },
    )?;
    if let Some(k) = args.animate {
        let t = trials
            .get(k as usize)
            .with_context(|| format!("--animate {k}: there are {} trials", trials.len()))?;
        animate(&plan, t, &out)?;
    }
    crate::interrupt::during_commit(|| set.commit())?;
    println!(
        "{}: {} trials: success {:.1}%, mean {:.3} s, p95 {:.3} s, {} slips, {} re-plans, {} falls; {}",
        plan.scenario,
        summary.trials,
        100.0 * summary.success_rate,
        summary.mean_s,
        summary.p95_s,
        summary.slips,
        summary.replans,
        summary.falls,
        args.out.display()
    );
    Ok(crate::exit::SUCCESS)
}

fn median(trials: &[Trial]) -> f64 {
    let mut t: Vec<f64> = trials.iter().map(|t| t.time_s).collect();
    t.sort_by(f64::total_cmp);
    t.get(t.len() / 2).copied().unwrap_or(0.0)
}

/// Draws trial `t`: the executed actions, the slips and re-plans in the title.
fn animate(plan: &PlanFile, t: &Trial, out: &Path) -> Result<()> {
    let mut shown = plan.clone();
    let last = t.steps.last().map_or(plan.start, |s| s.state);
    shown.steps = t.steps.clone();
    shown.reached_goal = last == plan.goal;
    shown.subgoals.clear();
    shown.subgoal_kinds.clear();
    let mut render = plan.render.clone().unwrap_or_default();
    render.title = Some(format!("trial {}: {}", t.trial, events_text(t)));
    shown.render = Some(render);
    let scene = Scene::from_plan(&shown);
    let targets = Targets {
        frames_dir: None,
        gif: Some(out.join(format!("trial-{}.gif", t.trial))),
    };
    render_animation(&scene, &targets, |_, _| {})?;
    Ok(())
}

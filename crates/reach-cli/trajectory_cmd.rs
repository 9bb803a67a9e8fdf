//! `reach trajectory`: time a plan under its robot's physical model and write the sampled
//! trajectory as JSON or CSV.

use crate::exit;
use anyhow::{bail, Context, Result};
use clap::Args;
use reach_core::{
    check_plan, check_rate, encode_trajectory, time_plan, write_file, PlanFile, PlanTimingError,
    TrajectoryFormat,
};
use std::path::PathBuf;

/// `reach trajectory` arguments.
#[derive(Args, Debug)]
pub struct TrajectoryArgs {
    /// Plan file (.json or .ron).
    pub plan: PathBuf,
    /// Where to write the trajectory: `.json` (`reachbot-trajectory/1`) or `.csv` (one row
    /// per sample) by extension. Default: out/NAME.trajectory.json.
    #[arg(short, long, value_name = "FILE.json|FILE.csv")]
    pub output: Option<PathBuf>,
    /// Samples per second of motion (above 0, at most 1000); every action's start and end
    /// are sampled too.
    #[arg(
        long,
        value_name = "HZ",
        default_value_t = 10.0,
        allow_negative_numbers = true
    )]
    pub rate: f64,
}

/// Runs `reach trajectory`: exit 0 when the plan runs within every limit of the model, 1
/// when it breaks the model somewhere (the file is written all the same, with the
/// violations in it), the plan itself is invalid or it has no actions to time (nothing is
/// written), 2 on bad input.
pub fn run(args: &TrajectoryArgs) -> Result<u8> {
    if let Some(out) = &args.output {
        if TrajectoryFormat::from_path(out).is_none() {
            bail!("{}: trajectory files end in .json or .csv", out.display());
        }
    }
    check_rate(args.rate).context("--rate")?;
    let plan = PlanFile::load(&args.plan)?;
    if let Err(v) = check_plan(&plan) {
        println!(
            "{}: invalid: {v}; a trajectory is made only of a valid plan",
            args.plan.display()
        );
        return Ok(exit::NO_PLAN);
    }
    let traj = match time_plan(&plan) {
        Err(e @ PlanTimingError::NoActions { .. }) => {
            println!("{}: {e}", args.plan.display());
            return Ok(exit::NO_PLAN);
        }
        traj => traj.with_context(|| format!("{}: no trajectory", args.plan.display()))?,
    };
    let out = args
        .output
        .clone()
        .unwrap_or_else(|| PathBuf::from("out").join(format!("{}.trajectory.json", plan.scenario)));
    let format = TrajectoryFormat::from_path(&out).unwrap_or(TrajectoryFormat::Json);
    let (text, file) = encode_trajectory(&traj, args.rate, format).context("--rate")?;
    crate::interrupt::during_commit(|| write_file(&out, text.as_bytes()))?;
    let broken = traj.violations.len();
    println!(
        "{}: trajectory: {} actions, {:.1} s of motion, {} samples at {} Hz, {}{}; {}",
        plan.scenario,
        traj.actions.len(),
        traj.total_s(),
        file.samples.len(),
        args.rate,
        // Under a load or declared grasp strengths, how likely every grasp is to hold.
        if traj.most_likely() {
            format!("success {}, ", reach_core::probability_text(traj.success()))
        } else {
            String::new()
        },
        match broken {
            0 => "within every limit of the physical model".to_string(),
            1 => "1 violation of the physical model".to_string(),
            n => format!("{n} violations of the physical model"),
        },
        out.display()
    );
    for v in &traj.violations {
        println!("  {v}");
    }
    Ok(if broken == 0 {
        exit::SUCCESS
    } else {
        exit::NO_PLAN
    })
}

//! `reach check`: replay a plan file against the world and profile it embeds, and verify
//! a trajectory file against the limits it declares.

use crate::exit;
use anyhow::Result;
use clap::Args;
use reach_core::verify_trajectory;
use reach_core::{check_plan, read_trajectory, trajectory_mismatch, PlanFile};
use std::path::{Path, PathBuf};

/// `reach check` arguments.
#[derive(Args, Debug)]
pub struct CheckArgs {
    /// Plan file (.json or .ron).
    #[arg(required_unless_present = "trajectory")]
    pub plan: Option<PathBuf>,
    /// Trajectory file (`reach trajectory`, JSON) to verify: every limit on every sample,
    /// and every action ending where it should. With a plan too, the trajectory must be
    /// that plan's.
    #[arg(long, value_name = "FILE.json")]
    pub trajectory: Option<PathBuf>,
}

/// Runs `reach check`: exit 0 when every configuration and action is legal (and the
/// trajectory within its limits), 1 with the first violation.
pub fn run(args: &CheckArgs) -> Result<u8> {
    // Read everything first: a bad file is bad input (2) whatever the other holds.
    let plan = match &args.plan {
        Some(p) => Some((p, PlanFile::load(p)?)),
        None => None,
    };
    let traj = match &args.trajectory {
        Some(p) => Some((p, read_trajectory(p).map_err(exit::input_error)?.file)),
        None => None,
    };
    if let Some((path, plan)) = &plan {
        if check_one_plan(path, plan) != exit::SUCCESS {
            return Ok(exit::NO_PLAN);
        }
    }
    if let Some((path, file)) = &traj {
        if let Some((_, plan)) = &plan {
            if let Some(why) = trajectory_mismatch(plan, file) {
                println!(
                    "{}: invalid: the trajectory is not of plan {}: {why}",
                    path.display(),
                    args.plan.as_deref().unwrap_or(Path::new("")).display()
                );
                return Ok(exit::NO_PLAN);
            }
        }
        match verify_trajectory(file) {
            Ok(r) => println!(
                "{}: valid: {} samples of {} actions ({:.1} s) within every limit of its robot, each action ending where it should",
                path.display(),
                r.samples,
                r.steps,
                r.total_s
            ),
            Err(v) => {
                println!("{}: invalid: {v}", path.display());
                return Ok(exit::NO_PLAN);
            }
        }
    }
    Ok(exit::SUCCESS)
}

fn check_one_plan(path: &Path, plan: &PlanFile) -> u8 {
    match check_plan(plan) {
        Ok(report) => {
            println!(
                "{}: valid: {} actions, {} configurations legal under `{}`, {}",
                path.display(),
                report.steps,
                report.configurations,
                plan.constraints,
                if report.reached_goal {
                    "reaches the goal"
                } else {
                    "does not reach the goal"
                }
            );
            exit::SUCCESS
        }
        Err(v) => {
            println!("{}: invalid: {v}", path.display());
            exit::NO_PLAN
        }
    }
}

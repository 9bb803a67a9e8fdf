//! `reach check`: replay a plan file against the world and profile it embeds, and verify
//! a trajectory file against the limits it declares.

use crate::exit;
use anyhow::{anyhow, Result};
use clap::Args;
use reach_core::motion::{verify_trajectory, TrajectoryFile};
use reach_core::plan::check_plan;
use reach_core::plan::PlanFile;
use reach_core::scenario::files::read_capped;
use reach_core::scenario::limits::MAX_FILE_BYTES;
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
        Some(p) => Some((p, load_trajectory(p)?)),
        None => None,
    };
    if let Some((path, plan)) = &plan {
        if check_one_plan(path, plan) != exit::SUCCESS {
            return Ok(exit::NO_PLAN);
        }
    }
    if let Some((path, file)) = &traj {
        if let Some((_, plan)) = &plan {
            if let Some(why) = other_plan(plan, file) {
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

/// Reads a JSON trajectory file within the file cap.
fn load_trajectory(path: &Path) -> Result<TrajectoryFile> {
    let text = read_trajectory_text(path)?;
    Ok(TrajectoryFile::parse(&text, &path.display().to_string())?)
}

/// The text of a trajectory file, read within the file cap.
pub(crate) fn read_trajectory_text(path: &Path) -> Result<String> {
    let shown = path.display().to_string();
    let bytes =
        read_capped(path, MAX_FILE_BYTES).map_err(|e| anyhow!("{shown}: cannot read: {e}"))?;
    String::from_utf8(bytes).map_err(|e| {
        anyhow!(
            "{shown}: not UTF-8 text (byte {})",
            e.utf8_error().valid_up_to()
        )
    })
}

/// Where the trajectory's plan differs from `plan`, if it does.
pub(crate) fn other_plan(plan: &PlanFile, file: &TrajectoryFile) -> Option<String> {
    if file.start != plan.start {
        return Some("another start".into());
    }
    if plan.robot.motion_limits().ok() != Some(file.robot) {
        return Some("other limits than the plan's robot".into());
    }
    if file.steps.len() != plan.steps.len() {
        return Some(format!(
            "{} steps, the plan has {}",
            file.steps.len(),
            plan.steps.len()
        ));
    }
    let k = file
        .steps
        .iter()
        .zip(&plan.steps)
        .position(|(t, p)| t.state != p.state)?;
    Some(format!("step {} differs", k + 1))
}

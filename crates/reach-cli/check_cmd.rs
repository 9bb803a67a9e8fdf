//! `reach check`: replay a plan file against the world and profile it embeds.

use crate::exit;
use anyhow::Result;
use clap::Args;
use reach_core::plan::check_plan;
use reach_core::plan::PlanFile;
use std::path::PathBuf;

/// `reach check` arguments.
#[derive(Args, Debug)]
pub struct CheckArgs {
    /// Plan file (.json or .ron).
    pub plan: PathBuf,
}

/// Runs `reach check`: exit 0 when every configuration and action is legal, 1 with the
/// first violation.
pub fn run(args: &CheckArgs) -> Result<u8> {
    let plan = PlanFile::load(&args.plan)?;
    match check_plan(&plan) {
        Ok(report) => {
            println!(
                "{}: valid: {} actions, {} configurations legal under `{}`, {}",
                args.plan.display(),
                report.steps,
                report.configurations,
                plan.constraints,
                if report.reached_goal {
                    "reaches the goal"
                } else {
                    "does not reach the goal"
                }
            );
            Ok(exit::SUCCESS)
        }
        Err(v) => {
            println!("{}: invalid: {v}", args.plan.display());
            Ok(exit::NO_PLAN)
        }
    }
}

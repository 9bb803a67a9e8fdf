//! `reach view`: write a plan as one self-contained HTML page (the world, the plan
//! animated along its trajectory with a scrubber, the boom lengths and tensions under it).

use crate::exit;
use anyhow::{bail, Context, Result};
use clap::Args;
use reach_core::write_atomic;
use reach_core::OutputSet;
use reach_core::{check_plan, read_trajectory, trajectory_mismatch, PlanFile};
use reach_render::view::{self, Probabilities};
use std::path::PathBuf;

/// `reach view` arguments.
#[derive(Args, Debug)]
pub struct ViewArgs {
    /// Plan file (.json or .ron).
    pub plan: PathBuf,
    /// The plan's trajectory file (`reach trajectory`, JSON). Default: the plan timed under
    /// its robot's physical model, sampled as `reach trajectory` samples it.
    #[arg(long, value_name = "FILE.json")]
    pub trajectory: Option<PathBuf>,
    /// Where to write the page. Default: out/NAME.html.
    #[arg(short, long, value_name = "FILE.html")]
    pub output: Option<PathBuf>,
}

/// Runs `reach view`: exit 0 when the page is written, 1 when the plan is invalid, 2 on
/// bad input (a trajectory that is not the plan's among them).
pub fn run(args: &ViewArgs) -> Result<u8> {
    let plan = PlanFile::load(&args.plan)?;
    let given = match &args.trajectory {
        Some(p) => {
            let given = read_trajectory(p).map_err(exit::input_error)?;
            let shown = p.display().to_string();
            if let Some(why) = trajectory_mismatch(&plan, &given.file) {
                bail!(
                    "{shown}: the trajectory is not of plan {}: {why}; give the plan's own \
                     trajectory (`reach trajectory PLAN`), or none and it is computed",
                    args.plan.display()
                );
            }
            Some((given.file, Probabilities::from_json(&given.text)))
        }
        None => None,
    };
    if let Err(v) = check_plan(&plan) {
        println!(
            "{}: invalid: {v}; only a valid plan is viewed",
            args.plan.display()
        );
        return Ok(exit::NO_PLAN);
    }
    let shown = args.plan.display();
    let (file, probabilities) = match given {
        Some(g) => g,
        None => {
            let file = view::trajectory_of(&plan).with_context(|| format!("{shown}"))?;
            let probabilities = Probabilities::of_file(&file);
            (file, probabilities)
        }
    };
    let html = view::page(&plan, &file, &probabilities).with_context(|| format!("{shown}"))?;
    let out = args
        .output
        .clone()
        .unwrap_or_else(|| PathBuf::from("out").join(format!("{}.html", plan.scenario)));
    let set = OutputSet::begin([&out])?;
    write_atomic(set.stage(&out), html.as_bytes())
        .with_context(|| format!("{}: cannot write", out.display()))?;
    crate::interrupt::during_commit(|| set.commit())?;
    let broken = file.violations.len();
    println!(
        "{}: viewer: {} actions, {:.1} s of motion, {}{}; {} ({} bytes)",
        plan.scenario,
        file.steps.len(),
        file.total_s,
        match broken {
            0 => "within every limit of the physical model".to_string(),
            1 => "1 violation of the physical model".to_string(),
            n => format!("{n} violations of the physical model"),
        },
        probabilities.success.map_or(String::new(), |p| format!(
            ", success probability {:.2} %",
            100.0 * p
        )),
        out.display(),
        html.len()
    );
    Ok(exit::SUCCESS)
}

//! `reach plan`: plan a scenario, write the plan, print a one-line summary.

use crate::exit;
use anyhow::{bail, Context, Result};
use clap::Args;
use reach_core::Library;
use reach_core::{write_file, PlanFileError};
use reach_core::{Limit, PlanEncoding, Scenario, SolveError, Solved, Status, Termination};
use reach_core::{OverrideError, PlannerOverrides};
use std::path::{Path, PathBuf};

/// Options that choose and limit the planner, shared by every command that plans.
#[derive(Args, Debug, Clone, Default)]
pub struct PlannerArgs {
    /// Planner to use instead of the scenario's (`auto` when neither names one): auto,
    /// greedy, greedy-recover, bfs-tree, bfs, iddfs, astar, wastar, hybrid.
    #[arg(long, value_name = "NAME")]
    pub planner: Option<String>,
    /// Constraint profile instead of the scenario's (paper, ...).
    #[arg(long, value_name = "NAME")]
    pub constraints: Option<String>,
    /// Cells by which obstacles and the border grow for the body path.
    #[arg(long, value_name = "N")]
    pub inflate: Option<u32>,
    /// Most search nodes to expand.
    #[arg(long, value_name = "N")]
    pub max_expansions: Option<u64>,
    /// Most wall-clock seconds to search.
    #[arg(long, value_name = "S")]
    pub max_seconds: Option<f64>,
    /// Most memory for the solve's searches and tables, in MiB (the process may hold up to
    /// 32 MiB more).
    #[arg(long, value_name = "M")]
    pub max_memory_mb: Option<u64>,
    /// Heuristic weight of `wastar` (1 to 1000; default 1.5).
    #[arg(long, value_name = "W")]
    pub weight: Option<f64>,
    /// Deepest plan `bfs-tree`, `iddfs` and `astar` look for, in actions.
    #[arg(long, value_name = "D")]
    pub max_depth: Option<u32>,
    /// What to minimise instead of the scenario's: `actions` (default), `time`, the
    /// plan's execution time under the motion model (auto, astar, wastar, hybrid only), or
    /// `risk`, the plan's probability of failing (auto, astar, wastar only).
    #[arg(long, value_name = "actions|time|risk")]
    pub objective: Option<String>,
    /// Refuse plans whose success probability (every grasp holds) is below P (0 to 1).
    #[arg(long, value_name = "P")]
    pub min_success: Option<f64>,
    /// Write 0 for every wall-clock figure (`stats.seconds`), so that plan files are
    /// byte-identical from run to run and machine to machine.
    #[arg(long)]
    pub no_timing: bool,
}

impl PlannerArgs {
    /// Applies the flags to a loaded scenario and validates the result again.
    pub fn apply(&self, scenario: &mut Scenario, origin: &str) -> Result<()> {
        let overrides = PlannerOverrides {
            planner: self.planner.clone(),
            constraints: self.constraints.clone(),
            inflate: self.inflate,
            max_expansions: self.max_expansions,
            max_seconds: self.max_seconds,
            max_memory_mb: self.max_memory_mb,
            weight: self.weight,
            max_depth: self.max_depth,
            objective: self.objective.clone(),
            min_success: self.min_success,
        };
        match overrides.apply(scenario, origin) {
            Ok(()) => Ok(()),
            Err(OverrideError::Unknown { option, message }) => {
                Err(anyhow::Error::msg(message).context(format!("--{option}")))
            }
            // The scenario's own error, as the exit codes and messages expect it.
            Err(OverrideError::Scenario(e)) => Err(e.into()),
            Err(e) => Err(anyhow::Error::new(e)),
        }
    }
}

/// `reach plan` arguments.
#[derive(Args, Debug)]
pub struct PlanArgs {
    /// Scenario file (.ron).
    pub scenario: PathBuf,
    /// Where to write the plan: `.json` or `.ron` by extension.
    #[arg(short, long, value_name = "FILE")]
    pub output: Option<PathBuf>,
    /// Record each step's `start` and `duration` (s) in the plan file: its trajectory under
    /// the robot's physical model (`reach trajectory` gives the whole motion).
    #[arg(long)]
    pub timed: bool,
    /// Answer from a plan library (`reach library build`) built for this world, robot and
    /// profile: the stored optimum between stations, otherwise a plan through a station
    /// with its lower bound. The goal must be a station.
    #[arg(long, value_name = "FILE")]
    pub library: Option<PathBuf>,
    #[command(flatten)]
    pub planner: PlannerArgs,
}

/// A planned scenario: the scenario as used, the outcome and its re-checked plan file.
pub type Planned = Solved;

/// Loads a scenario, applies overrides, plans, and re-checks the plan with the checker.
pub fn plan_scenario(path: &Path, args: &PlannerArgs) -> Result<Planned> {
    plan_loaded(Scenario::load(path)?, &path.display().to_string(), args)
}

/// Applies overrides to a scenario read from `origin`, plans (Ctrl-C cancels the search),
/// and re-checks the plan.
pub fn plan_loaded(mut scenario: Scenario, origin: &str, args: &PlannerArgs) -> Result<Planned> {
    args.apply(&mut scenario, origin)?;
    let budget = scenario.planner.budget;
    let solved = crate::interrupt::during_solve(|cancel| {
        let term = Termination::start(budget);
        let term = match cancel {
            Some(flag) => term.with_cancel(flag),
            None => term,
        };
        reach_core::solve_edited(scenario, &term, |plan| {
            if args.no_timing {
                plan.stats.seconds = 0.0;
            }
            if crate::fault::injected("reject-plan") {
                plan.reached_goal = !plan.reached_goal;
            }
        })
    });
    solved.map_err(solve_error)
}

/// A solve's error as the binary reports it: a plan the checker rejects is a bug (exit 4).
pub fn solve_error(e: SolveError) -> anyhow::Error {
    match e {
        e if e.is_bug() => exit::InternalError(e.to_string()).into(),
        SolveError::Planner(e) => e.into(),
        SolveError::Library(e) => e.into(),
        e => anyhow::Error::new(e),
    }
}

/// Answers a scenario from a plan library, and re-checks the plan.
pub fn plan_from_library(path: &Path, library: &Path, args: &PlannerArgs) -> Result<Planned> {
    let mut scenario = Scenario::load(path)?;
    args.apply(&mut scenario, &path.display().to_string())?;
    let lib = Library::load(library)?;
    reach_core::solve_from_library(scenario, &lib).map_err(solve_error)
}

/// Whether Ctrl-C stopped the solve before it had a plan that reaches the goal: such a run
/// leaves `-o`'s earlier plan as it was, like any interrupted run leaves its outputs.
fn interrupted_without_a_plan(planned: &Planned) -> bool {
    let cancelled = |l: &Limit| *l == Limit::Cancelled;
    let by_cancel = match &planned.outcome.status {
        Status::BudgetExhausted { limit, .. } | Status::SeedKept { limit, .. } => cancelled(limit),
        Status::TooRisky { limit, .. } => limit.as_ref().is_some_and(cancelled),
        _ => false,
    } || planned.outcome.stopped.as_ref().is_some_and(cancelled);
    by_cancel && !planned.plan.reached_goal
}

/// The exit code for a planner outcome.
pub fn exit_code(status: &Status) -> u8 {
    match status {
        Status::Solved { .. } => exit::SUCCESS,
        Status::BudgetExhausted { .. }
        | Status::SeedKept { .. }
        | Status::TooRisky { limit: Some(_), .. } => exit::BUDGET_EXHAUSTED,
        // The problem is outside what this planner takes: another planner may take it.
        Status::InvalidStart(_) | Status::InvalidGoal(_) | Status::TooLarge { .. } => {
            exit::BAD_INPUT
        }
        _ => exit::NO_PLAN,
    }
}

/// Runs `reach plan`.
pub fn run(args: &PlanArgs) -> Result<u8> {
    if let Some(out) = &args.output {
        if PlanEncoding::from_path(out).is_none() {
            bail!("{}: plan files end in .json or .ron", out.display());
        }
        // `-o` writes into a folder that exists (the output set would create it).
        if let Some(dir) = out.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::metadata(dir).with_context(|| out.display().to_string())?;
        }
    }
    let mut planned = match &args.library {
        Some(lib) => plan_from_library(&args.scenario, lib, &args.planner)?,
        None => plan_scenario(&args.scenario, &args.planner)?,
    };
    if args.timed {
        planned.record_timing().context("--timed")?;
    }
    // Under a load or declared grasp strengths, the probability that every grasp holds.
    planned.record_success().context("success")?;
    let interrupted = interrupted_without_a_plan(&planned);
    if let Some(out) = args.output.as_ref().filter(|_| !interrupted) {
        let enc = PlanEncoding::from_path(out).ok_or_else(|| PlanFileError::Extension {
            path: out.display().to_string(),
        })?;
        let text = planned.plan.to_string(enc);
        crate::interrupt::during_commit(|| write_file(out, text.as_bytes()))?;
    }
    println!("{}", planned.summary());
    if let Some(out) = args.output.as_ref().filter(|_| interrupted) {
        eprintln!(
            "reach: interrupted before a plan reached the goal: nothing written, {} is left as it was",
            out.display()
        );
    }
    Ok(exit_code(&planned.outcome.status))
}

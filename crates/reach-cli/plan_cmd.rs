//! `reach plan`: plan a scenario, write the plan, print a one-line summary.

use crate::exit;
use anyhow::{bail, Context, Result};
use clap::Args;
use reach_core::library::Library;
use reach_core::plan::check_plan;
use reach_core::plan::{PlanEncoding, PlanFile};
use reach_core::planner::{planner_by_name, Outcome, Status, TableCache, Termination};
use reach_core::scenario::output_set::OutputSet;
use reach_core::scenario::{OverrideError, PlannerOverrides, Scenario};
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

/// A planned scenario: the scenario as used, the outcome and its plan file.
pub struct Planned {
    /// The scenario with command-line overrides applied.
    pub scenario: Scenario,
    /// What the planner returned.
    pub outcome: Outcome,
    /// The plan file for it, already re-checked by the independent checker.
    pub plan: PlanFile,
}

/// Loads a scenario, applies overrides, plans, and re-checks the plan with the checker.
pub fn plan_scenario(path: &Path, args: &PlannerArgs) -> Result<Planned> {
    plan_loaded(Scenario::load(path)?, &path.display().to_string(), args)
}

/// Applies overrides to a scenario read from `origin`, plans, and re-checks the plan.
pub fn plan_loaded(mut scenario: Scenario, origin: &str, args: &PlannerArgs) -> Result<Planned> {
    args.apply(&mut scenario, origin)?;
    let planner = planner_by_name(&scenario.planner)?;
    let problem = scenario.problem();
    let budget = scenario.planner.budget;
    let outcome = crate::interrupt::during_solve(|cancel| {
        let term = Termination::start(budget);
        let term = match cancel {
            Some(flag) => term.with_cancel(flag),
            None => term,
        };
        planner.solve_with(&problem, &term)
    });
    let mut plan = PlanFile::from_outcome(&scenario, planner.name(), &outcome);
    if args.no_timing {
        plan.stats.seconds = 0.0;
    }
    if crate::fault::injected("reject-plan") {
        plan.reached_goal = !plan.reached_goal;
    }
    if let Err(v) = check_plan(&plan) {
        return Err(exit::InternalError(format!(
            "planner `{}` produced a plan the checker rejects: {v}",
            planner.name()
        ))
        .into());
    }
    Ok(Planned {
        scenario,
        outcome,
        plan,
    })
}

/// Answers a scenario from a plan library, and re-checks the plan.
pub fn plan_from_library(path: &Path, library: &Path, args: &PlannerArgs) -> Result<Planned> {
    let mut scenario = Scenario::load(path)?;
    args.apply(&mut scenario, &path.display().to_string())?;
    let lib = Library::load(library)?;
    lib.matches(&scenario)?;
    let budget = scenario.planner.budget;
    let answer = lib.answer(&scenario.problem(), budget, &TableCache::new())?;
    let outcome = match answer {
        Some(a) => a.outcome,
        None => Outcome::failed(
            Status::Infeasible { max_depth: None },
            reach_core::planner::Stats::default(),
        ),
    };
    let mut plan = PlanFile::from_outcome(&scenario, "library", &outcome);
    plan.stats.seconds = 0.0;
    if let Err(v) = check_plan(&plan) {
        return Err(exit::InternalError(format!(
            "the library answered with a plan the checker rejects: {v}"
        ))
        .into());
    }
    Ok(Planned {
        scenario,
        outcome,
        plan,
    })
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

/// `48 actions`, with a proved lower bound `48 actions, optimum >= 45 (gap 6.7%)`, or
/// `45 actions, optimal` when the bound meets the plan (the gap is the plan's excess over
/// the bound, relative to the bound).
pub fn actions_and_bound(actions: usize, lower_bound: Option<u32>, reached: bool) -> String {
    match lower_bound.filter(|_| reached) {
        Some(lb) if lb as usize >= actions => format!("{actions} actions, optimal"),
        Some(lb) if lb > 0 => {
            let gap = 100.0 * (actions as f64 - f64::from(lb)) / f64::from(lb);
            format!("{actions} actions, optimum >= {lb} (gap {gap:.1}%)")
        }
        _ => format!("{actions} actions"),
    }
}

/// The one-line summary printed after planning: scenario, planner, the status code (the
/// plan file's `status`, the bench CSV's `status` column), the status in words, figures.
pub fn summary(p: &Planned) -> String {
    let s = &p.outcome.stats;
    let route = p
        .outcome
        .body_route
        .and_then(|r| r.fallback_note(p.scenario.planner.inflate))
        .map(|n| format!("; {n}"))
        .unwrap_or_default();
    // With the objective time, the execution time the planner minimised and the bound on
    // it the planner proved.
    let time = p
        .plan
        .cost_s
        .map(|t| match p.plan.lower_bound_s.filter(|&b| b > 0.0) {
            Some(b) if b >= t => format!(", execution time {t:.6} s, optimal"),
            Some(b) => format!(
                ", execution time {t:.6} s, fastest >= {b:.6} s (gap {:.1}%)",
                100.0 * (t - b) / b
            ),
            None => format!(", execution time {t:.6} s"),
        })
        .unwrap_or_default();
    let success = p
        .plan
        .success
        .map(|s| format!(", success {s:.6}"))
        .unwrap_or_default();
    format!(
        "{}: {} {}: {}: {}{time}{success}, {} subgoals, {} expanded, {:.3} ms{route}",
        p.scenario.name,
        p.plan.planner,
        p.outcome.status.code(),
        p.outcome.message(),
        actions_and_bound(
            s.actions,
            p.outcome.lower_bound,
            p.outcome.status.reaches_goal()
        ),
        s.subgoals,
        s.expanded,
        s.seconds * 1e3
    )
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
        let traj = planned.plan.trajectory().context("--timed")?;
        planned.plan.set_timing(&traj);
    }
    // Under a load or declared grasp strengths, the probability that every grasp holds.
    let p = &planned.plan;
    let loaded = p.world.grasp.is_some()
        || p.robot
            .motion_limits()
            .is_ok_and(|l| l.mass != 0.0 || l.body_load() != [0.0, 0.0]);
    if loaded && p.reached_goal {
        let traj = planned.plan.trajectory().context("success")?;
        planned.plan.set_success(&traj);
    }
    if let Some(out) = &args.output {
        let set = OutputSet::begin([out])?;
        planned.plan.save(set.stage(out))?;
        crate::interrupt::during_commit(|| set.commit())?;
    }
    println!("{}", summary(&planned));
    Ok(exit_code(&planned.outcome.status))
}

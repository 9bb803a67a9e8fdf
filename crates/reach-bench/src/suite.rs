//! The suite: every planner on every scenario, one [`Row`] per run.
//!
//! No threads and no files here: [`run_suite`] takes a `map` function that runs the jobs
//! (the command line passes a rayon pool's parallel map), and results come back in job
//! order, so the CSV ([`crate::table`]) is the same whatever the parallelism, apart from the
//! `seconds` column. Every plan is replayed by the independent checker
//! ([`check_plan`]); the row says whether it passed. The runs of one suite share one
//! pattern-table cache ([`SuiteSpec::tables`]).

use crate::vary::Varied;
use crate::BenchError;
use reach_core::ProfileName;
use reach_core::Scenario;
use reach_core::{check_plan, PlanFile, Solved};
use reach_core::{
    planner_by_name, planner_with_tables, Budget, PlannerSettings, Status, SubgoalStance,
    TableCache,
};
use serde::{Deserialize, Serialize};

/// A planner column: `NAME` or `NAME:STANCE` (`default`, `body_only`, `tailored`), which
/// sets the planner's subgoal stance.
pub fn planner_settings(column: &str) -> Result<PlannerSettings, BenchError> {
    let (name, stance) = match column.split_once(':') {
        Some((n, s)) => {
            let stance = match s {
                "default" => SubgoalStance::Default,
                "body_only" => SubgoalStance::BodyOnly,
                "tailored" => SubgoalStance::Tailored,
                _ => {
                    return Err(BenchError::BadPlanners(format!(
                        "unknown stance `{s}` in `{column}` (known: default, body_only, tailored)"
                    )))
                }
            };
            (n, Some(stance))
        }
        None => (column, None),
    };
    let settings = PlannerSettings {
        name: name.to_string(),
        stance,
        ..PlannerSettings::default()
    };
    planner_by_name(&settings).map_err(|e| BenchError::BadPlanners(e.to_string()))?;
    Ok(settings)
}

/// What to run.
#[derive(Clone, Debug)]
pub struct SuiteSpec {
    /// Planner columns (`NAME` or `NAME:STANCE`, see [`planner_settings`]), in order.
    pub planners: Vec<String>,
    /// The per-run budget (replaces the scenarios' own).
    pub budget: Budget,
    /// A constraint profile for every scenario instead of its own.
    pub constraints: Option<ProfileName>,
    /// The pattern-table cache every run of the suite shares.
    pub tables: TableCache,
    /// Whether to compute each plan's success probability (a design study's `success`
    /// column).
    pub success: bool,
}

impl SuiteSpec {
    /// Checks the planner list: non-empty, known names, no repeats.
    pub fn validate(&self) -> Result<(), BenchError> {
        if self.planners.is_empty() {
            return Err(BenchError::BadPlanners("no planner named".into()));
        }
        for (i, p) in self.planners.iter().enumerate() {
            planner_settings(p)?;
            if self.planners[..i].contains(p) {
                return Err(BenchError::BadPlanners(format!("`{p}` is named twice")));
            }
        }
        Ok(())
    }
}

/// One run: a planner on a scenario (serialised in a shard's manifest, `crate::manifest`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Row {
    /// The values of a design study's varied fields ([`crate::vary`]), in their order;
    /// empty without a study.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub values: Vec<String>,
    /// Scenario name.
    pub scenario: String,
    /// Planner name.
    pub planner: String,
    /// The status code ([`Status::code`](reach_core::Status::code)).
    pub status: String,
    /// Whether the plan reaches the goal.
    pub solved: bool,
    /// Actions of the plan (of the partial plan when not solved).
    pub actions: usize,
    /// Nodes expanded.
    pub expanded: u64,
    /// Stuck recoveries (greedy-recover).
    pub recoveries: u32,
    /// Whether the plan (partial or not) passed the checker.
    pub checked: bool,
    /// The lower bound on the fewest actions the planner proved, if any.
    pub lower_bound: Option<u32>,
    /// The probability that every grasp holds through the plan, for a plan that reaches
    /// the goal under a load or declared grasp strengths (computed only when the suite
    /// asks, [`SuiteSpec::success`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub success: Option<f64>,
    /// Wall time of the solve.
    pub seconds: f64,
}

/// Runs one planner on one scenario and checks the plan.
pub fn run_one(scenario: &Scenario, planner: &str, spec: &SuiteSpec) -> Row {
    let mut sc = scenario.clone();
    if let Some(c) = spec.constraints {
        sc.constraints = c;
    }
    if let Ok(settings) = planner_settings(planner) {
        sc.planner.name = settings.name;
        sc.planner.stance = settings.stance.or(sc.planner.stance);
    }
    sc.planner.budget = spec.budget;
    let fail = |status: &str| Row {
        values: Vec::new(),
        scenario: sc.name.clone(),
        planner: planner.to_string(),
        status: status.to_string(),
        solved: false,
        actions: 0,
        expanded: 0,
        recoveries: 0,
        checked: true,
        lower_bound: None,
        success: None,
        seconds: 0.0,
    };
    // With another profile the start or goal may be illegal; the planner says so.
    let Ok(p) = planner_with_tables(&sc.planner, &spec.tables) else {
        return fail("unknown_planner");
    };
    let outcome = p.solve(&sc.problem(), &spec.budget);
    let plan = PlanFile::from_outcome(&sc, p.name(), &outcome);
    // A start or goal the planner refuses (another profile, a study's heavier robot) has no
    // plan to check: the checker agrees when it refuses the start too.
    let refused = matches!(
        outcome.status,
        Status::InvalidStart(_) | Status::InvalidGoal(_)
    ) && outcome.steps.is_empty();
    let checked = match check_plan(&plan) {
        Ok(_) => true,
        Err(v) => refused && v.step == 0,
    };
    let mut row = Row {
        values: Vec::new(),
        scenario: sc.name.clone(),
        planner: planner.to_string(),
        status: outcome.status.code().to_string(),
        solved: outcome.status.is_solved() && plan.reached_goal,
        actions: outcome.steps.len(),
        expanded: outcome.stats.expanded,
        recoveries: outcome.stats.recoveries,
        checked,
        lower_bound: outcome.lower_bound,
        success: None,
        seconds: outcome.stats.seconds,
    };
    if spec.success && checked {
        // The success `reach plan` records in a plan file, computed the same way.
        let mut solved = Solved {
            scenario: sc,
            outcome,
            plan,
        };
        if solved.record_success().is_ok() {
            row.success = solved.plan.success;
        }
    }
    row
}

/// Runs the suite: for each scenario (in order: a study's scenario at each point, from
/// [`crate::vary::expand`]), each planner (in order); each row carries its scenario's
/// values. `map` runs the jobs and must return their results in job order (a sequential
/// `map`, or rayon's `par_iter().map().collect()`).
pub fn run_suite<M>(scenarios: &[Varied], spec: &SuiteSpec, map: M) -> Vec<Row>
where
    M: FnOnce(&[(usize, usize)], &(dyn Fn(&(usize, usize)) -> Row + Sync)) -> Vec<Row>,
{
    let jobs: Vec<(usize, usize)> = (0..scenarios.len())
        .flat_map(|s| (0..spec.planners.len()).map(move |p| (s, p)))
        .collect();
    let one = |&(s, p): &(usize, usize)| Row {
        values: scenarios[s].values.clone(),
        ..run_one(&scenarios[s].scenario, &spec.planners[p], spec)
    };
    map(&jobs, &one)
}

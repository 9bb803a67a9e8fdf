//! The benchmark suite: every planner on every scenario, one row per run, and a summary.
//!
//! No threads and no files here: [`run_suite`] takes a `map` function that runs the jobs
//! (the command line passes a rayon pool's parallel map), and results come back in job
//! order, so the CSV ([`csv`]) is the same whatever the parallelism, apart from the
//! `seconds` column. Every plan is replayed by the independent checker
//! ([`crate::plan::check_plan`]); the row says whether it passed.
//!
//! Sharding ([`Shard`]) splits the scenario list into `N` contiguous blocks; block `I`
//! (1-based) writes its rows, and only shard 1 writes the header, so `cat shard1.csv
//! shard2.csv ...` is the full suite's CSV.

use crate::plan::check_plan;
use crate::plan::PlanFile;
use crate::planner::{planner_by_name, Budget, PlannerSettings, SubgoalStance};
use crate::scenario::Scenario;
use crate::ProfileName;
use std::fmt::Write as _;
use thiserror::Error;

/// The CSV header (the `seconds` column last, so runs compare by cutting it off).
pub const CSV_HEADER: &str = "scenario,planner,status,actions,expanded,recoveries,checked,seconds";

/// Why a suite cannot run.
#[derive(Debug, Error, PartialEq, Eq)]
#[non_exhaustive]
pub enum BenchError {
    /// `--shard` is not `I/N` with `1 <= I <= N`.
    #[error("--shard `{0}` must be I/N with 1 <= I <= N (for example 1/4)")]
    BadShard(String),
    /// No planner was named, or one twice.
    #[error("--planners: {0}")]
    BadPlanners(String),
    /// The suite holds no scenario.
    #[error("no scenarios to run")]
    Empty,
}

/// A block of the suite: shard `index` (1-based) of `count`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// Which block, from 1.
    pub index: usize,
    /// How many blocks.
    pub count: usize,
}

impl Shard {
    /// The whole suite.
    pub const ALL: Shard = Shard { index: 1, count: 1 };

    /// Parses `I/N`.
    pub fn parse(s: &str) -> Result<Self, BenchError> {
        let bad = || BenchError::BadShard(s.to_string());
        let (i, n) = s.split_once('/').ok_or_else(bad)?;
        let index: usize = i.trim().parse().map_err(|_| bad())?;
        let count: usize = n.trim().parse().map_err(|_| bad())?;
        if index == 0 || count == 0 || index > count {
            return Err(bad());
        }
        Ok(Self { index, count })
    }

    /// The index range of this shard's scenarios among `n` (contiguous, sizes differing by
    /// at most one).
    pub fn range(&self, n: usize) -> std::ops::Range<usize> {
        let lo = n * (self.index - 1) / self.count;
        let hi = n * self.index / self.count;
        lo..hi
    }
}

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

/// One run: a planner on a scenario.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    /// Scenario name.
    pub scenario: String,
    /// Planner name.
    pub planner: String,
    /// The status code ([`Status::code`](crate::planner::Status::code)).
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
        scenario: sc.name.clone(),
        planner: planner.to_string(),
        status: status.to_string(),
        solved: false,
        actions: 0,
        expanded: 0,
        recoveries: 0,
        checked: true,
        seconds: 0.0,
    };
    // With another profile the start or goal may be illegal; the planner says so.
    let Ok(p) = planner_by_name(&sc.planner) else {
        return fail("unknown_planner");
    };
    let outcome = p.solve(&sc.problem(), &spec.budget);
    let plan = PlanFile::from_outcome(&sc, p.name(), &outcome);
    let checked = check_plan(&plan).is_ok();
    Row {
        scenario: sc.name.clone(),
        planner: planner.to_string(),
        status: outcome.status.code().to_string(),
        solved: outcome.status.is_solved() && plan.reached_goal,
        actions: outcome.steps.len(),
        expanded: outcome.stats.expanded,
        recoveries: outcome.stats.recoveries,
        checked,
        seconds: outcome.stats.seconds,
    }
}

/// Runs the suite: for each scenario (in order), each planner (in order). `map` runs the
/// jobs and must return their results in job order (a sequential `map`, or rayon's
/// `par_iter().map().collect()`).
pub fn run_suite<M>(scenarios: &[Scenario], spec: &SuiteSpec, map: M) -> Vec<Row>
where
    M: FnOnce(&[(usize, usize)], &(dyn Fn(&(usize, usize)) -> Row + Sync)) -> Vec<Row>,
{
    let jobs: Vec<(usize, usize)> = (0..scenarios.len())
        .flat_map(|s| (0..spec.planners.len()).map(move |p| (s, p)))
        .collect();
    let one = |&(s, p): &(usize, usize)| run_one(&scenarios[s], &spec.planners[p], spec);
    map(&jobs, &one)
}

/// The rows as CSV, with the header when `header`.
pub fn csv(rows: &[Row], header: bool) -> String {
    let mut out = String::new();
    if header {
        out.push_str(CSV_HEADER);
        out.push('\n');
    }
    for r in rows {
        let _ = writeln!(
            out,
            "{},{},{},{},{},{},{},{:.6}",
            csv_field(&r.scenario),
            csv_field(&r.planner),
            r.status,
            r.actions,
            r.expanded,
            r.recoveries,
            if r.checked { "ok" } else { "FAILED" },
            r.seconds
        );
    }
    out
}

/// A CSV field, quoted when it holds a comma, quote or line break.
fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// One planner's line of the summary.
#[derive(Clone, Debug, PartialEq)]
pub struct PlannerSummary {
    /// Planner name.
    pub planner: String,
    /// Runs.
    pub runs: usize,
    /// Runs that reached the goal.
    pub solved: usize,
    /// Of the scenarios some planner solved, how many this one solved.
    pub solved_of_solvable: usize,
    /// Median over its solved scenarios of its actions divided by the fewest any planner
    /// found there (1 = the best known).
    pub median_ratio: Option<f64>,
    /// Largest such ratio.
    pub max_ratio: Option<f64>,
    /// Median seconds per run.
    pub median_seconds: f64,
    /// 95th percentile of seconds per run (nearest rank).
    pub p95_seconds: f64,
    /// Total seconds over its runs.
    pub total_seconds: f64,
    /// Plans that passed the checker.
    pub checked: usize,
}

/// The summary of a suite.
#[derive(Clone, Debug, PartialEq)]
pub struct Summary {
    /// Scenarios run.
    pub scenarios: usize,
    /// Scenarios some planner solved.
    pub solvable: usize,
    /// Per planner, in the spec's order.
    pub planners: Vec<PlannerSummary>,
}

/// Nearest-rank percentile `q` (0..=1) of sorted values.
fn percentile(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return 0.0;
    }
    let rank = (q * sorted.len() as f64).ceil() as usize;
    sorted[rank.clamp(1, sorted.len()) - 1]
}

/// The median of sorted values (mean of the middle two for an even count).
fn median(sorted: &[f64]) -> Option<f64> {
    let n = sorted.len();
    (n > 0).then(|| {
        if n % 2 == 1 {
            sorted[n / 2]
        } else {
            (sorted[n / 2 - 1] + sorted[n / 2]) / 2.0
        }
    })
}

/// Summarises rows (of one suite run, in any order).
pub fn summarize(rows: &[Row], planners: &[String]) -> Summary {
    use std::collections::BTreeMap;
    let mut best: BTreeMap<&str, usize> = BTreeMap::new();
    let mut names: std::collections::BTreeSet<&str> = Default::default();
    for r in rows {
        names.insert(&r.scenario);
        if r.solved {
            let b = best.entry(&r.scenario).or_insert(r.actions);
            *b = (*b).min(r.actions);
        }
    }
    let planners = planners
        .iter()
        .map(|p| {
            let mine: Vec<&Row> = rows.iter().filter(|r| &r.planner == p).collect();
            let mut ratios: Vec<f64> = mine
                .iter()
                .filter(|r| r.solved)
                .filter_map(|r| {
                    let b = *best.get(r.scenario.as_str())?;
                    Some(if b == 0 {
                        1.0
                    } else {
                        r.actions as f64 / b as f64
                    })
                })
                .collect();
            ratios.sort_by(f64::total_cmp);
            let mut secs: Vec<f64> = mine.iter().map(|r| r.seconds).collect();
            secs.sort_by(f64::total_cmp);
            let solved = mine.iter().filter(|r| r.solved).count();
            PlannerSummary {
                planner: p.clone(),
                runs: mine.len(),
                solved,
                solved_of_solvable: solved,
                median_ratio: median(&ratios),
                max_ratio: ratios.last().copied(),
                median_seconds: median(&secs).unwrap_or(0.0),
                p95_seconds: percentile(&secs, 0.95),
                total_seconds: secs.iter().sum(),
                checked: mine.iter().filter(|r| r.checked).count(),
            }
        })
        .collect();
    Summary {
        scenarios: names.len(),
        solvable: best.len(),
        planners,
    }
}

fn pct(a: usize, b: usize) -> String {
    if b == 0 {
        "-".into()
    } else {
        format!("{:.1}%", 100.0 * a as f64 / b as f64)
    }
}

fn ratio(r: Option<f64>) -> String {
    r.map_or("-".into(), |r| format!("{r:.3}"))
}

impl Summary {
    /// The summary as a markdown table (also readable as plain text).
    pub fn markdown(&self) -> String {
        let mut out = format!(
            "{} scenarios, {} solved by some planner.\n\n\
             | planner | solved | of solvable | actions / best (median) | (max) | median s | p95 s | total s | plans checked |\n\
             |---|---|---|---|---|---|---|---|---|\n",
            self.scenarios, self.solvable
        );
        for p in &self.planners {
            let _ = writeln!(
                out,
                "| {} | {}/{} ({}) | {} | {} | {} | {:.4} | {:.4} | {:.2} | {}/{} |",
                p.planner,
                p.solved,
                p.runs,
                pct(p.solved, p.runs),
                pct(p.solved_of_solvable, self.solvable),
                ratio(p.median_ratio),
                ratio(p.max_ratio),
                p.median_seconds,
                p.p95_seconds,
                p.total_seconds,
                p.checked,
                p.runs
            );
        }
        out
    }

    /// Runs whose plan failed the checker (0 unless a planner is broken).
    pub fn unchecked(&self) -> usize {
        self.planners.iter().map(|p| p.runs - p.checked).sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_split_into_contiguous_blocks() {
        let ranges: Vec<_> = (1..=3)
            .map(|i| Shard { index: i, count: 3 }.range(10))
            .collect();
        assert_eq!(ranges, vec![0..3, 3..6, 6..10]);
        assert_eq!(Shard::parse("2/4"), Ok(Shard { index: 2, count: 4 }));
        for bad in ["0/4", "5/4", "1", "a/b", "1/0", ""] {
            assert_eq!(Shard::parse(bad), Err(BenchError::BadShard(bad.into())));
        }
    }

    #[test]
    fn percentiles_by_nearest_rank() {
        let v: Vec<f64> = (1..=20).map(f64::from).collect();
        assert_eq!(percentile(&v, 0.95), 19.0);
        assert_eq!(median(&v), Some(10.5));
        assert_eq!(median(&[]), None);
    }
}

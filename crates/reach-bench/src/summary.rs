//! The summary of a suite: per planner, how often it solved, how long its plans are
//! against the best known, and how long it took; as a markdown table and as a figure.

use crate::suite::Row;
use reach_render::bars::{self, BarChart, BarRow};
use reach_render::RenderError;
use std::fmt::Write as _;
use std::path::Path;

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
    /// Median over its solved scenarios with a proved lower bound (from any planner) of
    /// its actions divided by the best such bound (1 = proved optimal).
    pub median_bound_ratio: Option<f64>,
    /// Largest such ratio.
    pub max_bound_ratio: Option<f64>,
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
pub(crate) fn median(sorted: &[f64]) -> Option<f64> {
    let n = sorted.len();
    (n > 0).then(|| {
        if n % 2 == 1 {
            sorted[n / 2]
        } else {
            (sorted[n / 2 - 1] + sorted[n / 2]) / 2.0
        }
    })
}

/// A scenario at a point of a study: its values and its name.
type Key<'a> = (&'a [String], &'a str);

fn key(r: &Row) -> Key<'_> {
    (&r.values, &r.scenario)
}

/// Summarises rows (of one suite run, in any order). A scenario at each point of a study
/// counts as a scenario of its own.
pub fn summarize(rows: &[Row], planners: &[String]) -> Summary {
    use std::collections::BTreeMap;
    let mut best: BTreeMap<Key, usize> = BTreeMap::new();
    // The best proved lower bound per scenario: any planner's bound, and an optimal plan's
    // length (its own bound).
    let mut bound: BTreeMap<Key, u32> = BTreeMap::new();
    let mut names: std::collections::BTreeSet<Key> = Default::default();
    for r in rows {
        names.insert(key(r));
        if r.solved {
            let b = best.entry(key(r)).or_insert(r.actions);
            *b = (*b).min(r.actions);
        }
        let proved = r
            .lower_bound
            .or((r.solved && r.status == "optimal").then_some(r.actions as u32));
        if let Some(l) = proved.filter(|&l| l > 0) {
            let b = bound.entry(key(r)).or_insert(l);
            *b = (*b).max(l);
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
                    let b = *best.get(&key(r))?;
                    Some(if b == 0 {
                        1.0
                    } else {
                        r.actions as f64 / b as f64
                    })
                })
                .collect();
            ratios.sort_by(f64::total_cmp);
            let mut bound_ratios: Vec<f64> = mine
                .iter()
                .filter(|r| r.solved)
                .filter_map(|r| Some(r.actions as f64 / f64::from(*bound.get(&key(r))?)))
                .collect();
            bound_ratios.sort_by(f64::total_cmp);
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
                median_bound_ratio: median(&bound_ratios),
                max_bound_ratio: bound_ratios.last().copied(),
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
             | planner | solved | of solvable | actions / best (median) | (max) | actions / best lower bound (median) | (max) | median s | p95 s | total s | plans checked |\n\
             |---|---|---|---|---|---|---|---|---|---|---|\n",
            self.scenarios, self.solvable
        );
        for p in &self.planners {
            let _ = writeln!(
                out,
                "| {} | {}/{} ({}) | {} | {} | {} | {} | {} | {:.4} | {:.4} | {:.2} | {}/{} |",
                p.planner,
                p.solved,
                p.runs,
                pct(p.solved, p.runs),
                pct(p.solved_of_solvable, self.solvable),
                ratio(p.median_ratio),
                ratio(p.max_ratio),
                ratio(p.median_bound_ratio),
                ratio(p.max_bound_ratio),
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

    /// The summary's figure, written as a PNG: per planner, its share of the solvable
    /// scenarios solved and its median and 95th-percentile seconds per run.
    pub fn write_plot(&self, path: &Path, title: &str) -> Result<(), RenderError> {
        let rows: Vec<BarRow> = self
            .planners
            .iter()
            .map(|p| BarRow {
                label: p.planner.clone(),
                share: if self.solvable == 0 {
                    0.0
                } else {
                    p.solved_of_solvable as f64 / self.solvable as f64
                },
                median_seconds: p.median_seconds,
                p95_seconds: p.p95_seconds,
            })
            .collect();
        let chart = BarChart {
            title,
            share_caption: "solved, % of the scenarios some planner solves",
            time_caption: "seconds per run: median (blue), p95 (orange), log",
            rows: &rows,
        };
        bars::write_plot(path, &chart)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percentiles_by_nearest_rank() {
        let v: Vec<f64> = (1..=20).map(f64::from).collect();
        assert_eq!(percentile(&v, 0.95), 19.0);
        assert_eq!(median(&v), Some(10.5));
        assert_eq!(median(&[]), None);
    }

    fn row(scenario: &str, planner: &str, status: &str, actions: usize, lb: Option<u32>) -> Row {
        Row {
            values: Vec::new(),
            scenario: scenario.into(),
            planner: planner.into(),
            status: status.into(),
            solved: true,
            actions,
            expanded: 0,
            recoveries: 0,
            checked: true,
            lower_bound: lb,
            success: None,
            seconds: 0.0,
        }
    }

    #[test]
    fn plans_are_measured_against_the_best_proved_bound() {
        let rows = [
            // a: auto proves 40, astar's optimal 45 is a better bound.
            row("a", "auto", "bounded", 48, Some(40)),
            row("a", "astar", "optimal", 45, None),
            row("a", "greedy", "feasible", 90, None),
            // b: only auto's bound, 20.
            row("b", "auto", "bounded", 25, Some(20)),
            row("b", "astar", "budget_exhausted", 0, Some(18)),
            row("b", "greedy", "feasible", 30, None),
            // c: no bound at all.
            row("c", "greedy", "feasible", 10, None),
        ];
        let names: Vec<String> = ["auto", "astar", "greedy"].map(String::from).to_vec();
        let mut rows = rows.to_vec();
        rows[4].solved = false;
        let s = summarize(&rows, &names);
        let auto = &s.planners[0];
        assert_eq!(
            auto.median_bound_ratio,
            Some((48.0 / 45.0 + 25.0 / 20.0) / 2.0)
        );
        assert_eq!(auto.max_bound_ratio, Some(1.25));
        assert_eq!(s.planners[1].max_bound_ratio, Some(1.0));
        // greedy on c has no bound: only a and b count.
        assert_eq!(s.planners[2].max_bound_ratio, Some(2.0));
        assert_eq!(s.planners[2].median_bound_ratio, Some((2.0 + 1.5) / 2.0));
    }
}

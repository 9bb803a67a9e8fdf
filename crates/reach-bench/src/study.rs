//! A design study's summary ([`crate::vary`]): per point (a combination of the varied
//! fields' values) and planner, the share of runs solved, the median actions and the median
//! success probability of the solved plans; the largest value of the first varied field at
//! which every map, and at least half, was solved; and the figure of all three against the
//! first field (`study.png`, one line per planner and combination of the other fields).

use crate::manifest::SuiteSettings;
use crate::suite::Row;
use crate::vary::{points, Vary};
use reach_render::lines::{self, LineChart, LinePanel, LineSeries};
use reach_render::RenderError;
use std::fmt::Write as _;
use std::path::Path;

/// One planner at one point of the study.
#[derive(Clone, Debug, PartialEq)]
pub struct StudyCell {
    /// The point: an index into each field's values.
    pub point: Vec<usize>,
    /// Planner name.
    pub planner: String,
    /// Runs (one per scenario).
    pub runs: usize,
    /// Runs that reached the goal.
    pub solved: usize,
    /// Median actions of the solved plans.
    pub median_actions: Option<f64>,
    /// Median success probability of the solved plans that have one (a load, a mass or
    /// declared grasps).
    pub median_success: Option<f64>,
}

/// The study's summary.
#[derive(Clone, Debug, PartialEq)]
pub struct Study {
    /// The varied fields, in order.
    pub vary: Vec<Vary>,
    /// Planners, in order.
    pub planners: Vec<String>,
    /// Per point (in [`points`] order), per planner.
    pub cells: Vec<StudyCell>,
}

/// The median of unsorted values.
fn median(mut v: Vec<f64>) -> Option<f64> {
    v.sort_by(f64::total_cmp);
    crate::summary::median(&v)
}

/// The study of a suite's rows; `None` without varied fields.
pub fn study(rows: &[Row], suite: &SuiteSettings) -> Option<Study> {
    if suite.vary.is_empty() {
        return None;
    }
    let mut cells = Vec::new();
    for point in points(&suite.vary) {
        let values: Vec<&str> = suite
            .vary
            .iter()
            .zip(&point)
            .map(|(v, &k)| v.values[k].as_str())
            .collect();
        for planner in &suite.planners {
            let mine: Vec<&Row> = rows
                .iter()
                .filter(|r| &r.planner == planner && r.values == values)
                .collect();
            let solved: Vec<&&Row> = mine.iter().filter(|r| r.solved).collect();
            cells.push(StudyCell {
                point: point.clone(),
                planner: planner.clone(),
                runs: mine.len(),
                solved: solved.len(),
                median_actions: median(solved.iter().map(|r| r.actions as f64).collect()),
                median_success: median(solved.iter().filter_map(|r| r.success).collect()),
            });
        }
    }
    Some(Study {
        vary: suite.vary.clone(),
        planners: suite.planners.clone(),
        cells,
    })
}

/// Where each value of a field lies on the figure's x axis, and whether the values are
/// numbers (else they are categories in the order given).
fn positions(v: &Vary) -> (Vec<f64>, bool) {
    let numbers: Option<Vec<f64>> = v
        .values
        .iter()
        .map(|t| match ron::from_str::<ron::Value>(t) {
            Ok(ron::Value::Number(n)) => Some(n.into_f64()),
            _ => None,
        })
        .collect();
    match numbers {
        Some(n) if n.iter().all(|x| x.is_finite()) => (n, true),
        _ => ((0..v.values.len()).map(|k| k as f64).collect(), false),
    }
}

fn opt(v: Option<f64>, digits: usize) -> String {
    v.map_or("-".into(), |v| format!("{v:.digits$}"))
}

impl Study {
    /// The series of the figure and the sentences: per planner and combination of the
    /// fields after the first, the cells along the first field, with a label.
    fn lines(&self) -> Vec<(String, Vec<&StudyCell>)> {
        let mut out: Vec<(String, Vec<&StudyCell>)> = Vec::new();
        for planner in &self.planners {
            for rest in points(&self.vary[1..]) {
                let along: Vec<&StudyCell> = self
                    .cells
                    .iter()
                    .filter(|c| &c.planner == planner && c.point[1..] == rest[..])
                    .collect();
                let mut label = planner.clone();
                for (v, &k) in self.vary[1..].iter().zip(&rest) {
                    let _ = write!(label, ", {} = {}", v.field, v.values[k]);
                }
                out.push((label, along));
            }
        }
        out
    }

    /// The study as markdown: a table of every cell, and per line along the first field
    /// the largest value at which every map was solved and at which at least half were.
    pub fn markdown(&self) -> String {
        let fields: Vec<&str> = self.vary.iter().map(|v| v.field.as_str()).collect();
        let mut out = format!(
            "Design study: {}.\n\n| {} | planner | solved | median actions | median success |\n|{}---|---|---|---|\n",
            self.vary
                .iter()
                .map(|v| format!("{} = {}", v.field, v.values.join(", ")))
                .collect::<Vec<_>>()
                .join("; "),
            fields.join(" | "),
            "---|".repeat(fields.len())
        );
        for c in &self.cells {
            let values: Vec<&str> = self
                .vary
                .iter()
                .zip(&c.point)
                .map(|(v, &k)| v.values[k].as_str())
                .collect();
            let share = if c.runs == 0 {
                "-".to_string()
            } else {
                format!("{:.1}%", 100.0 * c.solved as f64 / c.runs as f64)
            };
            let _ = writeln!(
                out,
                "| {} | {} | {}/{} ({share}) | {} | {} |",
                values.join(" | "),
                c.planner,
                c.solved,
                c.runs,
                opt(c.median_actions, 1),
                opt(c.median_success, 6)
            );
        }
        let first = &self.vary[0];
        let (at, numeric) = positions(first);
        let order = if numeric {
            ""
        } else {
            " (the last in the order given)"
        };
        out.push('\n');
        for (label, along) in self.lines() {
            let largest = |enough: &dyn Fn(&StudyCell) -> bool| -> String {
                along
                    .iter()
                    .filter(|c| c.runs > 0 && enough(c))
                    .map(|c| c.point[0])
                    .max_by(|&a, &b| at[a].total_cmp(&at[b]))
                    .map_or("no value".into(), |k| format!("`{}`", first.values[k]))
            };
            let _ = writeln!(
                out,
                "{label}: the largest {}{order} at which every map was solved: {}; at which at least half were: {}.",
                first.field,
                largest(&|c| c.solved == c.runs),
                largest(&|c| 2 * c.solved >= c.runs),
            );
        }
        out
    }

    /// The figure, written as a PNG: solve rate, median actions and median success of the
    /// solved plans against the first varied field.
    pub fn write_plot(&self, path: &Path, title: &str) -> Result<(), RenderError> {
        let first = &self.vary[0];
        let (x_at, _) = positions(first);
        let series: Vec<LineSeries> = self
            .lines()
            .into_iter()
            .map(|(label, along)| {
                let mut values = vec![vec![None; first.values.len()]; 3];
                for c in along {
                    let k = c.point[0];
                    values[0][k] = (c.runs > 0).then(|| 100.0 * c.solved as f64 / c.runs as f64);
                    values[1][k] = c.median_actions;
                    values[2][k] = c.median_success;
                }
                LineSeries { label, values }
            })
            .collect();
        let panels = [
            LinePanel {
                caption: "solved, % of the maps",
                range: Some((0.0, 100.0)),
            },
            LinePanel {
                caption: "median actions of the solved plans",
                range: None,
            },
            LinePanel {
                caption: "median success probability of the solved plans",
                range: Some((0.0, 1.0)),
            },
        ];
        lines::write_plot(
            path,
            &LineChart {
                title,
                x_caption: &first.field,
                x_labels: &first.values,
                x_at: &x_at,
                panels: &panels,
                series: &series,
            },
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::manifest::Source;
    use crate::vary::parse_vary;
    use reach_core::Budget;

    fn row(mass: &str, scenario: &str, solved: bool, actions: usize, success: f64) -> Row {
        Row {
            values: vec![mass.into()],
            scenario: scenario.into(),
            planner: "greedy-recover".into(),
            status: if solved { "feasible" } else { "stuck" }.into(),
            solved,
            actions,
            expanded: 0,
            recoveries: 0,
            checked: true,
            lower_bound: None,
            success: solved.then_some(success),
            seconds: 0.0,
        }
    }

    #[test]
    fn the_largest_value_every_map_and_half_the_maps_are_solved_at() {
        let suite = SuiteSettings {
            scenarios: 2,
            source: Source::Generated {
                first_seed: 0,
                anchor_density: None,
            },
            planners: vec!["greedy-recover".into()],
            constraints: None,
            budget: Budget::default(),
            no_timing: true,
            // Given out of order: "largest" is by number, not position.
            vary: vec![parse_vary("robot.mass=10.4,2,20,5").unwrap()],
        };
        let rows = [
            row("10.4", "a", true, 30, 0.9),
            row("10.4", "b", false, 3, 0.0),
            row("2", "a", true, 20, 1.0),
            row("2", "b", true, 24, 0.99),
            row("20", "a", false, 1, 0.0),
            row("20", "b", false, 1, 0.0),
            row("5", "a", true, 22, 0.98),
            row("5", "b", true, 26, 0.96),
        ];
        let s = study(&rows, &suite).unwrap();
        assert_eq!(s.cells.len(), 4);
        assert_eq!(s.cells[1].median_actions, Some(22.0));
        assert_eq!(s.cells[1].median_success, Some(0.995));
        let md = s.markdown();
        assert!(
            md.contains("| 10.4 | greedy-recover | 1/2 (50.0%) | 30.0 | 0.900000 |"),
            "{md}"
        );
        assert!(
            md.contains(
                "greedy-recover: the largest robot.mass at which every map was solved: `5`; at which at least half were: `10.4`."
            ),
            "{md}"
        );
        assert!(study(
            &rows,
            &SuiteSettings {
                vary: vec![],
                ..suite
            }
        )
        .is_none());
    }
}

//! The rows as CSV, written by the `csv` crate: one row per run, the `seconds` column last
//! so that runs compare by cutting it off.

use crate::suite::Row;

/// The CSV header.
pub const CSV_HEADER: &str =
    "scenario,planner,status,actions,expanded,recoveries,checked,lower_bound,seconds";

/// The rows as CSV, with the header when `header` (fields quoted only where they must be:
/// a comma, a quote or a line break).
pub fn csv(rows: &[Row], header: bool) -> String {
    let mut w = csv::WriterBuilder::new()
        .has_headers(false)
        .from_writer(Vec::new());
    if header {
        w.write_record(CSV_HEADER.split(','))
            .expect("writing to memory");
    }
    for r in rows {
        w.write_record([
            r.scenario.clone(),
            r.planner.clone(),
            r.status.clone(),
            r.actions.to_string(),
            r.expanded.to_string(),
            r.recoveries.to_string(),
            if r.checked { "ok" } else { "FAILED" }.to_string(),
            r.lower_bound.map_or(String::new(), |b| b.to_string()),
            format!("{:.6}", r.seconds),
        ])
        .expect("writing to memory");
    }
    let bytes = w.into_inner().expect("writing to memory");
    String::from_utf8(bytes).expect("CSV of UTF-8 fields is UTF-8")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(scenario: &str) -> Row {
        Row {
            scenario: scenario.into(),
            planner: "greedy".into(),
            status: "feasible".into(),
            solved: true,
            actions: 12,
            expanded: 34,
            recoveries: 0,
            checked: true,
            lower_bound: None,
            seconds: 0.25,
        }
    }

    #[test]
    fn fields_are_quoted_only_where_they_must_be() {
        let rows = [
            row("plain"),
            row("with,comma"),
            row("say \"hi\""),
            row("two\nlines"),
        ];
        assert_eq!(
            csv(&rows, true),
            "scenario,planner,status,actions,expanded,recoveries,checked,lower_bound,seconds\n\
             plain,greedy,feasible,12,34,0,ok,,0.250000\n\
             \"with,comma\",greedy,feasible,12,34,0,ok,,0.250000\n\
             \"say \"\"hi\"\"\",greedy,feasible,12,34,0,ok,,0.250000\n\
             \"two\nlines\",greedy,feasible,12,34,0,ok,,0.250000\n"
        );
        assert_eq!(
            csv(&rows[..1], false),
            "plain,greedy,feasible,12,34,0,ok,,0.250000\n"
        );
    }
}

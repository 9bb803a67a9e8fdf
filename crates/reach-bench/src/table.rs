//! The rows as CSV, written by the `csv` crate: one row per run, the `seconds` column last
//! so that runs compare by cutting it off. A design study ([`crate::vary`]) adds a column
//! per varied field, named after it, first, and `success` before `seconds`; without one the
//! columns are [`CSV_HEADER`]'s.

use crate::suite::Row;

/// The CSV header.
pub const CSV_HEADER: &str =
    "scenario,planner,status,actions,expanded,recoveries,checked,lower_bound,seconds";

/// The rows as CSV, with the header when `header` (fields quoted only where they must be:
/// a comma, a quote or a line break). `varied` names a study's fields (empty without one).
pub fn csv(rows: &[Row], varied: &[String], header: bool) -> String {
    let mut w = csv::WriterBuilder::new()
        .has_headers(false)
        .from_writer(Vec::new());
    let study = !varied.is_empty();
    if header {
        let mut names: Vec<&str> = varied.iter().map(String::as_str).collect();
        names.extend(CSV_HEADER.split(','));
        if study {
            names.insert(names.len() - 1, "success");
        }
        w.write_record(names).expect("writing to memory");
    }
    for r in rows {
        let mut fields: Vec<String> = r.values.clone();
        fields.extend([
            r.scenario.clone(),
            r.planner.clone(),
            r.status.clone(),
            r.actions.to_string(),
            r.expanded.to_string(),
            r.recoveries.to_string(),
            if r.checked { "ok" } else { "FAILED" }.to_string(),
            r.lower_bound.map_or(String::new(), |b| b.to_string()),
        ]);
        if study {
            fields.push(r.success.map_or(String::new(), |s| format!("{s:.6}")));
        }
        fields.push(format!("{:.6}", r.seconds));
        w.write_record(fields).expect("writing to memory");
    }
    let bytes = w.into_inner().expect("writing to memory");
    String::from_utf8(bytes).expect("CSV of UTF-8 fields is UTF-8")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(scenario: &str) -> Row {
        Row {
            values: Vec::new(),
            scenario: scenario.into(),
            planner: "greedy".into(),
            status: "feasible".into(),
            solved: true,
            actions: 12,
            expanded: 34,
            recoveries: 0,
            checked: true,
            lower_bound: None,
            success: None,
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
            csv(&rows, &[], true),
            "scenario,planner,status,actions,expanded,recoveries,checked,lower_bound,seconds\n\
             plain,greedy,feasible,12,34,0,ok,,0.250000\n\
             \"with,comma\",greedy,feasible,12,34,0,ok,,0.250000\n\
             \"say \"\"hi\"\"\",greedy,feasible,12,34,0,ok,,0.250000\n\
             \"two\nlines\",greedy,feasible,12,34,0,ok,,0.250000\n"
        );
        assert_eq!(
            csv(&rows[..1], &[], false),
            "plain,greedy,feasible,12,34,0,ok,,0.250000\n"
        );
    }

    #[test]
    fn a_study_adds_its_fields_first_and_success_before_seconds() {
        let mut a = row("a");
        a.values = vec!["5".into(), "(0.0,-1.0)".into()];
        a.success = Some(0.987_654_321);
        let mut b = row("a");
        b.values = vec!["10.4".into(), "(0.0,-1.0)".into()];
        b.solved = false;
        let varied = ["robot.mass".to_string(), "robot.gravity".to_string()];
        assert_eq!(
            csv(&[a, b], &varied, true),
            "robot.mass,robot.gravity,scenario,planner,status,actions,expanded,recoveries,checked,lower_bound,success,seconds\n\
             5,\"(0.0,-1.0)\",a,greedy,feasible,12,34,0,ok,,0.987654,0.250000\n\
             10.4,\"(0.0,-1.0)\",a,greedy,feasible,12,34,0,ok,,,0.250000\n"
        );
    }
}

//! Overrides of a scenario's planner settings: `reach plan`'s flags and the keyword
//! arguments of Python's `Scenario.plan`, applied by this one function so that the two can
//! never differ.

use super::{Scenario, ScenarioError};
use crate::planner::planner_by_name;
use thiserror::Error;

/// Values to put in place of a scenario's own; `None` keeps the scenario's.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PlannerOverrides {
    /// `planner.name`.
    pub planner: Option<String>,
    /// `constraints`: a profile name.
    pub constraints: Option<String>,
    /// `planner.inflate`.
    pub inflate: Option<u32>,
    /// `planner.budget.max_expansions`.
    pub max_expansions: Option<u64>,
    /// `planner.budget.max_seconds`.
    pub max_seconds: Option<f64>,
    /// `planner.budget.max_memory_mb`.
    pub max_memory_mb: Option<u64>,
    /// `planner.weight`.
    pub weight: Option<f64>,
    /// `planner.max_depth`.
    pub max_depth: Option<u32>,
    /// `planner.objective`: `actions`, `time` or `risk`.
    pub objective: Option<String>,
    /// `planner.min_success`: the least success probability of a plan (0 to 1).
    pub min_success: Option<f64>,
}

/// Why overrides were refused.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum OverrideError {
    /// A value names nothing known (`option` is the option's name: `planner`,
    /// `constraints`, `objective`).
    #[error("{message}")]
    Unknown {
        /// The option.
        option: &'static str,
        /// What is wrong.
        message: String,
    },
    /// The scenario with the overrides in place is invalid.
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
}

impl PlannerOverrides {
    /// Puts the overrides in place and validates the scenario again (`origin` names it in
    /// errors).
    pub fn apply(&self, scenario: &mut Scenario, origin: &str) -> Result<(), OverrideError> {
        let unknown = |option, e: &dyn std::fmt::Display| OverrideError::Unknown {
            option,
            message: e.to_string(),
        };
        if let Some(p) = &self.planner {
            scenario.planner.name = p.clone();
            planner_by_name(&scenario.planner).map_err(|e| unknown("planner", &e))?;
        }
        if let Some(c) = &self.constraints {
            scenario.constraints = c.parse().map_err(|e| unknown("constraints", &e))?;
        }
        if let Some(i) = self.inflate {
            scenario.planner.inflate = i;
        }
        if let Some(o) = &self.objective {
            scenario.planner.objective = Some(o.parse().map_err(|e| unknown("objective", &e))?);
        }
        scenario.planner.weight = self.weight.or(scenario.planner.weight);
        scenario.planner.min_success = self.min_success.or(scenario.planner.min_success);
        scenario.planner.max_depth = self.max_depth.or(scenario.planner.max_depth);
        let b = &mut scenario.planner.budget;
        b.max_expansions = self.max_expansions.or(b.max_expansions);
        b.max_seconds = self.max_seconds.or(b.max_seconds);
        b.max_memory_mb = self.max_memory_mb.or(b.max_memory_mb);
        scenario.validate(origin)?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SMALL: &str = r#"Scenario(name: "t", world: (width: 10, height: 10),
        robot: (max_reach: 5.0), start: (body: (1, 1)), goal: (body: (8, 8)))"#;

    #[test]
    fn every_option_lands_in_its_setting_and_unknown_names_say_which_option() {
        let mut sc = Scenario::from_ron(SMALL, "t").unwrap();
        let o = PlannerOverrides {
            planner: Some("astar".into()),
            constraints: Some("strict".into()),
            inflate: Some(3),
            max_expansions: Some(7),
            max_seconds: Some(2.5),
            max_memory_mb: Some(64),
            weight: Some(1.5),
            max_depth: None,
            objective: Some("time".into()),
            min_success: Some(0.5),
        };
        o.apply(&mut sc, "t").unwrap();
        // A depth limit bounds actions, so it goes with the actions objective.
        let depth = PlannerOverrides {
            max_depth: Some(9),
            objective: Some("actions".into()),
            ..o.clone()
        };
        let mut deep = sc.clone();
        depth.apply(&mut deep, "t").unwrap();
        assert_eq!(deep.planner.max_depth, Some(9));
        let p = &sc.planner;
        assert_eq!(
            (p.name.as_str(), p.inflate, sc.constraints.as_str()),
            ("astar", 3, "strict")
        );
        assert_eq!((p.weight, p.max_depth), (Some(1.5), None));
        assert_eq!(p.min_success, Some(0.5));
        assert_eq!(p.objective, Some(crate::ObjectiveName::Time));
        assert_eq!(
            (
                p.budget.max_expansions,
                p.budget.max_seconds,
                p.budget.max_memory_mb
            ),
            (Some(7), Some(2.5), Some(64))
        );
        for (o, option) in [
            (
                PlannerOverrides {
                    objective: Some("speed".into()),
                    ..Default::default()
                },
                "objective",
            ),
            (
                PlannerOverrides {
                    planner: Some("nope".into()),
                    ..Default::default()
                },
                "planner",
            ),
        ] {
            match o.apply(&mut sc, "t") {
                Err(OverrideError::Unknown { option: got, .. }) => assert_eq!(got, option),
                other => panic!("{other:?}"),
            }
        }
    }
}

//! reach-core's integration tests, one test binary (one link instead of one per file). A
//! module's tests are picked by its path: `cargo test -p reach-core --test all exact::`.

mod auto_anytime;
mod body_route;
mod budgets;
mod checker;
mod constraints;
mod exact;
mod exact_claims;
mod greedy;
mod greedy_recover;
mod layering;
mod library;
mod motion;
mod motion_ruckig;
mod motion_study;
mod motion_success;
mod planners_property;
mod reference_model;
mod risk_objective;
mod root_api;
mod scenario_errors;
mod simulate;
mod strict_plans;
mod subgoal_stances;
mod support;
mod time_objective;

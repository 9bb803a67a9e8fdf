//! Prints a scenario's greedy outcome and body path (a debugging aid).
use reach_core::planner::*;
use reach_core::scenario::Scenario;
fn main() {
    for name in std::env::args().skip(1) {
        let sc = Scenario::load(std::path::Path::new(&name)).expect("scenario");
        let pl = planner_by_name(&sc.planner).expect("planner");
        let o = pl.solve(&sc.problem(), &Budget::default());
        let path: Vec<_> = o.body_path.iter().map(|c| (c.x, c.y)).collect();
        println!(
            "{name}: {} ({} actions)\npath {path:?}",
            o.status,
            o.steps.len()
        );
    }
}

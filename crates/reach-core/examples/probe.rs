use reach_core::planner::*;
use reach_core::scenario::Scenario;
fn main() {
    for name in std::env::args().skip(1) {
        let sc = Scenario::load(std::path::Path::new(&name)).unwrap();
        let p = sc.problem();
        let pl = planner_by_name(&sc.planner).unwrap();
        let o = pl.solve(&p, &Budget::default());
        println!(
            "{name}: {} actions={} path={} subgoals={:?} stats={:?}",
            o.status,
            o.steps.len(),
            o.body_path.len(),
            o.subgoals.iter().map(|s| s.body).collect::<Vec<_>>(),
            o.stats
        );
    }
}

//! Prints `auto`'s events with their times (a debugging aid): `auto_trace SECONDS FILE...`.
use reach_core::planner::*;
use reach_core::scenario::Scenario;
use std::time::Instant;
fn main() {
    let mut args = std::env::args().skip(1);
    let secs: f64 = args.next().expect("seconds").parse().expect("seconds");
    for name in args {
        let sc = Scenario::load(std::path::Path::new(&name)).expect("scenario");
        let p = sc.problem();
        let t0 = Instant::now();
        let term = Termination::start(Budget {
            max_seconds: Some(secs),
            ..Budget::default()
        });
        let o = Auto::default().solve_anytime(&p, &term, &mut |e| {
            eprintln!(
                "{:8.3} {:>4} {:>4} {}",
                t0.elapsed().as_secs_f64(),
                if e.has_plan { e.plan.len() } else { 0 },
                e.lower_bound,
                e.source
            )
        });
        println!(
            "{name}: {} {} actions, lb {:?}, {} expanded, {:.3} s",
            o.status,
            o.steps.len(),
            o.lower_bound,
            o.stats.expanded,
            t0.elapsed().as_secs_f64()
        );
    }
}

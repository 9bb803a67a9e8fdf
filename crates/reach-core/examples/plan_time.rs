//! Prints each plan file's actions and execution time under the default motion model, as
//! the time objective counts it (each action's duration rounded up to the microsecond):
//! `cargo run --release -p reach-core --example plan_time -- PLAN.json ...`. Used for the
//! action-optimal versus time-optimal table of `docs/motion.md`.

use reach_core::motion::Limits;
use reach_core::plan::{plan_micros, PlanFile};
use std::path::Path;

fn main() {
    for arg in std::env::args().skip(1) {
        match PlanFile::load(Path::new(&arg)) {
            Ok(p) => {
                let lim = Limits::defaults(&p.robot);
                let t = plan_micros(&lim, p.start, &p.steps) as f64 / 1e6;
                println!(
                    "{arg}\t{}\t{}\t{}\t{t:.6}",
                    p.status,
                    p.reached_goal,
                    p.steps.len()
                );
            }
            Err(e) => println!("{arg}\terror: {e}"),
        }
    }
}

//! `reach`: plan ReachBot motions on a grid, check plans, render them.
//!
//! Thin by design: argument parsing and wiring; the work is in `reach-core` and
//! `reach-render`. Every error is printed once, as one paragraph: exit code 2 for bad input,
//! 5 for a failure of the machine (disk full, no permission), 4 for a bug (a plan the checker rejects, or a panic, caught by the hook below).

mod bench_cmd;
mod check_cmd;
mod exit;
mod fault;
mod gen_cmd;
mod interrupt;
mod library_cmd;
mod plan_cmd;
mod progress;
mod render_cmd;
mod simulate_cmd;
mod trajectory_cmd;
mod view_cmd;

use clap::{Parser, Subcommand};
use std::panic::AssertUnwindSafe;
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, Ordering};

/// Task-and-motion planner for ReachBot, a climbing robot with four extendable booms.
#[derive(Parser, Debug)]
#[command(
    name = "reach",
    version,
    about,
    long_about = None,
    after_help = "Exit codes: 0 plan found, plan valid, frames equal; 1 no plan, plan invalid, \
                  frames differ; 2 bad input or usage; 3 budget exhausted; 4 internal error \
                  (a bug in reach: please report it); 5 the machine refused (disk full, \
                  permission denied, read-only folder, output locked by another run: the \
                  previous outputs are left whole)."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Plan a scenario; write the plan (-o FILE.json|.ron) and print a summary.
    /// Exit 0 plan found, 1 no plan, 2 bad input, 3 budget exhausted, 4 internal error.
    Plan(plan_cmd::PlanArgs),
    /// Replay a plan file against its world and rules, and/or verify a trajectory file
    /// against its limits (--trajectory). Exit 0 valid, 1 invalid, 2 bad input.
    Check(check_cmd::CheckArgs),
    /// Time a plan under its robot's physical model: write the sampled trajectory
    /// (-o FILE.json|FILE.csv) and print its execution time. Exit 0 within the model, 1 the
    /// plan breaks the model (or is invalid), 2 bad input.
    Trajectory(trajectory_cmd::TrajectoryArgs),
    /// Draw a plan (or a scenario, planned first) as a GIF (-o), frame PNGs (--frames) and
    /// an SVG overview figure (--svg).
    Render(render_cmd::RenderArgs),
    /// Write a plan as one self-contained HTML page (-o FILE.html): the plan animated along
    /// its trajectory, a scrubber, the boom lengths and tensions. Exit 0 written, 1 the plan
    /// is invalid, 2 bad input.
    View(view_cmd::ViewArgs),
    /// Plan and render a scenario: out/NAME.gif, out/NAME/frames/, out/NAME.plan.json.
    Run(render_cmd::RunArgs),
    /// Compare two folders of frame PNGs. Exit 0 same, 1 pixels differ, 2 frames missing,
    /// extra, of another size or unreadable.
    Diff(render_cmd::DiffArgs),
    /// Write seeded random scenarios (the same seed gives the same file). Exit 0, 2 bad input.
    Gen(gen_cmd::GenArgs),
    /// Run planners on a suite of scenarios: CSV, summary table and plot. Exit 0, 2 bad
    /// input, 4 when a plan fails the checker (a bug).
    Bench(bench_cmd::BenchArgs),
    /// Precompute (build) or refresh (update) a plan library of a world's stations.
    /// Exit 0, 2 bad input.
    Library(library_cmd::LibraryArgs),
    /// Execute a plan many times with grasps that may slip, re-planning after each slip:
    /// DIR/trials.csv, DIR/summary.md, DIR/success.svg. Exit 0, 2 bad input.
    Simulate(simulate_cmd::SimulateArgs),
}

fn run(cli: Cli) -> anyhow::Result<u8> {
    fault::panic_if_injected("panic");
    match &cli.command {
        Command::Plan(a) => plan_cmd::run(a),
        Command::Check(a) => check_cmd::run(a),
        Command::Trajectory(a) => trajectory_cmd::run(a),
        Command::Render(a) => render_cmd::render(a),
        Command::View(a) => view_cmd::run(a),
        Command::Run(a) => render_cmd::run(a),
        Command::Diff(a) => render_cmd::diff(a),
        Command::Gen(a) => gen_cmd::run(a),
        Command::Bench(a) => bench_cmd::run(a),
        Command::Library(a) => library_cmd::run(a),
        Command::Simulate(a) => simulate_cmd::run(a),
    }
}

/// The error and its causes as one line, each cause once: library errors already quote
/// their cause in their own message, so a cause whose text is already there is skipped.
fn one_paragraph(e: &anyhow::Error) -> String {
    let mut text = String::new();
    for cause in e.chain() {
        let part = cause.to_string();
        if text.contains(&part) {
            continue;
        }
        if !text.is_empty() {
            text.push_str(": ");
        }
        text.push_str(&part);
    }
    // A writer names the staged path it wrote; the user asked for the final one.
    reach_core::final_names(&text)
}

/// Set when the panic was `println!` finding stdout closed (`reach bench | head -1`).
static STDOUT_CLOSED: AtomicBool = AtomicBool::new(false);

/// A panic is a bug: print one paragraph asking for a report (the first panic only, when
/// several threads panic), never a backtrace; `main` then exits [`exit::INTERNAL_ERROR`].
/// The one panic that is not a bug, stdout closed by its reader, is a write error.
fn install_panic_hook() {
    static REPORTED: AtomicBool = AtomicBool::new(false);
    std::panic::set_hook(Box::new(|info| {
        if REPORTED.swap(true, Ordering::SeqCst) {
            return;
        }
        let payload = info.payload();
        let what = payload
            .downcast_ref::<&str>()
            .copied()
            .or_else(|| payload.downcast_ref::<String>().map(String::as_str))
            .unwrap_or("unknown cause");
        if what.starts_with("failed printing to stdout") && what.contains("Broken pipe") {
            STDOUT_CLOSED.store(true, Ordering::SeqCst);
            eprintln!("reach: error: stdout was closed before the output was written");
            return;
        }
        let place = info
            .location()
            .map_or(String::new(), |l| format!(" ({}:{})", l.file(), l.line()));
        eprintln!(
            "reach: internal error: the program stopped on an unexpected condition: {}{place}; {}",
            what.split_whitespace().collect::<Vec<_>>().join(" "),
            exit::REPORT_REQUEST
        );
    }));
}

fn main() -> ExitCode {
    install_panic_hook();
    match std::panic::catch_unwind(AssertUnwindSafe(parse_and_run)) {
        Ok(code) => code,
        Err(_) if STDOUT_CLOSED.load(Ordering::SeqCst) => exit::code(exit::BAD_INPUT),
        Err(_) => exit::code(exit::INTERNAL_ERROR),
    }
}

fn parse_and_run() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            // Help and version go to stdout with exit 0; usage errors exit 2.
            let _ = e.print();
            return exit::code(if e.use_stderr() {
                exit::BAD_INPUT
            } else {
                exit::SUCCESS
            });
        }
    };
    match run(cli) {
        Ok(code) => exit::code(code),
        Err(e) if e.downcast_ref::<exit::InternalError>().is_some() => {
            eprintln!("reach: {}", one_paragraph(&e));
            exit::code(exit::INTERNAL_ERROR)
        }
        Err(e) => {
            eprintln!("reach: error: {}", one_paragraph(&e));
            exit::code(if exit::is_machine_failure(&e) {
                exit::MACHINE
            } else {
                exit::BAD_INPUT
            })
        }
    }
}

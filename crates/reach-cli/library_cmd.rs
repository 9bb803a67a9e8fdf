//! `reach library build|update`: precompute a world's station-to-station plans
//! (`docs/library.md`).

use anyhow::Result;
use clap::{Args, Subcommand};
use reach_core::Scenario;
use reach_core::TableCache;
use reach_core::{Library, Work};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// `reach library` arguments.
#[derive(Args, Debug)]
pub struct LibraryArgs {
    #[command(subcommand)]
    command: LibraryCommand,
}

#[derive(Subcommand, Debug)]
enum LibraryCommand {
    /// Plan the optimal plan between every ordered pair of the scenario's stations (astar,
    /// each plan re-checked) and write the library file (-o).
    Build {
        /// Scenario file (.ron) whose world lists `stations`.
        scenario: PathBuf,
        /// Where to write the library.
        #[arg(short, long, value_name = "FILE")]
        output: PathBuf,
    },
    /// After a change of the world (an anchor lost, an obstacle added), plan again only the
    /// entries the change breaks; writes FILE again (or -o).
    Update {
        /// The library file.
        library: PathBuf,
        /// The changed scenario (same robot and profile).
        scenario: PathBuf,
        /// Where to write the updated library (default: over FILE).
        #[arg(short, long, value_name = "FILE")]
        output: Option<PathBuf>,
    },
}

/// Writes a library: one function, so the output path can move to a staged output set.
fn write_library(lib: &Library, path: &Path) -> Result<()> {
    lib.save(path)?;
    Ok(())
}

fn report(lib: &Library, work: &Work, seconds: f64, path: &Path) -> String {
    let bytes = lib.to_bytes().len();
    format!(
        "{}: {} stations, {} entries ({} planned by astar, {} kept), {} expanded, {:.3} s, {} bytes written to {}",
        lib.scenario,
        lib.world.stations.len(),
        lib.entries.len(),
        work.recomputed,
        work.kept,
        work.expanded,
        seconds,
        bytes,
        path.display()
    )
}

/// Runs `reach library`.
pub fn run(args: &LibraryArgs) -> Result<u8> {
    let tables = TableCache::new();
    let clock = Instant::now();
    match &args.command {
        LibraryCommand::Build { scenario, output } => {
            let sc = Scenario::load(scenario)?;
            let (lib, work) = Library::build(&sc, sc.planner.budget, &tables)?;
            write_library(&lib, output)?;
            println!(
                "{}",
                report(&lib, &work, clock.elapsed().as_secs_f64(), output)
            );
        }
        LibraryCommand::Update {
            library,
            scenario,
            output,
        } => {
            let old = Library::load(library)?;
            let sc = Scenario::load(scenario)?;
            let (lib, work) = old.update(&sc, sc.planner.budget, &tables)?;
            let out = output.as_ref().unwrap_or(library);
            write_library(&lib, out)?;
            if let Some(why) = &work.full_reason {
                println!("every entry planned again: {why}");
            }
            println!(
                "{}",
                report(&lib, &work, clock.elapsed().as_secs_f64(), out)
            );
        }
    }
    Ok(crate::exit::SUCCESS)
}

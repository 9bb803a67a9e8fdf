//! `reach bench`: every planner on every scenario, in parallel (rayon); a CSV, a markdown
//! summary and a plot (the work is `reach_bench`'s; see `docs/bench.md`).

use crate::exit;
use crate::gen_cmd::flag_error;
use anyhow::{anyhow, bail, Context, Result};
use clap::Args;
use rayon::prelude::*;
use reach_bench::generate::{generate, GenSettings};
use reach_bench::shard::Shard;
use reach_bench::suite::{run_suite, Row, SuiteSpec};
use reach_bench::summary::summarize;
use reach_bench::table::csv;
use reach_bench::BenchError;
use reach_core::planner::{Budget, TableCache};
use reach_core::scenario::files::write_atomic;
use reach_core::scenario::Scenario;
use reach_core::ProfileName;
use std::path::{Path, PathBuf};

/// Most scenarios one suite runs.
pub const MAX_SCENARIOS: u64 = 100_000;

/// `reach bench` arguments.
#[derive(Args, Debug, Clone)]
pub struct BenchArgs {
    /// Folder of scenario files (every `*.ron`, in file-name order).
    #[arg(value_name = "DIR", conflicts_with = "gen")]
    pub dir: Option<PathBuf>,
    /// Generate the suite instead: seeds SEED..SEED+COUNT with `reach gen`'s defaults
    /// (and --anchor-density, --constraints).
    #[arg(long, value_name = "SEED,COUNT")]
    pub gen: Option<String>,
    /// Anchor density of generated maps.
    #[arg(long, value_name = "D", requires = "gen")]
    pub anchor_density: Option<f64>,
    /// Planners, comma-separated, in column order.
    #[arg(
        long,
        value_name = "LIST",
        default_value = "greedy,greedy-recover,hybrid,astar"
    )]
    pub planners: String,
    /// Constraint profile for every scenario (and for generating) instead of its own.
    #[arg(long, value_name = "NAME")]
    pub constraints: Option<String>,
    /// Runs at once [default: the number of cores].
    #[arg(long, value_name = "J")]
    pub jobs: Option<usize>,
    /// Run only block I of N of the scenarios (1-based); only shard 1 writes the CSV header,
    /// so the shards' CSVs concatenate (in shard order) to the whole suite's.
    #[arg(long, value_name = "I/N")]
    pub shard: Option<String>,
    /// Folder for bench.csv, summary.md and bench.png (created if missing).
    #[arg(long, value_name = "DIR", default_value = "bench-out")]
    pub out: PathBuf,
    /// Per-run time limit, in seconds.
    #[arg(long, value_name = "S", default_value_t = 10.0)]
    pub max_seconds: f64,
    /// Per-run expansion limit [default: none].
    #[arg(long, value_name = "N")]
    pub max_expansions: Option<u64>,
    /// Per-run memory limit, in MiB.
    #[arg(long, value_name = "M", default_value_t = 1024)]
    pub max_memory_mb: u64,
    /// Write 0 in the seconds column (byte-identical CSVs from run to run).
    #[arg(long)]
    pub no_timing: bool,
}

fn parse_gen(s: &str) -> Result<(u64, u64)> {
    let bad =
        || anyhow::anyhow!("--gen `{s}` must be SEED,COUNT with COUNT from 1 to {MAX_SCENARIOS}");
    let (a, b) = s.split_once(',').ok_or_else(bad)?;
    let seed: u64 = a.trim().parse().map_err(|_| bad())?;
    let count: u64 = b.trim().parse().map_err(|_| bad())?;
    if count == 0 || count > MAX_SCENARIOS || seed.checked_add(count - 1).is_none() {
        return Err(bad());
    }
    Ok((seed, count))
}

fn load_dir(dir: &Path) -> Result<Vec<Scenario>> {
    let entries = std::fs::read_dir(dir)
        .with_context(|| format!("{}: cannot read the folder", dir.display()))?;
    let mut paths: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "ron") && p.is_file())
        .collect();
    paths.sort();
    if paths.is_empty() {
        bail!("{}: no .ron scenario files", dir.display());
    }
    if paths.len() as u64 > MAX_SCENARIOS {
        bail!("{}: more than {MAX_SCENARIOS} scenarios", dir.display());
    }
    paths
        .iter()
        .map(|p| Scenario::load(p).map_err(anyhow::Error::from))
        .collect()
}

fn scenarios(args: &BenchArgs, constraints: Option<ProfileName>) -> Result<Vec<Scenario>> {
    match (&args.dir, &args.gen) {
        (Some(dir), None) => load_dir(dir),
        (None, Some(g)) => {
            let (seed, count) = parse_gen(g)?;
            let settings = GenSettings {
                anchor_density: args.anchor_density,
                constraints: constraints.unwrap_or(ProfileName::Paper),
                ..GenSettings::default()
            };
            settings.validate().map_err(flag_error)?;
            (seed..seed + count)
                .map(|s| generate(&settings, s).map_err(flag_error))
                .collect()
        }
        _ => bail!("give a folder of scenarios or --gen SEED,COUNT"),
    }
}

/// Runs `reach bench`. Exit 0, or 4 (a bug) when some plan failed the checker.
pub fn run(args: &BenchArgs) -> Result<u8> {
    let constraints: Option<ProfileName> = args
        .constraints
        .as_deref()
        .map(str::parse)
        .transpose()
        .context("--constraints")?;
    let spec = SuiteSpec {
        planners: args
            .planners
            .split(',')
            .map(|p| p.trim().to_string())
            .filter(|p| !p.is_empty())
            .collect(),
        budget: Budget {
            max_expansions: args.max_expansions,
            max_seconds: Some(args.max_seconds),
            max_memory_mb: Some(args.max_memory_mb),
        },
        constraints,
        tables: TableCache::new(),
    };
    spec.validate().context("--planners")?;
    if !(args.max_seconds.is_finite() && args.max_seconds > 0.0) {
        bail!(
            "--max-seconds {} must be a positive number",
            args.max_seconds
        );
    }
    if args.max_expansions == Some(0) || args.max_memory_mb == 0 {
        bail!("--max-expansions and --max-memory-mb must be at least 1");
    }
    if args.jobs == Some(0) {
        bail!("--jobs must be at least 1");
    }
    let shard = match &args.shard {
        Some(s) => Shard::parse(s).map_err(|e| anyhow!("--shard {e}"))?,
        None => Shard::ALL,
    };
    let all = scenarios(args, constraints)?;
    let mine = &all[shard.range(all.len())];
    if mine.is_empty() {
        return Err(BenchError::Empty).context(format!(
            "shard {}/{} of {} scenarios",
            shard.index,
            shard.count,
            all.len()
        ));
    }
    let jobs = args
        .jobs
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .build()
        .context("cannot start the worker threads")?;
    let started = std::time::Instant::now();
    let bar = crate::progress::bar(mine.len() * spec.planners.len(), "bench", "runs", true);
    let mut rows: Vec<Row> = pool.install(|| {
        run_suite(mine, &spec, |jobs, one| {
            jobs.par_iter()
                .map(|job| {
                    if *job == jobs[0] {
                        crate::fault::panic_if_injected("worker-panic");
                    }
                    let row = one(job);
                    bar.inc(1);
                    row
                })
                .collect()
        })
    });
    bar.finish_and_clear();
    if crate::fault::injected("reject-plan") {
        rows[0].checked = false;
    }
    let wall = started.elapsed().as_secs_f64();
    if args.no_timing {
        rows.iter_mut().for_each(|r| r.seconds = 0.0);
    }
    let summary = summarize(&rows, &spec.planners);
    let suffix = if shard == Shard::ALL {
        String::new()
    } else {
        format!(".shard-{}-of-{}", shard.index, shard.count)
    };
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("{}: cannot create the folder", args.out.display()))?;
    let write = |name: String, bytes: &[u8]| -> Result<()> {
        let path = args.out.join(name);
        write_atomic(&path, bytes).with_context(|| format!("{}: cannot write", path.display()))
    };
    write(
        format!("bench{suffix}.csv"),
        csv(&rows, shard.index == 1).as_bytes(),
    )?;
    let unchecked = summary.unchecked();
    let table = summary.markdown();
    let checked_line = format!(
        "{} of {} plans (partial ones included) pass `reach check`.",
        rows.len() - unchecked,
        rows.len()
    );
    let md = format!(
        "{table}\n{checked_line}\nWall time {wall:.2} s with {jobs} jobs; per-run budget {} s, {} MiB{}.\n",
        args.max_seconds,
        args.max_memory_mb,
        args.max_expansions
            .map_or(String::new(), |e| format!(", {e} expansions"))
    );
    write(format!("summary{suffix}.md"), md.as_bytes())?;
    let title = format!(
        "reach bench: {} scenarios{}{}",
        mine.len(),
        constraints.map_or(String::new(), |c| format!(", {} profile", c.as_str())),
        args.anchor_density
            .map_or(String::new(), |d| format!(", anchor density {d}"))
    );
    let png_path = args.out.join(format!("bench{suffix}.png"));
    summary.write_plot(&png_path, &title)?;
    print!("{md}");
    if unchecked > 0 {
        eprintln!(
            "reach: {}",
            exit::InternalError(format!(
                "{unchecked} of {} plans fail the checker (rows marked FAILED in {})",
                rows.len(),
                args.out.join(format!("bench{suffix}.csv")).display()
            ))
        );
        return Ok(exit::INTERNAL_ERROR);
    }
    Ok(exit::SUCCESS)
}

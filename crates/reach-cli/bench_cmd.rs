//! `reach bench`: every planner on every scenario, in parallel (rayon); a CSV, a markdown
//! summary and a plot (the work is `reach_bench`'s; see `docs/bench.md`).

use crate::exit;
use crate::gen_cmd::flag_error;
use anyhow::{anyhow, bail, Context, Result};
use clap::{Args, Subcommand};
use rayon::prelude::*;
use reach_bench::generate::GenSettings;
use reach_bench::manifest::{ShardManifest, SuiteSettings, FORMAT};
use reach_bench::merge::merge as merge_shards;
use reach_bench::report::{write_report, Report};
use reach_bench::shard::{Shard, ShardSpec};
use reach_bench::slurm::{shard_of_task, ArrayTask};
use reach_bench::source::{SourceError, SuiteSource};
use reach_bench::suite::{run_suite, Row, SuiteSpec};
use reach_bench::vary::{check_fields, check_size, expand, parse_vary, Vary};
use reach_bench::BenchError;
use reach_core::OutputSet;
use reach_core::ProfileName;
use reach_core::{Budget, TableCache};
use std::path::{Path, PathBuf};

/// Most scenarios one suite runs.
pub const MAX_SCENARIOS: u64 = reach_bench::source::MAX_SCENARIOS as u64;

/// `reach bench merge`: shards into one suite.
#[derive(Subcommand, Debug, Clone)]
pub enum BenchCommand {
    /// Merge the shards of one suite (`reach bench --shard ...` runs, their folders in any
    /// order) into the bench.csv, summary.md and bench.png of the whole suite. Exit 0; 2
    /// when a shard is missing, there twice, or of another suite or settings; 4 when some
    /// plan failed the checker (a bug).
    Merge(MergeArgs),
}

/// `reach bench merge` arguments.
#[derive(Args, Debug, Clone)]
pub struct MergeArgs {
    /// Folders holding the shards' files (each shard's bench.shard-I-of-N.ron manifest,
    /// with its CSV beside it).
    #[arg(value_name = "DIR", required = true)]
    pub dirs: Vec<PathBuf>,
    /// Folder for the merged bench.csv, summary.md and bench.png (created if missing).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
}

/// `reach bench` arguments.
#[derive(Args, Debug, Clone)]
#[command(args_conflicts_with_subcommands = true)]
pub struct BenchArgs {
    /// `merge`: join shards instead of running a suite.
    #[command(subcommand)]
    pub command: Option<BenchCommand>,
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
    /// Run only block I of N of the scenarios (1-based), and name the files by it
    /// (bench.shard-I-of-N.csv, ...; only shard 1's CSV has the header, so the CSVs
    /// concatenate in shard order), with a manifest for `reach bench merge`. `slurm`: the
    /// block of this Slurm job-array task (SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN + 1 of
    /// SLURM_ARRAY_TASK_COUNT; consecutive indices only); `slurm/N@B`: of a study of N
    /// shards whose array index B is shard 1, to rerun some of its tasks in a new array.
    #[arg(long, value_name = "I/N|slurm|slurm/N@B")]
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
    /// A design study: run the suite once per value of FIELD, a dotted path into the
    /// scenarios' `robot` or `world` (robot.mass, robot.gravity, world.grasp.mean), the
    /// values RON, split at top-level commas (robot.gravity=(0.0,-1.0),(0.0,-3.71)).
    /// Repeatable: the cross product, the first FIELD outermost. Adds a column per FIELD
    /// and `success` to bench.csv, a study table to summary.md and study.png.
    #[arg(long, value_name = "FIELD=V1,V2,...")]
    pub vary: Vec<String>,
}

/// The study's fields, checked (`--vary`).
fn varies(args: &[String]) -> Result<Vec<Vary>> {
    let vary = args
        .iter()
        .map(|a| parse_vary(a))
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| anyhow!("--vary {e}"))?;
    check_fields(&vary).map_err(|e| anyhow!("--vary {e}"))?;
    Ok(vary)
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

/// The suite's scenarios, not yet loaded (a shard loads only its own).
fn source(args: &BenchArgs, constraints: Option<ProfileName>) -> Result<SuiteSource> {
    match (&args.dir, &args.gen) {
        (Some(dir), None) => Ok(SuiteSource::folder(dir)?),
        (None, Some(g)) => {
            let (seed, count) = parse_gen(g)?;
            let settings = GenSettings {
                anchor_density: args.anchor_density,
                constraints: constraints.unwrap_or(ProfileName::Paper),
                ..GenSettings::default()
            };
            settings.validate().map_err(flag_error)?;
            Ok(SuiteSource::Generated {
                settings,
                first_seed: seed,
                count: count as usize,
            })
        }
        _ => bail!("give a folder of scenarios or --gen SEED,COUNT"),
    }
}

/// Which shard to run, and the array task it came from (`--shard slurm`).
fn shard(args: &BenchArgs) -> Result<(Shard, Option<ArrayTask>)> {
    let Some(text) = &args.shard else {
        return Ok((Shard::ALL, None));
    };
    match ShardSpec::parse(text).map_err(|e| anyhow!("--shard {e}"))? {
        ShardSpec::Fixed(s) => Ok((s, None)),
        ShardSpec::Slurm { study } => {
            let (s, task) = shard_of_task(study, |k| std::env::var(k).ok())
                .map_err(|e| anyhow!("--shard {text}: {e}"))?;
            Ok((s, Some(task)))
        }
    }
}

/// Runs `reach bench` (or `reach bench merge`). Exit 0, or 4 (a bug) when some plan failed
/// the checker.
pub fn run(args: &BenchArgs) -> Result<u8> {
    if let Some(BenchCommand::Merge(m)) = &args.command {
        return merge(m);
    }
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
        success: !args.vary.is_empty(),
    };
    spec.validate().context("--planners")?;
    let vary = varies(&args.vary)?;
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
    let (shard, array) = shard(args)?;
    let source = source(args, constraints)?;
    let block = shard.range(source.len());
    if block.is_empty() {
        return Err(BenchError::Empty).context(format!(
            "shard {}/{} of {} scenarios",
            shard.index,
            shard.count,
            source.len()
        ));
    }
    check_size(block.len(), &vary).map_err(|e| anyhow!("--vary {e}"))?;
    let mine = source.load(block.clone()).map_err(|e| match e {
        SourceError::Generate(e) => flag_error(e),
        e => e.into(),
    })?;
    let maps = mine.len();
    let mine = expand(mine, &vary).map_err(|e| anyhow!("--vary {e}"))?;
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
        run_suite(&mine, &spec, |jobs, one| {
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
    let suite = SuiteSettings {
        scenarios: source.len(),
        source: source.id(),
        planners: spec.planners.clone(),
        constraints: constraints.map(|c| c.as_str().to_string()),
        budget: spec.budget,
        no_timing: args.no_timing,
        vary,
    };
    // A run given --shard (even 1/1) names its files by the shard and writes a manifest
    // last, so a shard without one did not finish; `reach bench merge` reads them.
    let suffix = if args.shard.is_some() {
        format!(".shard-{}-of-{}", shard.index, shard.count)
    } else {
        String::new()
    };
    // The run's files are one output set (the manifest too), written all or nothing.
    let mut finals: Vec<PathBuf> = report_files(&args.out, &suffix);
    let manifest = args.shard.is_some().then(|| ShardManifest {
        format: FORMAT.to_string(),
        shard: shard.index,
        shards: shard.count,
        first: block.start,
        end: block.end,
        suite: suite.clone(),
        array,
        wall_seconds: wall,
        jobs,
        rows: rows.clone(),
    });
    if let Some(m) = &manifest {
        finals.push(m.path_in(&args.out));
    }
    let set = OutputSet::begin(&finals)?;
    let staged = staged_dir(&set, &finals[0]);
    let mut report = write_report(
        &staged,
        &suffix,
        &rows,
        &suite,
        shard.index == 1,
        maps,
        &format!("Wall time {wall:.2} s with {jobs} jobs"),
    )?;
    if let Some(m) = &manifest {
        m.write(&staged)?;
    }
    crate::interrupt::during_commit(|| set.commit())?;
    report.csv_path = finals[0].clone();
    print!("{}", report.markdown);
    Ok(unchecked_exit(&report))
}

/// The files [`write_report`] writes into `dir`, the CSV first. `study.png` is one of them
/// with or without `--vary` (written only with it), so that a run without it removes an
/// earlier study's chart rather than leave it beside another run's CSV.
fn report_files(dir: &Path, suffix: &str) -> Vec<PathBuf> {
    ["bench.csv", "summary.md", "bench.png", "study.png"]
        .into_iter()
        .map(|name| {
            let (stem, ext) = name.split_once('.').expect("a name with an extension");
            dir.join(format!("{stem}{suffix}.{ext}"))
        })
        .collect()
}

/// The staging folder of the set's outputs in the folder of `first`.
fn staged_dir(set: &OutputSet, first: &Path) -> PathBuf {
    set.stage(first)
        .parent()
        .map_or_else(PathBuf::new, Path::to_path_buf)
}

/// Exit 0, or 4 (a bug) after saying how many plans failed the checker.
fn unchecked_exit(report: &Report) -> u8 {
    if report.unchecked == 0 {
        return exit::SUCCESS;
    }
    eprintln!(
        "reach: {}",
        exit::InternalError(format!(
            "{} of {} plans fail the checker (rows marked FAILED in {})",
            report.unchecked,
            report.runs,
            report.csv_path.display()
        ))
    );
    exit::INTERNAL_ERROR
}

/// Runs `reach bench merge`: the shards' rows into the whole suite's files.
fn merge(args: &MergeArgs) -> Result<u8> {
    let merged = merge_shards(&args.dirs)?;
    let finals = report_files(&args.out, "");
    let set = OutputSet::begin(&finals)?;
    let mut report = write_report(
        &staged_dir(&set, &finals[0]),
        "",
        &merged.rows,
        &merged.suite,
        true,
        merged.suite.scenarios,
        &merged.wall_line(),
    )?;
    crate::interrupt::during_commit(|| set.commit())?;
    report.csv_path = finals[0].clone();
    print!("{}", report.markdown);
    Ok(unchecked_exit(&report))
}

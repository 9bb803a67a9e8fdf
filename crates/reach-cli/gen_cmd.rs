//! `reach gen`: write seeded random scenarios (the work is `reach_bench::generate`'s).

use crate::exit;
use anyhow::{anyhow, bail, Context, Result};
use clap::Args;
use reach_bench::generate::{generate, scenario_ron, GenError, GenSettings};
use reach_core::write_atomic;
use reach_core::PlannerSettings;
use reach_core::ProfileName;
use std::path::PathBuf;

/// Most scenarios one `reach gen` writes.
pub const MAX_COUNT: u64 = 1_000_000;

/// `reach gen` arguments.
#[derive(Args, Debug, Clone)]
pub struct GenArgs {
    /// First seed; the k-th scenario (from 0) uses seed SEED + k and is named `rand-SEED+k`.
    #[arg(long, value_name = "S")]
    pub seed: u64,
    /// Number of scenarios.
    #[arg(long, value_name = "N", default_value_t = 1)]
    pub count: u64,
    /// Folder to write `rand-SEED.ron` files into (created if missing).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Grid width and height.
    #[arg(long, value_name = "N", default_value_t = 40)]
    pub size: i32,
    /// Obstacles per map [default: uniform 4..=8].
    #[arg(long, value_name = "K")]
    pub obstacles: Option<usize>,
    /// Smallest obstacle side, in cells.
    #[arg(long, value_name = "N", default_value_t = 4)]
    pub min_size: i32,
    /// Largest obstacle side, in cells.
    #[arg(long, value_name = "N", default_value_t = 8)]
    pub max_size: i32,
    /// Fraction of free cells that are anchor points [default: every cell graspable].
    #[arg(long, value_name = "D")]
    pub anchor_density: Option<f64>,
    /// Constraint profile the start and goal obey and the scenarios use (paper, strict).
    #[arg(long, value_name = "NAME", default_value = "paper")]
    pub constraints: String,
    /// The robot's boom reach, in cells.
    #[arg(long, value_name = "R", default_value_t = 5.0)]
    pub max_reach: f64,
    /// Planner named in the scenarios.
    #[arg(long, value_name = "NAME", default_value = "auto")]
    pub planner: String,
    /// Skip the check that a body path joins start and goal (the reference's behaviour).
    #[arg(long)]
    pub no_route_check: bool,
    /// Draw each graspable cell's mean pull-out strength from N(tension_max, SD) newtons
    /// (seeded; written as `world.grasp.cells`) [default: every cell the default model].
    #[arg(long, value_name = "SD")]
    pub grasp_sd: Option<f64>,
}

impl GenArgs {
    fn settings(&self) -> Result<GenSettings> {
        let constraints: ProfileName = self.constraints.parse()?;
        Ok(GenSettings {
            size: self.size,
            obstacles: self.obstacles,
            min_size: self.min_size,
            max_size: self.max_size,
            anchor_density: self.anchor_density,
            constraints,
            max_reach: self.max_reach,
            planner: PlannerSettings {
                name: self.planner.clone(),
                ..PlannerSettings::default()
            },
            routable: !self.no_route_check,
            grasp_sd: self.grasp_sd,
        })
    }

    /// The command that writes exactly the scenario of `seed`, for the file's header.
    fn command_for(&self, seed: u64) -> String {
        let mut c = format!(
            "reach gen --seed {seed} --count 1 --size {} --min-size {} --max-size {}",
            self.size, self.min_size, self.max_size
        );
        if let Some(k) = self.obstacles {
            c.push_str(&format!(" --obstacles {k}"));
        }
        if let Some(d) = self.anchor_density {
            c.push_str(&format!(" --anchor-density {d}"));
        }
        c.push_str(&format!(
            " --constraints {} --max-reach {} --planner {}",
            self.constraints, self.max_reach, self.planner
        ));
        if self.no_route_check {
            c.push_str(" --no-route-check");
        }
        if let Some(sd) = self.grasp_sd {
            c.push_str(&format!(" --grasp-sd {sd}"));
        }
        c
    }
}

/// A generator error as the command line says it: a setting out of range is named by its
/// flag (`--size`, `--anchor-density`: the field's name, dashed).
pub fn flag_error(e: GenError) -> anyhow::Error {
    match e {
        GenError::OutOfRange {
            setting,
            value,
            range,
        } => anyhow!("--{} {value} must be {range}", setting.replace('_', "-")),
        e => e.into(),
    }
}

/// Runs `reach gen`: writes `count` scenarios, each file atomically.
pub fn run(args: &GenArgs) -> Result<u8> {
    let settings = args.settings()?;
    settings.validate().map_err(flag_error)?;
    if args.count == 0 || args.count > MAX_COUNT {
        bail!("--count {} must be between 1 and {MAX_COUNT}", args.count);
    }
    let Some(last) = args.seed.checked_add(args.count - 1) else {
        bail!(
            "--seed {} + --count {} overflows a 64-bit seed",
            args.seed,
            args.count
        );
    };
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("{}: cannot create the folder", args.out.display()))?;
    for seed in args.seed..=last {
        let scenario = generate(&settings, seed).map_err(flag_error)?;
        let path = args.out.join(format!("{}.ron", scenario.name));
        let text = scenario_ron(&scenario, &args.command_for(seed));
        write_atomic(&path, text.as_bytes())
            .with_context(|| format!("{}: cannot write", path.display()))?;
    }
    println!(
        "wrote {} scenario{} (seeds {}..={last}) to {}",
        args.count,
        if args.count == 1 { "" } else { "s" },
        args.seed,
        args.out.display()
    );
    Ok(exit::SUCCESS)
}

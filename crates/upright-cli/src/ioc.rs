//! `upright ioc`: inverse optimal control on a study file: the seed's general case
//! (`studies/ioc_general.toml`) or the muscle-driven squat-to-stand (a file with a
//! top-level `study = "..."` naming its lower-level study, `studies/ioc_squat.toml`).
//!
//! Reads the study (TOML), generates the ground truth, runs the bilevel loop for one seed
//! (`--seed`) or for every seed of the study, and writes `summary.json`, `history.csv`
//! and, for the multi-seed run, `table.md` in the layout of the seed's table 5.1. A run
//! that was killed restarts from the history files in the output folder and repeats no
//! lower-level solve.

use crate::choice::choice;
use crate::ioc_identifiability::{self, Probe};
use crate::CliError;
use clap::Args;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use upright_ioc::bilevel::{run_with, BilevelResult, BilevelSettings, LowerLevel};
use upright_ioc::OptimizerKind;
use upright_study::ioc_run::{IocFile, IocOptions, LocalRunner, SeedRunner};

/// Arguments of `upright ioc`.
#[derive(Debug, Args)]
pub struct IocArgs {
    /// The study file (TOML), such as `studies/ioc_general.toml`.
    study: PathBuf,
    /// Output folder (created if missing): `summary.json`, `history.csv`, `table.md`.
    #[arg(long)]
    out: PathBuf,
    /// Run this seed only (default: every seed in the study, with `table.md`).
    #[arg(long)]
    seed: Option<u64>,
    /// The upper-level optimiser (default: the study's `upper.optimizer`).
    #[arg(long, value_parser = choice(&OptimizerKind::ALL, OptimizerKind::name))]
    optimizer: Option<OptimizerKind>,
    /// Lower-level solves per seed, overriding the study's budget (and the PSO / GA
    /// reference budgets of 40 × 100 and 40 × 140).
    #[arg(long)]
    budget: Option<usize>,
    /// Seeds run at the same time (default: the number of cores).
    #[arg(long)]
    jobs: Option<usize>,
    /// Print no progress lines.
    #[arg(long)]
    quiet: bool,
    /// Search nothing: measure how much the prediction at the true weights sees each
    /// direction of weight space (`identifiability.json`), by central differences.
    #[arg(long)]
    identifiability: bool,
    /// The central-difference step in weight space for `--identifiability`.
    #[arg(long, default_value_t = 0.02, requires = "identifiability")]
    step: f64,
    /// Differentiate at these weights (comma-separated, summing to 1) instead of the
    /// study's true weights, for example at a run's recovered weights.
    #[arg(long, value_delimiter = ',', requires = "identifiability")]
    at: Option<Vec<f64>>,
    /// Run each batch of lower-level solves as a SLURM job array (the upper level runs
    /// here, waits on each array and appends to the history; restartable).
    #[arg(long, conflicts_with = "identifiability")]
    slurm: bool,
    /// --slurm: the partition.
    #[arg(long, requires = "slurm")]
    partition: Option<String>,
    /// --slurm: the time limit of each task (HH:MM:SS).
    #[arg(long, requires = "slurm")]
    time: Option<String>,
    /// --slurm: cores per task.
    #[arg(long, default_value_t = 1, requires = "slurm")]
    cpus_per_task: usize,
    /// --slurm: the command that runs upright on the cluster's nodes.
    #[arg(long, default_value = "upright", requires = "slurm")]
    command: String,
    /// Solve one entry of a batch file that `--slurm` wrote (what each array task runs).
    #[arg(long, requires = "task", hide = true)]
    evaluate: Option<PathBuf>,
    /// The entry of `--evaluate` (the array task's index).
    #[arg(long, requires = "evaluate", hide = true)]
    task: Option<usize>,
}

/// Runs `upright ioc`: the squat-to-stand case when the file names a lower-level
/// `study`, else the general case.
pub fn run(args: &IocArgs) -> Result<ExitCode, CliError> {
    std::fs::create_dir_all(&args.out)
        .map_err(|e| format!("cannot create {}: {e}", args.out.display()))?;
    let file = IocFile::read(&args.study, args.quiet)?;
    if let (Some(batch), Some(task)) = (&args.evaluate, args.task) {
        match &file {
            IocFile::General { case, .. } => {
                crate::ioc_slurm::evaluate(case.as_ref(), batch, task)?
            }
            IocFile::Squat { case, .. } => crate::ioc_slurm::evaluate(case.as_ref(), batch, task)?,
        }
        return Ok(ExitCode::SUCCESS);
    }
    if args.identifiability {
        let truth = file.truth();
        let residual = |w: &[f64]| file.residual(w);
        let (units, noise) = file.residual_units();
        return identifiability(
            args,
            &Probe {
                truth,
                at: args.at.as_deref().unwrap_or(truth),
                names: file.goal_names(),
                residual: &residual,
                units,
                noise,
            },
        );
    }
    let options = IocOptions {
        seed: args.seed,
        optimizer: args.optimizer,
        budget: args.budget,
        jobs: args.jobs,
        quiet: args.quiet,
    };
    let outcome = if args.slurm {
        crate::slurm::require("sbatch")?;
        if args.cpus_per_task == 0 {
            return Err("--cpus-per-task must be at least 1".into());
        }
        file.run(&options, &args.out, &SlurmSeeds { args })?
    } else {
        file.run(&options, &args.out, &LocalRunner)?
    };
    match &outcome.table {
        None => {
            let r = outcome.seeds.first().ok_or("no seed ran")?;
            println!(
                "seed {}: w = {:.4?}, e_r = {:.4}, {} lower-level solves, {:.1} s",
                r.seed,
                r.result.best_weights,
                r.error,
                r.result.history.len(),
                r.result.seconds
            );
        }
        Some(t) => {
            print!("{t}");
            println!(
                "\n{} seeds in {:.1} s",
                outcome.seeds.len(),
                outcome.seconds
            );
        }
    }
    Ok(ExitCode::SUCCESS)
}

/// Each seed's batches as SLURM job arrays (`--slurm`).
struct SlurmSeeds<'a> {
    args: &'a IocArgs,
}

impl SeedRunner for SlurmSeeds<'_> {
    fn run<L: LowerLevel>(
        &self,
        lower: &L,
        settings: &BilevelSettings,
        history: &Path,
    ) -> std::io::Result<BilevelResult> {
        let a = self.args;
        let runner = crate::ioc_slurm::SlurmRunner {
            command: &a.command,
            study: &a.study,
            out: &a.out,
            history: history.to_path_buf(),
            partition: a.partition.as_deref(),
            time: a.time.as_deref(),
            cpus_per_task: a.cpus_per_task,
        };
        run_with(lower, settings, Some(history), &runner)
    }
}

/// `--identifiability` on either case, on every core.
fn identifiability(args: &IocArgs, probe: &Probe<'_>) -> Result<ExitCode, CliError> {
    ioc_identifiability::check_at(probe.at, &probe.names)
        .map_err(|e| format!("{}: {e}", args.study.display()))?;
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let jobs = args.jobs.unwrap_or(cores);
    ioc_identifiability::run(&args.out, args.step, jobs, args.quiet, probe)?;
    Ok(ExitCode::SUCCESS)
}

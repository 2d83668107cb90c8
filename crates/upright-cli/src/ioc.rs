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
use serde_json::json;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use upright_ioc::bilevel::{run as run_bilevel, run_with, BilevelResult, LowerLevel};
use upright_ioc::general::{weight_error, GeneralCase};
use upright_ioc::study::{GeneralStudy, UpperLevel};
use upright_ioc::OptimizerKind;
use upright_study::ioc_squat::{SquatCase, SquatIocStudy};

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

/// Reads and checks a study file; errors name the file (and, from the TOML reader, the
/// key, line and column).
fn read_study(path: &Path) -> Result<GeneralStudy, CliError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("cannot read study file {}: {e}", path.display()))?;
    let study: GeneralStudy =
        toml::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?;
    study
        .validate()
        .map_err(|e| format!("{}: {e}", path.display()))?;
    Ok(study)
}

/// One seed's figures.
struct SeedResult {
    seed: u64,
    result: BilevelResult,
    error: f64,
    /// Case-specific figures (name, value), also table columns.
    extra: Vec<(String, f64)>,
}

impl SeedResult {
    fn summary(&self, optimizer: OptimizerKind, truth: &[f64]) -> serde_json::Value {
        let r = &self.result;
        let mut v = json!({
            "seed": self.seed,
            "optimizer": optimizer.name(),
            "truth": truth,
            "weights": r.best_weights,
            "weight_error": self.error,
            "evaluations": r.history.len(),
            "failed_evaluations": r.history.iter().filter(|h| !h.status.converged()).count(),
            "best_loss": r.best_loss,
            "solve_seconds": r.seconds,
            "lower_level_seconds": r.history.iter().map(|h| h.seconds).sum::<f64>(),
        });
        for (k, x) in &self.extra {
            v[k] = json!(x);
        }
        v
    }
}

fn mean_sd(v: &[f64]) -> (f64, f64) {
    let n = v.len().max(1) as f64;
    let m = v.iter().sum::<f64>() / n;
    let sd = if v.len() > 1 {
        (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1.0)).sqrt()
    } else {
        0.0
    };
    (m, sd)
}

/// The seed's table 5.1: per seed the recovered weights, e_r and the number of
/// lower-level solves, then mean and standard deviation.
fn table(results: &[SeedResult], case: &str, truth: &[f64], optimizer: OptimizerKind) -> String {
    let d = truth.len();
    let names: Vec<String> = (1..=d).map(|i| format!("w{i}")).collect();
    let extra: Vec<&str> = results
        .first()
        .map(|r| r.extra.iter().map(|(k, _)| k.as_str()).collect())
        .unwrap_or_default();
    let extra_head: String = extra.iter().map(|k| format!(" {k} |")).collect();
    let mut s = format!(
        "Recovered weights of {case} ({}); truth w = ({}).\n\n| Seed | {} | e_r | Lower-level solves |{extra_head}\n|---|{}---|---|{}\n",
        optimizer.name(),
        truth.iter().map(|v| format!("{v}")).collect::<Vec<_>>().join(", "),
        names.join(" | "),
        "---|".repeat(d),
        "---|".repeat(extra.len())
    );
    for r in results {
        let w: Vec<String> = r
            .result
            .best_weights
            .iter()
            .map(|v| format!("{v:.4}"))
            .collect();
        let x: String = r.extra.iter().map(|(_, v)| format!(" {v:.4} |")).collect();
        s += &format!(
            "| {} | {} | {:.4} | {} |{x}\n",
            r.seed,
            w.join(" | "),
            r.error,
            r.result.history.len()
        );
    }
    let col = |f: &dyn Fn(&SeedResult) -> f64| -> (f64, f64) {
        mean_sd(&results.iter().map(f).collect::<Vec<_>>())
    };
    let mut mean_row = Vec::new();
    let mut sd_row = Vec::new();
    for j in 0..d {
        let (m, sd) = col(&|r| r.result.best_weights.get(j).copied().unwrap_or(f64::NAN));
        mean_row.push(format!("{m:.4}"));
        sd_row.push(format!("{sd:.4}"));
    }
    let (em, esd) = col(&|r| r.error);
    let (nm, nsd) = col(&|r| r.result.history.len() as f64);
    let (mut xm, mut xsd) = (String::new(), String::new());
    for j in 0..extra.len() {
        let (m, sd) = col(&|r| r.extra.get(j).map_or(f64::NAN, |e| e.1));
        xm += &format!(" {m:.4} |");
        xsd += &format!(" {sd:.4} |");
    }
    s += &format!(
        "| Mean | {} | {em:.4} | {nm:.1} |{xm}\n| SD | {} | {esd:.4} | {nsd:.1} |{xsd}\n",
        mean_row.join(" | "),
        sd_row.join(" | ")
    );
    s
}

fn write(path: &Path, text: &str) -> Result<(), CliError> {
    std::fs::write(path, text).map_err(|e| format!("cannot write {}: {e}", path.display()).into())
}

/// A case ready for the bilevel loop.
struct Case<'a, L> {
    lower: &'a L,
    upper: UpperLevel<'a>,
    truth: Vec<f64>,
    /// What the table calls the case.
    title: &'static str,
    /// Case-specific figures at a seed's best weights.
    extra: &'a (dyn Fn(&BilevelResult) -> Vec<(String, f64)> + Sync),
}

/// Runs `upright ioc`: the squat-to-stand case when the file names a lower-level
/// `study`, else the general case.
pub fn run(args: &IocArgs) -> Result<ExitCode, CliError> {
    let text = std::fs::read_to_string(&args.study)
        .map_err(|e| format!("cannot read study file {}: {e}", args.study.display()))?;
    let keys: toml::Table =
        toml::from_str(&text).map_err(|e| format!("{}: {e}", args.study.display()))?;
    std::fs::create_dir_all(&args.out)
        .map_err(|e| format!("cannot create {}: {e}", args.out.display()))?;
    if keys.contains_key("study") {
        let study = SquatIocStudy::read(&args.study)?;
        if !args.quiet {
            eprintln!(
                "ground truth: {} with w = {:?}, {} trial(s) with {} deg noise ...",
                study.lower_study_path().display(),
                study.truth.weights,
                study.truth.trials,
                study.truth.noise_deg
            );
        }
        let case = SquatCase::new(&study)?;
        let names = case.coordinate_names().to_vec();
        let floor = case.noise_floor_deg();
        if !args.quiet {
            eprintln!(
                "goals (weight order): {}; measured RMSE against the truth (noise floor): {}",
                case.goal_names().join(", "),
                names
                    .iter()
                    .zip(&floor)
                    .map(|(n, v)| format!("{n} {v:.3} deg"))
                    .collect::<Vec<_>>()
                    .join(", ")
            );
        }
        if args.identifiability {
            let residual = |w: &[f64]| case.residual(w);
            let probe = Probe {
                truth: &study.truth.weights,
                at: args.at.as_deref().unwrap_or(&study.truth.weights),
                names: case.goal_names(),
                residual: &residual,
                units: "RMS / range, loss-weighted over the compared signals",
                noise: Some(case.residual_noise()),
            };
            return identifiability(args, &probe);
        }
        let extra = |r: &BilevelResult| -> Vec<(String, f64)> {
            let mut out = Vec::new();
            let sol = case.predict(&r.best_weights, None).ok();
            let Some(tr) = sol.as_ref().and_then(|s| s.trajectory()) else {
                return names
                    .iter()
                    .map(|n| (format!("rmse_{n}_deg"), f64::NAN))
                    .collect();
            };
            let (vs_data, vs_truth) = case.rmse_deg(tr);
            // At the true weights the angles are as far from the measurements as the
            // noise (the floor); a fit well beyond it is another basin, not the noise.
            let (worst, ratio) = names
                .iter()
                .zip(vs_data.iter().zip(&floor))
                .map(|(n, (v, f))| (n, v / f.max(1e-12)))
                .fold(
                    (None, 0.0),
                    |a, (n, r)| if r > a.1 { (Some(n), r) } else { a },
                );
            if ratio > 2.0 && !args.quiet {
                eprintln!(
                    "warning: at the best weights {:.4?} the {} angle is {ratio:.1} times the noise floor from the measurements: the upper level may have stopped in another basin; try a larger --budget or other seeds",
                    r.best_weights,
                    worst.map_or("", |s| s.as_str())
                );
            }
            for (n, v) in names.iter().zip(vs_data) {
                out.push((format!("rmse_{n}_deg"), v));
            }
            out.push(("fit_to_noise".to_string(), ratio));
            for (n, v) in names.iter().zip(vs_truth) {
                out.push((format!("rmse_truth_{n}_deg"), v));
            }
            if let Some(v) = case.activation_rmse(tr) {
                out.push(("rmse_truth_activations".to_string(), v));
            }
            out
        };
        return run_case(
            args,
            &Case {
                lower: &case,
                upper: study.upper_level(),
                truth: study.truth.weights.clone(),
                title: "the squat-to-stand (eq. 5.6)",
                extra: &extra,
            },
        );
    }
    let study = read_study(&args.study)?;
    let case = GeneralCase::new(study.truth_weights(), study.lower.intervals)
        .ok_or("the ground-truth solve of eq. 5.4 did not converge")?
        .with_start(study.lower.start);
    if args.identifiability {
        let residual = |w: &[f64]| case.residual(w);
        let probe = Probe {
            truth: &study.truth.weights,
            at: args.at.as_deref().unwrap_or(&study.truth.weights),
            names: (1..=4).map(|i| format!("w{i}")).collect(),
            residual: &residual,
            units: "fraction of each state's range",
            noise: None,
        };
        return identifiability(args, &probe);
    }
    run_case(
        args,
        &Case {
            lower: &case,
            upper: study.upper_level(),
            truth: study.truth.weights.clone(),
            title: "the general case",
            extra: &|_| Vec::new(),
        },
    )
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

/// The bilevel loop over the seeds of `c`, and every file it writes.
fn run_case<L: LowerLevel>(args: &IocArgs, c: &Case<'_, L>) -> Result<ExitCode, CliError> {
    if let (Some(batch), Some(task)) = (&args.evaluate, args.task) {
        crate::ioc_slurm::evaluate(c.lower, batch, task)?;
        return Ok(ExitCode::SUCCESS);
    }
    if args.slurm {
        crate::slurm::require("sbatch")?;
        if args.cpus_per_task == 0 {
            return Err("--cpus-per-task must be at least 1".into());
        }
    }
    let kind = args.optimizer;
    let optimizer = kind.unwrap_or(c.upper.upper.optimizer);
    let truth = c.truth.clone();
    let study = c.upper;
    let single = args.seed.is_some();
    let seeds: Vec<u64> = args.seed.map_or(study.upper.seeds.clone(), |s| vec![s]);
    let case = c.lower;
    let history_of = |seed: u64| -> PathBuf {
        if single {
            args.out.join("history.csv")
        } else {
            args.out.join(format!("seed-{seed}")).join("history.csv")
        }
    };
    for &seed in &seeds {
        if let Some(dir) = history_of(seed).parent() {
            std::fs::create_dir_all(dir)
                .map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
        }
    }
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let jobs = args.jobs.unwrap_or(cores).clamp(1, seeds.len().max(1));
    let start = std::time::Instant::now();
    let run_seed = |&seed: &u64| -> Result<SeedResult, String> {
        let mut settings = study.run_settings(seed, kind, args.budget);
        settings.progress = !args.quiet;
        settings.label = format!("seed {seed}: ");
        let hist = history_of(seed);
        let result = if args.slurm {
            let runner = crate::ioc_slurm::SlurmRunner {
                command: &args.command,
                study: &args.study,
                out: &args.out,
                history: hist.clone(),
                partition: args.partition.as_deref(),
                time: args.time.as_deref(),
                cpus_per_task: args.cpus_per_task,
            };
            run_with(case, &settings, Some(&hist), &runner)
        } else {
            run_bilevel(case, &settings, Some(&hist))
        }
        .map_err(|e| format!("history {}: {e}", hist.display()))?;
        let error = weight_error(&result.best_weights, &truth);
        if !args.quiet {
            eprintln!(
                "seed {seed}: w = {:.4?}  e_r = {error:.4}  {} solves in {:.1} s",
                result.best_weights,
                result.history.len(),
                result.seconds
            );
        }
        let extra = (c.extra)(&result);
        Ok(SeedResult {
            seed,
            result,
            error,
            extra,
        })
    };
    let done = upright_ioc::parallel::map(&seeds, jobs, &run_seed)
        .into_iter()
        .collect::<Result<Vec<_>, String>>()?;
    let wall = start.elapsed().as_secs_f64();
    if single {
        let r = done.first().ok_or("no seed ran")?;
        let summary = r.summary(optimizer, &truth);
        write(
            &args.out.join("summary.json"),
            &serde_json::to_string_pretty(&summary)?,
        )?;
        println!(
            "seed {}: w = {:.4?}, e_r = {:.4}, {} lower-level solves, {:.1} s",
            r.seed,
            r.result.best_weights,
            r.error,
            r.result.history.len(),
            r.result.seconds
        );
        return Ok(ExitCode::SUCCESS);
    }
    // The multi-seed run: per-seed summaries, the combined history, the table.
    let w_names: Vec<String> = (1..=truth.len()).map(|i| format!("w{i}")).collect();
    let mut combined = format!(
        "seed,{},loss,status,iterations,seconds\n",
        w_names.join(",")
    );
    for r in &done {
        write(
            &args
                .out
                .join(format!("seed-{}", r.seed))
                .join("summary.json"),
            &serde_json::to_string_pretty(&r.summary(optimizer, &truth))?,
        )?;
        for h in &r.result.history {
            let w: Vec<String> = h.weights.iter().map(|v| format!("{v:.17e}")).collect();
            combined += &format!(
                "{},{},{:.17e},{},{},{:.6}\n",
                r.seed,
                w.join(","),
                h.loss,
                h.status,
                h.iterations,
                h.seconds
            );
        }
    }
    write(&args.out.join("history.csv"), &combined)?;
    let errors: Vec<f64> = done.iter().map(|r| r.error).collect();
    let (mean, sd) = mean_sd(&errors);
    let d = truth.len();
    let mean_w: Vec<f64> = (0..d)
        .map(|j| {
            done.iter()
                .map(|r| r.result.best_weights.get(j).copied().unwrap_or(f64::NAN))
                .sum::<f64>()
                / done.len().max(1) as f64
        })
        .collect();
    let summary = json!({
        "optimizer": optimizer.name(),
        "truth": truth,
        "weights": mean_w,
        "weight_error": mean,
        "weight_error_sd": sd,
        "evaluations": done.iter().map(|r| r.result.history.len()).sum::<usize>(),
        "evaluations_per_seed": done.iter().map(|r| r.result.history.len()).max().unwrap_or(0),
        "best_loss": done.iter().map(|r| r.result.best_loss).fold(f64::INFINITY, f64::min),
        "solve_seconds": wall,
        "seeds": done.iter().map(|r| r.summary(optimizer, &truth)).collect::<Vec<_>>(),
    });
    write(
        &args.out.join("summary.json"),
        &serde_json::to_string_pretty(&summary)?,
    )?;
    let t = table(&done, c.title, &truth, optimizer);
    write(&args.out.join("table.md"), &t)?;
    print!("{t}");
    println!("\n{} seeds in {wall:.1} s", done.len());
    Ok(ExitCode::SUCCESS)
}

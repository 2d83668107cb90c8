//! Running an inverse-optimal-control study file: the seed's general case (eq. 5.4) or
//! the muscle-driven squat-to-stand (a file naming its lower-level `study`), for one seed
//! or for every seed of the file, with what such a run writes: `summary.json`,
//! `history.csv` and, for every seed, `table.md` in the layout of the seed's table 5.1.
//! `upright ioc` and the Python `upright.ioc` both run here; how a seed's batches of
//! lower-level solves are run (threads here, a cluster's job arrays) is the caller's
//! [`SeedRunner`].

use crate::ioc_squat::{SquatCase, SquatIocStudy};
use serde_json::{json, Value};
use std::path::{Path, PathBuf};
use upright_ioc::bilevel::{run as run_bilevel, BilevelResult, BilevelSettings, LowerLevel};
use upright_ioc::general::{weight_error, GeneralCase};
use upright_ioc::study::{GeneralStudy, UpperLevel};
use upright_ioc::OptimizerKind;

/// An IOC study file, read and with its ground truth solved.
pub enum IocFile {
    /// The seed's general case.
    General {
        /// The file's contents.
        study: Box<GeneralStudy>,
        /// The lower level with its ground truth.
        case: Box<GeneralCase>,
    },
    /// The squat-to-stand case.
    Squat {
        /// The file's contents.
        study: Box<SquatIocStudy>,
        /// The lower level with its ground truth and measurements.
        case: Box<SquatCase>,
    },
}

impl IocFile {
    /// Reads `path` and solves its ground truth (printing what it does unless `quiet`):
    /// the squat-to-stand case when the file names a lower-level `study`, else the general
    /// case. Errors name the file and the key.
    pub fn read(path: &Path, quiet: bool) -> Result<Self, String> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| format!("cannot read study file {}: {e}", path.display()))?;
        let keys: toml::Table =
            toml::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?;
        if keys.contains_key("study") {
            let study = SquatIocStudy::read(path)?;
            if !quiet {
                eprintln!(
                    "ground truth: {} with w = {:?}, {} trial(s) with {} deg noise ...",
                    study.lower_study_path().display(),
                    study.truth.weights,
                    study.truth.trials,
                    study.truth.noise_deg
                );
            }
            let case = SquatCase::new(&study)?;
            if !quiet {
                eprintln!(
                    "goals (weight order): {}; measured RMSE against the truth (noise floor): {}",
                    case.goal_names().join(", "),
                    case.coordinate_names()
                        .iter()
                        .zip(case.noise_floor_deg())
                        .map(|(n, v)| format!("{n} {v:.3} deg"))
                        .collect::<Vec<_>>()
                        .join(", ")
                );
            }
            return Ok(Self::Squat {
                study: Box::new(study),
                case: Box::new(case),
            });
        }
        let study: GeneralStudy =
            toml::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?;
        study
            .validate()
            .map_err(|e| format!("{}: {e}", path.display()))?;
        let case = GeneralCase::new(study.truth_weights(), study.lower.intervals)
            .ok_or_else(|| {
                format!(
                    "{}: the ground-truth solve of eq. 5.4 did not converge",
                    path.display()
                )
            })?
            .with_start(study.lower.start);
        Ok(Self::General {
            study: Box::new(study),
            case: Box::new(case),
        })
    }

    /// The true weights.
    pub fn truth(&self) -> &[f64] {
        match self {
            Self::General { study, .. } => &study.truth.weights,
            Self::Squat { study, .. } => &study.truth.weights,
        }
    }

    /// The upper-level tables.
    pub fn upper_level(&self) -> UpperLevel<'_> {
        match self {
            Self::General { study, .. } => study.upper_level(),
            Self::Squat { study, .. } => study.upper_level(),
        }
    }

    /// The goals' names in weight order.
    pub fn goal_names(&self) -> Vec<String> {
        match self {
            Self::General { .. } => (1..=4).map(|i| format!("w{i}")).collect(),
            Self::Squat { case, .. } => case.goal_names(),
        }
    }

    /// The residual the upper level's loss is the norm of, at `weights` (for the
    /// identifiability analysis).
    pub fn residual(&self, weights: &[f64]) -> Result<Vec<f64>, String> {
        match self {
            Self::General { case, .. } => case.residual(weights),
            Self::Squat { case, .. } => case.residual(weights),
        }
    }

    /// What [`IocFile::residual`]'s RMS is measured in, and the measurements' noise in
    /// those units when they have any.
    pub fn residual_units(&self) -> (&'static str, Option<f64>) {
        match self {
            Self::General { .. } => ("fraction of each state's range", None),
            Self::Squat { case, .. } => (
                "RMS / range, loss-weighted over the compared signals",
                Some(case.residual_noise()),
            ),
        }
    }

    /// What the table calls the case.
    pub fn title(&self) -> &'static str {
        match self {
            Self::General { .. } => "the general case",
            Self::Squat { .. } => "the squat-to-stand (eq. 5.6)",
        }
    }

    /// Runs the bilevel loop of `options`'s seeds with `runner`, writes the run's files
    /// into `out` (created if missing) and returns them.
    pub fn run<R: SeedRunner>(
        &self,
        options: &IocOptions,
        out: &Path,
        runner: &R,
    ) -> Result<IocOutcome, String> {
        match self {
            Self::General { case, .. } => {
                run_case(self, case.as_ref(), &|_| Vec::new(), options, out, runner)
            }
            Self::Squat { case, .. } => {
                let quiet = options.quiet;
                let extra = |r: &BilevelResult| squat_figures(case, r, quiet);
                run_case(self, case.as_ref(), &extra, options, out, runner)
            }
        }
    }
}

/// The squat case's figures at a seed's best weights: each angle's RMSE against the
/// measurements and against the truth, the fit relative to the noise floor, and the
/// activations' RMSE; a fit well beyond the floor is warned of.
fn squat_figures(case: &SquatCase, r: &BilevelResult, quiet: bool) -> Vec<(String, f64)> {
    let names = case.coordinate_names();
    let floor = case.noise_floor_deg();
    let sol = case.predict(&r.best_weights, None).ok();
    let Some(tr) = sol.as_ref().and_then(|s| s.trajectory()) else {
        return names
            .iter()
            .map(|n| (format!("rmse_{n}_deg"), f64::NAN))
            .collect();
    };
    let (vs_data, vs_truth) = case.rmse_deg(tr);
    // At the true weights the angles are as far from the measurements as the noise (the
    // floor); a fit well beyond it is another basin, not the noise.
    let (worst, ratio) = names
        .iter()
        .zip(vs_data.iter().zip(&floor))
        .map(|(n, (v, f))| (n, v / f.max(1e-12)))
        .fold(
            (None, 0.0),
            |a, (n, r)| if r > a.1 { (Some(n), r) } else { a },
        );
    if ratio > 2.0 && !quiet {
        eprintln!(
            "warning: at the best weights {:.4?} the {} angle is {ratio:.1} times the noise floor from the measurements: the upper level may have stopped in another basin; try a larger --budget or other seeds",
            r.best_weights,
            worst.map_or("", |s| s.as_str())
        );
    }
    let mut out = Vec::new();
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
}

/// What a run does beyond the study file.
#[derive(Debug, Clone, Default)]
pub struct IocOptions {
    /// Run this seed only (its files directly in the output folder), else every seed of
    /// the study (each in `seed-N/`, with `table.md`).
    pub seed: Option<u64>,
    /// The upper-level optimiser, overriding the study's.
    pub optimizer: Option<OptimizerKind>,
    /// Lower-level solves per seed, overriding the study's.
    pub budget: Option<usize>,
    /// Seeds run at the same time (default: the number of cores).
    pub jobs: Option<usize>,
    /// Print no progress lines.
    pub quiet: bool,
}

/// How one seed's bilevel loop runs its batches of lower-level solves.
pub trait SeedRunner: Sync {
    /// Runs the loop for `settings`, appending to (and restarting from) `history`.
    fn run<L: LowerLevel>(
        &self,
        lower: &L,
        settings: &BilevelSettings,
        history: &Path,
    ) -> std::io::Result<BilevelResult>;
}

/// Every batch on this machine's threads.
pub struct LocalRunner;

impl SeedRunner for LocalRunner {
    fn run<L: LowerLevel>(
        &self,
        lower: &L,
        settings: &BilevelSettings,
        history: &Path,
    ) -> std::io::Result<BilevelResult> {
        run_bilevel(lower, settings, Some(history))
    }
}

/// One seed's figures.
pub struct SeedResult {
    /// The seed.
    pub seed: u64,
    /// The bilevel loop's result.
    pub result: BilevelResult,
    /// The relative weight error e_r (the seed's eq. 5.5) of the best weights.
    pub error: f64,
    /// Case-specific figures (name, value), also table columns.
    pub extra: Vec<(String, f64)>,
}

impl SeedResult {
    /// The seed's `summary.json`.
    pub fn summary(&self, optimizer: OptimizerKind, truth: &[f64]) -> Value {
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

/// A finished run.
pub struct IocOutcome {
    /// What `summary.json` holds.
    pub summary: Value,
    /// Every seed's result, in the order of the study's seeds.
    pub seeds: Vec<SeedResult>,
    /// The seed's table 5.1 (`table.md`) of a run over every seed.
    pub table: Option<String>,
    /// The upper-level optimiser that ran.
    pub optimizer: OptimizerKind,
    /// Wall time of the run (s).
    pub seconds: f64,
}

/// Mean and sample standard deviation.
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
pub fn table(
    results: &[SeedResult],
    case: &str,
    truth: &[f64],
    optimizer: OptimizerKind,
) -> String {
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

fn write(path: &Path, text: &str) -> Result<(), String> {
    std::fs::write(path, text).map_err(|e| format!("cannot write {}: {e}", path.display()))
}

fn to_json(v: &Value) -> Result<String, String> {
    serde_json::to_string_pretty(v).map_err(|e| e.to_string())
}

/// The bilevel loop over the seeds of `options` on `lower`, and every file it writes.
fn run_case<L: LowerLevel, R: SeedRunner>(
    file: &IocFile,
    lower: &L,
    extra: &(dyn Fn(&BilevelResult) -> Vec<(String, f64)> + Sync),
    options: &IocOptions,
    out: &Path,
    runner: &R,
) -> Result<IocOutcome, String> {
    let upper = file.upper_level();
    let optimizer = options.optimizer.unwrap_or(upper.upper.optimizer);
    let truth = file.truth().to_vec();
    let single = options.seed.is_some();
    let seeds: Vec<u64> = options.seed.map_or(upper.upper.seeds.clone(), |s| vec![s]);
    let history_of = |seed: u64| -> PathBuf {
        if single {
            out.join("history.csv")
        } else {
            out.join(format!("seed-{seed}")).join("history.csv")
        }
    };
    std::fs::create_dir_all(out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;
    for &seed in &seeds {
        if let Some(dir) = history_of(seed).parent() {
            std::fs::create_dir_all(dir)
                .map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
        }
    }
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let jobs = options.jobs.unwrap_or(cores).clamp(1, seeds.len().max(1));
    let start = std::time::Instant::now();
    let run_seed = |&seed: &u64| -> Result<SeedResult, String> {
        let mut settings = upper.run_settings(seed, options.optimizer, options.budget);
        settings.progress = !options.quiet;
        settings.label = format!("seed {seed}: ");
        let hist = history_of(seed);
        let result = runner
            .run(lower, &settings, &hist)
            .map_err(|e| format!("history {}: {e}", hist.display()))?;
        let error = weight_error(&result.best_weights, &truth);
        if !options.quiet {
            eprintln!(
                "seed {seed}: w = {:.4?}  e_r = {error:.4}  {} solves in {:.1} s",
                result.best_weights,
                result.history.len(),
                result.seconds
            );
        }
        let extra = extra(&result);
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
    let seconds = start.elapsed().as_secs_f64();
    if single {
        let r = done.first().ok_or("no seed ran")?;
        let summary = r.summary(optimizer, &truth);
        write(&out.join("summary.json"), &to_json(&summary)?)?;
        return Ok(IocOutcome {
            summary,
            seeds: done,
            table: None,
            optimizer,
            seconds,
        });
    }
    // The multi-seed run: per-seed summaries, the combined history, the table.
    let w_names: Vec<String> = (1..=truth.len()).map(|i| format!("w{i}")).collect();
    let mut combined = format!(
        "seed,{},loss,status,iterations,seconds\n",
        w_names.join(",")
    );
    for r in &done {
        write(
            &out.join(format!("seed-{}", r.seed)).join("summary.json"),
            &to_json(&r.summary(optimizer, &truth))?,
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
    write(&out.join("history.csv"), &combined)?;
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
        "solve_seconds": seconds,
        "seeds": done.iter().map(|r| r.summary(optimizer, &truth)).collect::<Vec<_>>(),
    });
    write(&out.join("summary.json"), &to_json(&summary)?)?;
    let t = table(&done, file.title(), &truth, optimizer);
    write(&out.join("table.md"), &t)?;
    Ok(IocOutcome {
        summary,
        seeds: done,
        table: Some(t),
        optimizer,
        seconds,
    })
}

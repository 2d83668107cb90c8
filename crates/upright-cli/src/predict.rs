//! `upright predict`: one prediction from a study file (torque- or, with `[muscles]`,
//! muscle-driven: the study layer decides), with its result folder (`solution.sto`,
//! `timeseries.csv`, `summary.json`) and a short human summary: the goals, the muscles'
//! settings when the summary has them, the seat-off and peaks when it has peaks.

use crate::CliError;
use clap::Args;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;
use upright_study::output::Summary;
use upright_study::prepare::prepare;
use upright_study::results::write_prediction;
use upright_study::study::Study;

/// Arguments of `upright predict`.
#[derive(Debug, Args)]
pub struct PredictArgs {
    /// The study file (TOML), such as `studies/sts_amputee_left.toml`.
    pub study: PathBuf,
    /// Output folder (created; default: the study's `outputs.directory`).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Parameters, `name=value` separated by commas (e.g. `prosthesis.stiffness=600`);
    /// accepted names: see `upright sweep --help`.
    #[arg(long, default_value = "")]
    pub set: String,
    /// Mesh intervals, overriding the study's.
    #[arg(long)]
    pub intervals: Option<usize>,
    /// Start from this trajectory instead of the study's first guess: upright's own
    /// `solution.sto` or a MocoTrajectory of the same model (as Moco's `setGuessFile`);
    /// interpolated onto the mesh in normalised time. Overrides `first_guess.file`.
    #[arg(long)]
    pub guess: Option<PathBuf>,
    /// Threads for the starts of a multi-start search (`[search] starts`); the result
    /// does not depend on it (default: the machine's cores).
    #[arg(long)]
    pub jobs: Option<usize>,
    /// No progress lines.
    #[arg(long)]
    pub quiet: bool,
    /// Write the KKT matrices of the solve (on the study's mesh) into this folder as
    /// Matrix Market files, for `upright bench kkt` (ripopt backend; one start only).
    #[arg(long)]
    pub kkt_dump: Option<PathBuf>,
    /// The iterations whose KKT matrices `--kkt-dump` writes, comma-separated.
    #[arg(long, default_value = "1,10,30", value_delimiter = ',')]
    pub kkt_iterations: Vec<usize>,
}

/// Parses `a=1,b=2` into (name, value) pairs.
pub fn parse_set(text: &str) -> Result<Vec<(String, f64)>, CliError> {
    let mut out = Vec::new();
    for item in text.split(',').map(str::trim).filter(|s| !s.is_empty()) {
        let Some((k, v)) = item.split_once('=') else {
            return Err(format!(
                "--set: `{item}` is not name=value (e.g. prosthesis.stiffness=600)"
            )
            .into());
        };
        let q = upright_study::study::Quantity::Text(v.trim().to_string());
        let value = q.si(k.trim()).map_err(|e| format!("--set: {e}"))?;
        out.push((k.trim().to_string(), value));
    }
    Ok(out)
}

/// Reads a study and applies a mesh override.
pub fn read_study(path: &Path, intervals: Option<usize>) -> Result<Study, CliError> {
    let mut study = Study::read(path)?;
    if let Some(n) = intervals {
        match study.mesh.as_mut() {
            Some(m) => m.intervals = n,
            None => {
                return Err(format!(
                    "{}: --intervals needs a [mesh] section in the study",
                    path.display()
                )
                .into())
            }
        }
    }
    Ok(study)
}

/// A progress printer: iteration, objective, infeasibility, elapsed time and the limits.
pub fn progress_printer(
    label: String,
    max_iterations: usize,
    max_seconds: f64,
    quiet: bool,
) -> impl FnMut(&upright_ocp::Iteration) -> bool {
    let start = Instant::now();
    let mut last = Instant::now();
    move |it: &upright_ocp::Iteration| {
        if !quiet && last.elapsed().as_secs_f64() >= 2.0 {
            eprintln!(
                "{label}iteration {:>4}/{max_iterations}  objective {:.6e}  infeasibility {:.2e}  {:.0} s of at most {:.0} s",
                it.iteration,
                it.objective,
                it.primal_infeasibility,
                start.elapsed().as_secs_f64(),
                max_seconds
            );
            last = Instant::now();
        }
        true
    }
}

/// The peaks table of a summary, as lines.
pub fn peaks_table(summary: &Summary) -> Vec<String> {
    let mut lines = vec![format!(
        "{:<12} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9}",
        "side", "hip ext", "knee ext", "ankle pf", "GRF", "ankle df", "hip flex"
    )];
    lines.push(format!(
        "{:<12} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9}",
        "", "N·m", "N·m", "N·m", "BW", "deg", "deg"
    ));
    for (side, p) in &summary.peaks {
        lines.push(format!(
            "{:<12} {:>9.1} {:>9.1} {:>9.1} {:>9.3} {:>9.1} {:>9.1}",
            side,
            p.hip_extension_moment,
            p.knee_extension_moment,
            p.ankle_plantarflexion_moment,
            p.grf_vertical_peak_bw,
            p.ankle_dorsiflexion_peak_deg,
            p.hip_flexion_peak_deg
        ));
    }
    lines
}

/// The activation dynamics and tendons used, in one line (values all muscles share, or
/// a pointer to `summary.json` where they differ).
fn muscle_settings_line(m: &upright_study::output::MuscleSettings) -> String {
    let value = |v: Option<f64>, unit: &str| match v {
        Some(v) => format!("{v}{unit}"),
        None => "per muscle".to_string(),
    };
    format!(
        "muscles: activation time constant {}, deactivation {}, smoothing b {}; tendons {}{}",
        value(m.activation_time_constant_s, " s"),
        value(m.deactivation_time_constant_s, " s"),
        value(m.activation_dynamics_smoothing, ""),
        m.tendon.as_deref().unwrap_or("per muscle"),
        if m.activation_time_constant_s.is_none()
            || m.deactivation_time_constant_s.is_none()
            || m.activation_dynamics_smoothing.is_none()
            || m.tendon.is_none()
        {
            " (see summary.json, muscles.per_muscle)"
        } else {
            ""
        }
    )
}

/// Runs `upright predict`.
pub fn run(args: &PredictArgs) -> Result<ExitCode, CliError> {
    crate::pipe::stop_solves_on_interrupt();
    let mut study = read_study(&args.study, args.intervals)?;
    if let Some(g) = &args.guess {
        let cwd = std::env::current_dir().map_err(|e| format!("--guess: {e}"))?;
        study.first_guess.file = Some(cwd.join(g));
    }
    let out = args
        .out
        .clone()
        .or_else(|| study.outputs.directory.clone())
        .ok_or_else(|| {
            format!(
                "{}: give --out DIR (the study has no outputs.directory)",
                args.study.display()
            )
        })?;
    if let Some(dir) = &args.kkt_dump {
        if study.search.starts > 1 {
            return Err(format!(
                "{}: --kkt-dump writes one solve's matrices; the study searches from {} starts \
                 (set [search] starts = 1)",
                args.study.display(),
                study.search.starts
            )
            .into());
        }
        study.solver.kkt_dump = Some(upright_ocp::kkt::KktDump {
            dir: dir.clone(),
            iterations: args.kkt_iterations.clone(),
        });
    }
    let set = parse_set(&args.set)?;
    let begin = Instant::now();
    let prepared = prepare(&study, &set)?;
    let setup = begin.elapsed().as_secs_f64();
    if !args.quiet {
        eprintln!(
            "{}: {}; set-up took {setup:.2} s",
            args.study.display(),
            prepared.describe()
        );
    }
    let mut progress = progress_printer(
        String::new(),
        prepared.settings.max_iterations,
        prepared.settings.max_wall_seconds,
        args.quiet,
    );
    let starts = prepared.study.search.starts;
    let jobs = args
        .jobs
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    if !args.quiet && prepared.study.search.is_search() {
        let coarse = if prepared.study.search.coarse_first {
            ", each on half the mesh first"
        } else {
            ""
        };
        eprintln!("searching from {starts} start(s) on {jobs} threads{coarse}");
    }
    let quiet = args.quiet;
    // A search's reports (a single solve reports through `progress`).
    let done = move |r: &upright_study::output::StartRecord, count: usize, elapsed: f64| {
        if !quiet {
            let left = elapsed / count as f64 * (starts - count) as f64;
            eprintln!(
                "start {} ({}): {} after {} iterations{}, objective {:.6}, {:.1} s; {count}/{starts} done, about {left:.0} s left",
                r.index,
                r.strategy,
                r.status,
                r.iterations,
                if r.budget_spent { " (iteration budget spent)" } else { "" },
                r.objective,
                r.seconds
            );
        }
    };
    let max_it = prepared.settings.max_iterations;
    let last = std::sync::Mutex::new(Instant::now());
    let begin_search = Instant::now();
    let each = move |k: usize, mesh: &str, it: &upright_ocp::Iteration| {
        if quiet {
            return;
        }
        if let Ok(mut l) = last.lock() {
            if l.elapsed().as_secs_f64() >= 2.0 {
                *l = Instant::now();
                eprintln!(
                    "start {k} ({mesh} mesh): iteration {:>4}/{max_it}  objective {:.6e}  infeasibility {:.2e}  {:.0} s",
                    it.iteration,
                    it.objective,
                    it.primal_infeasibility,
                    begin_search.elapsed().as_secs_f64()
                );
            }
        }
    };
    let (solution, search) =
        upright_study::search::solve_prediction(&prepared, jobs, &done, &each, &mut progress)?;
    let summary = write_prediction(&out, &prepared, &solution, search.clone())?;
    if let Some(search) = search {
        println!(
            "search: {} starts, {} distinct optima; kept start {} ({})",
            search.starts.len(),
            search.optima,
            search.best,
            upright_study::search::strategy_label(&prepared, search.best)
        );
        for r in &search.starts {
            println!(
                "  start {:>2} {:<14} {:<22} {:>4} its{}  objective {:.6}  optimum {}{}",
                r.index,
                r.strategy,
                r.status.to_string(),
                r.iterations,
                r.coarse_iterations
                    .map_or(String::new(), |c| format!(" (+{c} coarse)")),
                r.objective,
                r.optimum.map_or("-".to_string(), |o| o.to_string()),
                match r.budget_spent {
                    true => "  (given up: iteration budget spent)",
                    false => "",
                }
            );
        }
    }
    println!(
        "{}: {} after {} iterations in {:.2} s (solve {:.2} s), objective {:.6}",
        args.study.display(),
        solution.status,
        solution.iterations,
        begin.elapsed().as_secs_f64(),
        solution.timings.total_seconds,
        solution.objective
    );
    for (k, v) in &summary.goals {
        println!("  {k:<24} {v:.6}");
    }
    if let Some(m) = &summary.muscles {
        println!("{}", muscle_settings_line(m));
    }
    if !summary.peaks.is_empty() {
        match summary.seat_off_time {
            Some(t) => println!(
                "seat-off at {t:.3} s; body weight {:.1} N",
                summary.body_weight_newtons
            ),
            None => println!(
                "no seat-off found; body weight {:.1} N",
                summary.body_weight_newtons
            ),
        }
        for l in peaks_table(&summary) {
            println!("{l}");
        }
    }
    if let Some(p) = &summary.plausibility {
        for l in plausibility_lines(p) {
            println!("{l}");
        }
    }
    Ok(finish(&solution, &out))
}

/// The plausibility block in a few lines: how many checks are inside their bands, then
/// one warning per line with its number, band and source.
pub fn plausibility_lines(p: &upright_study::output::Plausibility) -> Vec<String> {
    let outside = p.warnings.len();
    let mut lines = vec![format!(
        "plausibility: {} of {} checks inside their published bands{}",
        p.checks.len() - outside,
        p.checks.len(),
        if outside == 0 { "" } else { "; WARNINGS:" }
    )];
    lines.extend(p.warnings.iter().map(|w| format!("  {w}")));
    lines
}

/// The end of a prediction's human summary: the worst constraints of a solve that did
/// not converge, where the files are; exit code 0 when it converged, else 1.
fn finish(solution: &upright_ocp::Solution, out: &Path) -> ExitCode {
    if !solution.converged() {
        println!("NOT CONVERGED: worst constraints:");
        for v in solution.worst_violations.iter().take(5) {
            println!("  {} by {:.3e}", v.description, v.amount);
        }
    }
    println!("written: {}", out.display());
    if solution.converged() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    }
}

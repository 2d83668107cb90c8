//! `upright sweep`: every member of a study's parameter list, each in its own folder,
//! with `sweep.csv` and `sweep.md` tabulating the peaks (the seed's table 3.4 layout).

use crate::predict::read_study;
use crate::CliError;
use clap::Args;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;
use upright_study::study::{Quantity, PARAMETERS};
use upright_study::sweep_run::{
    member_dir, polish_sweep, read_results, run_sweep, Member, SweepEvent,
};
use upright_study::sweep_table::{sweep_csv, sweep_md};

/// Arguments of `upright sweep`.
#[derive(Debug, Args)]
#[command(after_help = format!("Parameters a sweep accepts: {PARAMETERS}"))]
pub struct SweepArgs {
    /// The study file (TOML) with a [sweep] section, or any prediction study with --set.
    pub study: PathBuf,
    /// Output folder (created): one folder per member, sweep.csv, sweep.md.
    #[arg(long)]
    pub out: PathBuf,
    /// A swept parameter and its values, e.g. `prosthesis.stiffness=400,600,800,1000`
    /// (repeat for more parameters, each with as many values); replaces the study's
    /// [sweep] section.
    #[arg(long)]
    pub set: Vec<String>,
    /// Members solved at once (default: the number of cores).
    #[arg(long)]
    pub jobs: Option<usize>,
    /// Polishing rounds after the members are solved (default 2): each member solved
    /// again from its two nearest members' solutions of the previous round, the lowest
    /// objective kept; rounds stop early when one improves nothing. 0 turns it off.
    #[arg(long, default_value_t = 2)]
    pub polish_rounds: usize,
    /// Mesh intervals, overriding the study's.
    #[arg(long)]
    pub intervals: Option<usize>,
    /// No progress lines.
    #[arg(long)]
    pub quiet: bool,
}

/// The members from `--set` options.
fn members_from_set(set: &[String]) -> Result<Vec<Member>, CliError> {
    let mut columns: Vec<(String, Vec<f64>)> = Vec::new();
    for item in set {
        let Some((name, values)) = item.split_once('=') else {
            return Err(format!(
                "--set `{item}`: expected name=v1,v2,... (e.g. prosthesis.stiffness=400,600)"
            )
            .into());
        };
        let name = name.trim().to_string();
        let values = values
            .split(',')
            .map(|v| Quantity::Text(v.trim().to_string()).si(&name))
            .collect::<Result<Vec<f64>, String>>()
            .map_err(|e| format!("--set: {e}"))?;
        if let Some((_, first)) = columns.first() {
            if first.len() != values.len() {
                return Err(format!("--set `{name}` has {} values, the first parameter {}; give each the same number", values.len(), first.len()).into());
            }
        }
        columns.push((name, values));
    }
    let n = columns.first().map_or(0, |c| c.1.len());
    Ok((0..n)
        .map(|i| columns.iter().map(|(k, v)| (k.clone(), v[i])).collect())
        .collect())
}

/// Runs `upright sweep`.
pub fn run(args: &SweepArgs) -> Result<ExitCode, CliError> {
    let study = read_study(&args.study, args.intervals)?;
    let members = if args.set.is_empty() {
        study
            .sweep
            .members()
            .map_err(|e| format!("{}: {e}", args.study.display()))?
    } else {
        members_from_set(&args.set)?
    };
    if members.is_empty() {
        return Err(format!(
            "{}: nothing to sweep: add a [sweep] section or give --set name=v1,v2,...",
            args.study.display()
        )
        .into());
    }
    let jobs = args
        .jobs
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let begin = Instant::now();
    let quiet = args.quiet;
    let names: Vec<String> = members.iter().map(member_dir).collect();
    let report = |e: &SweepEvent| {
        if quiet {
            return;
        }
        let t = begin.elapsed().as_secs_f64();
        match e {
            SweepEvent::Skipped { index } => {
                eprintln!("[{t:7.1} s] {}: finished by an earlier run, skipped", names[*index])
            }
            SweepEvent::Started { index } => eprintln!(
                "[{t:7.1} s] {}: started from its own starts",
                names[*index]
            ),
            SweepEvent::Iteration {
                index,
                iteration,
                objective,
                infeasibility,
            } => eprintln!(
                "[{t:7.1} s] {}: iteration {iteration}, objective {objective:.6e}, infeasibility {infeasibility:.2e}",
                names[*index]
            ),
            SweepEvent::Polished {
                index,
                from,
                before,
                after,
                kept,
            } => eprintln!(
                "[{t:7.1} s] {}: from {}: objective {after:.6} against {before:.6}, {}",
                names[*index],
                names[*from],
                if *kept { "kept" } else { "not kept" }
            ),
            SweepEvent::Finished {
                index,
                status,
                iterations,
                seconds,
                done,
                total,
                seconds_left,
            } => eprintln!(
                "[{t:7.1} s] {}: {status} after {iterations} iterations in {seconds:.1} s; {done}/{total} done, about {seconds_left:.0} s left",
                names[*index]
            ),
        }
    };
    let mut results = run_sweep(&study, &members, &args.out, jobs, &report)?;
    if args.polish_rounds > 0 {
        let n = polish_sweep(
            &study,
            &members,
            &args.out,
            jobs,
            args.polish_rounds,
            &report,
        )?;
        if !quiet {
            eprintln!("polish: {n} member solutions improved");
        }
        results = read_results(&members, &args.out)?;
    }
    let csv = sweep_csv(&results);
    std::fs::write(args.out.join("sweep.csv"), &csv)
        .map_err(|e| format!("{}: {e}", args.out.join("sweep.csv").display()))?;
    let title = format!("Sweep of {}", args.study.display());
    let md = sweep_md(&title, &results);
    std::fs::write(args.out.join("sweep.md"), &md)
        .map_err(|e| format!("{}: {e}", args.out.join("sweep.md").display()))?;
    println!("{md}");
    println!(
        "{} members in {:.1} s; written: {}",
        results.len(),
        begin.elapsed().as_secs_f64(),
        args.out.display()
    );
    let all = results.iter().all(|r| r.summary.converged);
    Ok(if all {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

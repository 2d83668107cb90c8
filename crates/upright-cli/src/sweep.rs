//! `upright sweep`: every member of a study's parameter list, each in its own folder,
//! with `sweep.csv` and `sweep.md` tabulating the peaks (the seed's table 3.4 layout).

use crate::predict::read_study;
use crate::sweep_slurm::{
    check_directive_path, member_states, queued_collect_jobs, submit, MemberState, SlurmPlan,
};
use crate::CliError;
use clap::Args;
use std::path::Path;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;
use upright_study::study::{Quantity, PARAMETERS};
use upright_study::sweep_run::{
    member_dir, members_from_columns, polish_sweep, read_existing, read_results, run_member,
    run_sweep, Member, MemberResult, SweepEvent,
};

/// Arguments of `upright sweep`.
#[derive(Debug, Args)]
#[command(after_help = format!("Parameters a sweep accepts: {PARAMETERS}"))]
pub struct SweepArgs {
    /// The study file (TOML) with a [sweep] section, or any prediction study with --set;
    /// with --status, the sweep's folder.
    pub study: PathBuf,
    /// Output folder (created): one folder per member, sweep.csv, sweep.md.
    #[arg(long, required_unless_present = "status")]
    pub out: Option<PathBuf>,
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
    /// Solve this member alone (index from 0, in the sweep's order) from its own starts,
    /// unless its folder is complete (what each task of a --slurm array runs).
    #[arg(long, conflicts_with_all = ["collect", "slurm"])]
    pub member: Option<usize>,
    /// Build the tables from the members that exist (listing the missing ones); when
    /// all exist, polish first as a local sweep does.
    #[arg(long, conflicts_with = "slurm")]
    pub collect: bool,
    /// Run the sweep as a SLURM job array (DIR/slurm/sweep.sbatch, one task per member or
    /// per --members-per-task) with a collection job after it (DIR/slurm/collect.sbatch).
    #[arg(long)]
    pub slurm: bool,
    /// --slurm: the partition.
    #[arg(long, requires = "slurm")]
    pub partition: Option<String>,
    /// --slurm: the time limit of each task (HH:MM:SS).
    #[arg(long, requires = "slurm")]
    pub time: Option<String>,
    /// --slurm: cores of the collection job (its polishing's --jobs); each array task
    /// takes one core, as a member's solve runs on one thread.
    #[arg(long, default_value_t = 1, requires = "slurm")]
    pub cpus_per_task: usize,
    /// --slurm: at most this many tasks at once.
    #[arg(long, requires = "slurm")]
    pub array_max: Option<usize>,
    /// --slurm: members solved one after the other by each task.
    #[arg(long, default_value_t = 1, requires = "slurm")]
    pub members_per_task: usize,
    /// --slurm: write and print the scripts, submit nothing.
    #[arg(long, requires = "slurm")]
    pub dry_run: bool,
    /// --slurm: submit only the members without a complete folder.
    #[arg(long, requires = "slurm")]
    pub resume: bool,
    /// --slurm: the command that runs upright on the cluster's nodes.
    #[arg(long, default_value = "upright", requires = "slurm")]
    pub command: String,
    /// Report each member of a submitted sweep (the positional argument is its folder):
    /// finished, running, pending, failed (from `squeue` and the folders).
    #[arg(long)]
    pub status: bool,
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
        columns.push((name, values));
    }
    members_from_columns(&columns).map_err(|e| format!("--set: {e}").into())
}

/// Runs `upright sweep`.
pub fn run(args: &SweepArgs) -> Result<ExitCode, CliError> {
    if args.status {
        return status(&args.study);
    }
    let out = args.out.clone().ok_or("--out DIR is needed")?;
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
    if args.slurm {
        return slurm(args, &out, &members, &names);
    }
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
    if let Some(i) = args.member {
        let r = run_member(&study, &members, &out, i, &report)?;
        println!(
            "member {i} ({}): {}, objective {:.6}, in {}",
            names.get(i).map_or("", |s| s.as_str()),
            r.summary.status,
            r.summary.objective,
            r.dir.display()
        );
        return Ok(if r.summary.converged {
            ExitCode::SUCCESS
        } else {
            ExitCode::from(1)
        });
    }
    let mut results = if args.collect {
        let (done, missing) = read_existing(&members, &out)?;
        if !missing.is_empty() {
            let list: Vec<&str> = missing.iter().map(|&i| names[i].as_str()).collect();
            eprintln!(
                "collect: {} of {} members missing (not polished): {}",
                missing.len(),
                members.len(),
                list.join(", ")
            );
            write_tables(args, &out, &done)?;
            return Ok(ExitCode::from(1));
        }
        done
    } else {
        run_sweep(&study, &members, &out, jobs, &report)?
    };
    if args.polish_rounds > 0 {
        let n = polish_sweep(&study, &members, &out, jobs, args.polish_rounds, &report)?;
        if !quiet {
            eprintln!("polish: {n} member solutions improved");
        }
        results = read_results(&members, &out)?;
    }
    let md = write_tables(args, &out, &results)?;
    println!("{md}");
    println!(
        "{} members in {:.1} s; written: {}",
        results.len(),
        begin.elapsed().as_secs_f64(),
        out.display()
    );
    let all = results.iter().all(|r| r.summary.converged);
    Ok(if all {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

/// Writes `sweep.csv` and `sweep.md` of `results`; returns the markdown.
fn write_tables(
    args: &SweepArgs,
    out: &Path,
    results: &[MemberResult],
) -> Result<String, CliError> {
    let title = format!("Sweep of {}", args.study.display());
    Ok(upright_study::sweep_table::write_tables(
        out, &title, results,
    )?)
}

/// `--slurm`: writes the job scripts and submits them (see `sweep_slurm`).
fn slurm(
    args: &SweepArgs,
    out: &Path,
    members: &[Member],
    names: &[String],
) -> Result<ExitCode, CliError> {
    if args.cpus_per_task == 0 || args.members_per_task == 0 || args.array_max == Some(0) {
        return Err(
            "--cpus-per-task, --members-per-task and --array-max must be at least 1".into(),
        );
    }
    check_directive_path(out, "the sweep folder")?;
    let todo: Vec<usize> = if args.resume && !args.dry_run && out.join("slurm/jobs.json").exists() {
        // Members still queued or running are left to their tasks, and no second
        // collection job may polish beside a first.
        let queued = queued_collect_jobs(out)?;
        if !queued.is_empty() {
            return Err(format!(
                "--resume: the collection job {} of an earlier submission is still queued or \
                 running; wait for it (upright sweep {} --status) or scancel it first",
                queued.join(", "),
                out.display()
            )
            .into());
        }
        let (recorded, states) = member_states(out)?;
        (0..members.len())
            .filter(|&i| !out.join(&names[i]).join("summary.json").exists())
            .filter(|&i| {
                let at = recorded.iter().position(|n| *n == names[i]);
                !matches!(
                    at.map(|k| states[k]),
                    Some(MemberState::Running | MemberState::Pending)
                )
            })
            .collect()
    } else if args.resume {
        (0..members.len())
            .filter(|&i| !out.join(&names[i]).join("summary.json").exists())
            .collect()
    } else {
        (0..members.len()).collect()
    };
    if todo.is_empty() {
        println!(
            "--resume: nothing to submit: every member of {} is complete, queued or running",
            out.display()
        );
        return Ok(ExitCode::SUCCESS);
    }
    let mut member_args = Vec::new();
    for s in &args.set {
        member_args.push("--set".to_string());
        member_args.push(s.clone());
    }
    if let Some(n) = args.intervals {
        member_args.push("--intervals".to_string());
        member_args.push(n.to_string());
    }
    let plan = SlurmPlan {
        command: &args.command,
        study: &args.study,
        out,
        member_args,
        polish_rounds: args.polish_rounds,
        partition: args.partition.as_deref(),
        time: args.time.as_deref(),
        cpus_per_task: args.cpus_per_task,
        array_max: args.array_max,
        members_per_task: args.members_per_task,
    };
    print!("{}", submit(&plan, names, &todo, args.dry_run)?);
    Ok(ExitCode::SUCCESS)
}

/// `--status`: every member's state.
fn status(dir: &Path) -> Result<ExitCode, CliError> {
    let (names, states) = member_states(dir)?;
    let count = |s: MemberState| states.iter().filter(|x| **x == s).count();
    for (n, s) in names.iter().zip(&states) {
        let word = match s {
            MemberState::Finished => "finished",
            MemberState::Running => "running",
            MemberState::Pending => "pending",
            MemberState::Failed => "failed (no longer queued, no complete folder)",
            MemberState::NotSubmitted => "not submitted",
        };
        println!("{n:<40} {word}");
    }
    println!(
        "{} members: {} finished, {} running, {} pending, {} failed, {} not submitted",
        names.len(),
        count(MemberState::Finished),
        count(MemberState::Running),
        count(MemberState::Pending),
        count(MemberState::Failed),
        count(MemberState::NotSubmitted)
    );
    let complete = count(MemberState::Finished) == names.len();
    Ok(if complete {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

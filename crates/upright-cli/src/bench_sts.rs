//! `upright bench sts`: the nominal amputee sit-to-stand from its first guess (median of
//! `--repeats` solves) and the four-member prosthetic-stiffness sweep, run afresh.

use crate::bench::BenchArgs;
use crate::predict::read_study;
use crate::CliError;
use std::path::Path;
use std::process::ExitCode;
use std::time::Instant;
use upright_study::predict::prepare;
use upright_study::sweep_run::run_sweep;

/// Runs the suite from the repository root (the studies are read from `studies/`).
pub fn run(args: &BenchArgs) -> Result<ExitCode, CliError> {
    let nominal = Path::new("studies/sts_amputee_left.toml");
    let study = read_study(nominal, args.intervals)?;
    let mesh = study.mesh.as_ref().map_or(0, |m| m.intervals);
    println!(
        "{}: {mesh} intervals, Hermite-Simpson, tolerance {:e}, from the first guess; {} solves",
        nominal.display(),
        study.solver.tolerance,
        args.repeats
    );
    println!(
        "| run | status | iterations | objective | total s | set-up s | derivatives s | solver s |"
    );
    println!("|---:|---|---:|---:|---:|---:|---:|---:|");
    let mut totals = Vec::new();
    for r in 0..args.repeats {
        let begin = Instant::now();
        let p = prepare(&study, &[])?;
        let setup = begin.elapsed().as_secs_f64();
        let s = p.solve(None, None)?;
        let total = begin.elapsed().as_secs_f64();
        println!(
            "| {} | {} | {} | {:.6} | {:.2} | {:.2} | {:.2} | {:.2} |",
            r + 1,
            s.status,
            s.iterations,
            s.objective,
            total,
            setup,
            s.timings.evaluation_seconds,
            s.timings.solver_seconds
        );
        totals.push(total);
    }
    totals.sort_by(f64::total_cmp);
    println!(
        "median total {:.2} s (target: under 5 s)",
        totals[totals.len() / 2]
    );
    if args.no_sweep {
        return Ok(ExitCode::SUCCESS);
    }
    let sweep_path = Path::new("studies/sts_stiffness_sweep.toml");
    let sweep = read_study(sweep_path, args.intervals)?;
    let members = sweep
        .sweep
        .members()
        .map_err(|e| format!("{}: {e}", sweep_path.display()))?;
    let dir = std::env::temp_dir().join(format!("upright-bench-sweep-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let jobs = std::thread::available_parallelism().map_or(1, |n| n.get());
    let begin = Instant::now();
    let results = run_sweep(&sweep, &members, &dir, jobs, &|_| {})?;
    let secs = begin.elapsed().as_secs_f64();
    let _ = std::fs::remove_dir_all(&dir);
    println!();
    println!(
        "{}: {} members, {jobs} at a time, from scratch",
        sweep_path.display(),
        results.len()
    );
    println!("| member | status | iterations | solve s |");
    println!("|---|---|---:|---:|");
    for r in &results {
        println!(
            "| {} | {} | {} | {:.2} |",
            upright_study::sweep_run::member_dir(&r.member),
            r.summary.status,
            r.summary.iterations,
            r.summary.solve_seconds
        );
    }
    println!("sweep wall time {secs:.2} s (target: under 15 s)");
    Ok(ExitCode::SUCCESS)
}

//! The solves of `upright bench sts` and `upright bench squat`: one study solved from
//! its first guess `--repeats` times, a table row per solve, whatever its formulation.

use crate::CliError;
use std::path::Path;
use std::time::Instant;
use upright_study::prepare::{prepare, Prepared};
use upright_study::study::Study;

/// Solves `study` (read from `path`) `repeats` times, printing a header and one table
/// row per solve (with the objective's difference from `reference`, Moco's, when
/// given); returns the median total time (s) and the last preparation.
pub fn solves(
    path: &Path,
    study: &Study,
    repeats: u32,
    reference: Option<f64>,
) -> Result<(f64, Prepared), CliError> {
    let mesh = study.mesh.as_ref().map_or(0, |m| m.intervals);
    println!(
        "{}: {mesh} intervals, Hermite-Simpson, tolerance {:e}, from the first guess; {repeats} solves",
        path.display(),
        study.solver.tolerance,
    );
    let versus_head = if reference.is_some() {
        " vs Moco |"
    } else {
        ""
    };
    let versus_rule = if reference.is_some() { "---:|" } else { "" };
    println!(
        "| run | status | iterations | objective |{versus_head} total s | set-up s | derivatives s | solver s |"
    );
    println!("|---:|---|---:|---:|{versus_rule}---:|---:|---:|---:|");
    let mut totals = Vec::new();
    let mut last = None;
    for r in 0..repeats.max(1) {
        let begin = Instant::now();
        let p = prepare(study, &[])?;
        let setup = begin.elapsed().as_secs_f64();
        let s = if p.study.search.is_search() {
            let jobs = std::thread::available_parallelism().map_or(1, |n| n.get());
            let (s, search) =
                upright_study::search::search(&p, jobs, &|_, _, _| {}, &|_, _, _| {})?;
            let coarse: usize = search
                .starts
                .iter()
                .filter_map(|r| r.coarse_iterations)
                .sum();
            if coarse > 0 || search.starts.len() > 1 {
                println!(
                    "(search: {} start(s), kept start {}; {coarse} coarse-mesh iterations before)",
                    search.starts.len(),
                    search.best
                );
            }
            s
        } else {
            p.solve(None, None)?
        };
        let total = begin.elapsed().as_secs_f64();
        let versus = reference.map_or(String::new(), |m| {
            format!(" {:+.2} % |", 100.0 * (s.objective / m - 1.0))
        });
        println!(
            "| {} | {} | {} | {:.6} |{versus} {:.2} | {:.2} | {:.2} | {:.2} |",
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
        last = Some(p);
    }
    totals.sort_by(f64::total_cmp);
    let median = totals[totals.len() / 2];
    let last = last.ok_or("no solve was run")?;
    Ok((median, last))
}

//! Running every member of a sweep: each in its own folder, several at once, resumable,
//! with a result that depends on the study file alone.
//!
//! First every member is solved from its own starts (the study's first guess, or its
//! `[search]`), independently of the others, so the order in which members finish (the
//! number of jobs) changes nothing. Then polishing rounds: in each round every member is
//! solved again from the solutions its two nearest members had at the end of the previous
//! round (in later rounds only those that changed), and the lowest converged objective is
//! kept (ties to the nearer member). A round
//! reads only the previous round's files and writes its candidates aside, committing them
//! when the whole round is done, so a round's result does not depend on scheduling either;
//! `polish.json` records the rounds done. A member whose folder already has
//! `summary.json` is finished and is not run again, and a killed sweep restarted with the
//! same file reaches the same numbers. A member's files are written into a staging
//! folder (`.partial-<member>`) and moved into place in one rename, so a sweep killed
//! while writing leaves no member folder half-written; a restart removes what staging
//! folders a kill left.

use crate::output::Summary;
use crate::prepare::prepare;
use crate::results::write_results;
use crate::study::Study;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::Instant;
use upright_ocp::SolveStatus;

mod polish;
pub use polish::polish_sweep;

/// One member: its parameter values (name, SI value).
pub type Member = Vec<(String, f64)>;

/// A parameter value as shown in names and tables: SI, rounded to 1e-6.
pub fn short_value(v: f64) -> String {
    format!("{}", (v * 1e6).round() / 1e6)
}

/// The folder name of a member, e.g. `prosthesis.stiffness=400` (values in SI units,
/// rounded to 1e-6: `bounds.ankle_angle_l.max=0.261799` for 15 deg).
pub fn member_dir(member: &Member) -> String {
    if member.is_empty() {
        return "nominal".into();
    }
    member
        .iter()
        .map(|(k, v)| format!("{k}={}", short_value(*v)))
        .collect::<Vec<_>>()
        .join("_")
}

/// The members of a sweep given as columns (parameter name, its values; member k takes
/// every column's k-th value): an error when the columns differ in length or none has a
/// value.
pub fn members_from_columns(columns: &[(String, Vec<f64>)]) -> Result<Vec<Member>, String> {
    let Some((first, values)) = columns.first() else {
        return Err("nothing to sweep: give a parameter and its values".into());
    };
    for (name, v) in columns {
        if v.len() != values.len() {
            return Err(format!(
                "parameter `{name}` has {} values, `{first}` {}; give each the same number",
                v.len(),
                values.len()
            ));
        }
    }
    if values.is_empty() {
        return Err(format!("nothing to sweep: `{first}` has no values"));
    }
    Ok((0..values.len())
        .map(|i| columns.iter().map(|(k, v)| (k.clone(), v[i])).collect())
        .collect())
}

/// What a sweep reports as it goes.
#[derive(Debug, Clone)]
pub enum SweepEvent {
    /// A member was found finished by an earlier run.
    Skipped {
        /// Member index.
        index: usize,
    },
    /// A member started from its own starts.
    Started {
        /// Member index.
        index: usize,
    },
    /// A member's solver is at this iteration (reported every few seconds).
    Iteration {
        /// Member index.
        index: usize,
        /// Iteration.
        iteration: usize,
        /// Objective.
        objective: f64,
        /// Primal infeasibility.
        infeasibility: f64,
    },
    /// A member was solved again from a neighbour's solution (`polish_sweep`).
    Polished {
        /// Member index.
        index: usize,
        /// The neighbour it started from.
        from: usize,
        /// Its objective before.
        before: f64,
        /// The objective reached from the neighbour (NaN if that solve did not converge).
        after: f64,
        /// Whether the new solution replaced the old one.
        kept: bool,
    },
    /// A member finished (converged or not).
    Finished {
        /// Member index.
        index: usize,
        /// Its status.
        status: SolveStatus,
        /// Iterations.
        iterations: usize,
        /// Wall time of the member (s).
        seconds: f64,
        /// Members finished so far (including skipped ones).
        done: usize,
        /// Members in all.
        total: usize,
        /// Estimate of the time left (s), from the mean member time and the jobs.
        seconds_left: f64,
    },
}

/// The outcome of one member.
#[derive(Debug, Clone)]
pub struct MemberResult {
    /// Its parameter values.
    pub member: Member,
    /// Its folder.
    pub dir: PathBuf,
    /// Its summary (read back from `summary.json`).
    pub summary: Summary,
}

/// Distance between two members, each parameter scaled by the spread of its values.
fn distance(members: &[Member], a: usize, b: usize) -> f64 {
    let mut d = 0.0;
    for (k, (_, va)) in members[a].iter().enumerate() {
        let vb = members[b][k].1;
        let (lo, hi) = members
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), m| {
                (l.min(m[k].1), h.max(m[k].1))
            });
        let span = if hi > lo { hi - lo } else { 1.0 };
        d += ((va - vb) / span).powi(2);
    }
    d.sqrt()
}

/// A progress callback that reports member `index`'s iterations every five seconds.
fn member_progress<'a>(
    index: usize,
    report: &'a (dyn Fn(&SweepEvent) + Sync),
) -> impl FnMut(&upright_ocp::Iteration) -> bool + 'a {
    let mut last = Instant::now();
    move |it: &upright_ocp::Iteration| {
        if last.elapsed().as_secs_f64() >= 5.0 {
            last = Instant::now();
            report(&SweepEvent::Iteration {
                index,
                iteration: it.iteration,
                objective: it.objective,
                infeasibility: it.primal_infeasibility,
            });
        }
        true
    }
}

/// The results of `members` from their folders in `out` (each must have a
/// `summary.json`).
pub fn read_results(members: &[Member], out: &Path) -> Result<Vec<MemberResult>, String> {
    members
        .iter()
        .map(|m| {
            let dir = out.join(member_dir(m));
            let summary = Summary::read(&dir.join("summary.json")).map_err(|e| e.to_string())?;
            Ok(MemberResult {
                member: m.clone(),
                dir,
                summary,
            })
        })
        .collect()
}

/// Solves `p` from its own starts: the study's search when it has one, else its first
/// guess.
fn solve_own(
    p: &crate::prepare::Prepared,
    progress: &mut (dyn FnMut(&upright_ocp::Iteration) -> bool + Send),
) -> Result<upright_ocp::Solution, String> {
    if p.study.search.is_search() {
        let progress = Mutex::new(progress);
        let each = |_: usize, _: &str, it: &upright_ocp::Iteration| {
            if let Ok(mut f) = progress.lock() {
                f(it);
            }
        };
        crate::search::search(p, 1, &|_, _, _| {}, &each).map(|(s, _)| s)
    } else {
        crate::search::on_one_thread(|| p.solve(None, Some(progress)))?
    }
}

/// Where member `m`'s files are written before they are moved into place.
fn staging_dir(out: &Path, m: &Member) -> PathBuf {
    out.join(format!("{STAGING_PREFIX}{}", member_dir(m)))
}

/// Name prefix of a member's staging folder.
pub const STAGING_PREFIX: &str = ".partial-";

/// Moves the complete member folder `staged` to `dir`. What is there (a killed run's
/// folder without `summary.json`, or the member's files before a polishing round
/// improved them) is first renamed aside to a staging name and removed only after the
/// new folder is in place, so a kill at any moment leaves `dir` complete (old or new) or
/// absent (the member is solved again), never partly deleted; a restart removes what
/// was set aside.
fn commit_member(staged: &Path, dir: &Path) -> Result<(), String> {
    let name = dir
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let aside = dir.with_file_name(format!("{STAGING_PREFIX}old-{name}"));
    if dir.exists() {
        if aside.exists() {
            std::fs::remove_dir_all(&aside)
                .map_err(|e| format!("{}: cannot remove: {e}", aside.display()))?;
        }
        std::fs::rename(dir, &aside)
            .map_err(|e| format!("{}: cannot move aside: {e}", dir.display()))?;
    }
    std::fs::rename(staged, dir).map_err(|e| {
        format!(
            "{}: cannot move into place as {}: {e}",
            staged.display(),
            dir.display()
        )
    })?;
    if aside.exists() {
        std::fs::remove_dir_all(&aside)
            .map_err(|e| format!("{}: cannot remove: {e}", aside.display()))?;
    }
    Ok(())
}

/// Removes the staging folders a killed run left in `out`.
fn remove_stale_staging(out: &Path) -> Result<(), String> {
    let entries =
        std::fs::read_dir(out).map_err(|e| format!("{}: cannot read: {e}", out.display()))?;
    for e in entries.flatten() {
        if e.file_name().to_string_lossy().starts_with(STAGING_PREFIX) {
            let p = e.path();
            std::fs::remove_dir_all(&p)
                .map_err(|e| format!("{}: cannot remove: {e}", p.display()))?;
        }
    }
    Ok(())
}

/// Runs every member of `members` on `study` into `out/<member_dir>/`, `jobs` at a time,
/// each from its own starts. Returns the results in member order.
pub fn run_sweep(
    study: &Study,
    members: &[Member],
    out: &Path,
    jobs: usize,
    report: &(dyn Fn(&SweepEvent) + Sync),
) -> Result<Vec<MemberResult>, String> {
    std::fs::create_dir_all(out).map_err(|e| format!("{}: cannot create: {e}", out.display()))?;
    // Check every member builds before spending time on any.
    for m in members {
        prepare_check(study, m)?;
    }
    remove_stale_staging(out)?;
    let n = members.len();
    let mut todo = Vec::new();
    let mut done = 0;
    for (i, m) in members.iter().enumerate() {
        if out.join(member_dir(m)).join("summary.json").exists() {
            done += 1;
            report(&SweepEvent::Skipped { index: i });
        } else {
            todo.push(i);
        }
    }
    if !todo.is_empty() {
        // Members are (re)solved: polishing starts again from round 0.
        let _ = std::fs::remove_file(out.join("polish.json"));
    }
    let next = AtomicUsize::new(0);
    let state = Mutex::new((done, Vec::<f64>::new(), None::<String>));
    let worker = || loop {
        let k = next.fetch_add(1, Ordering::SeqCst);
        let Some(&i) = todo.get(k) else { return };
        if state.lock().map(|s| s.2.is_some()).unwrap_or(true) {
            return;
        }
        report(&SweepEvent::Started { index: i });
        let t = Instant::now();
        let mut progress = member_progress(i, report);
        let result = prepare(study, &members[i]).and_then(|p| {
            let sol = solve_own(&p, &mut progress)?;
            let staged = staging_dir(out, &members[i]);
            write_results(&staged, &p, &sol)?;
            commit_member(&staged, &out.join(member_dir(&members[i])))?;
            Ok(sol)
        });
        let seconds = t.elapsed().as_secs_f64();
        let mut s = state.lock().unwrap_or_else(|e| e.into_inner());
        match result {
            Ok(sol) => {
                s.0 += 1;
                s.1.push(seconds);
                let mean = s.1.iter().sum::<f64>() / s.1.len() as f64;
                let left = (n - s.0) as f64 * mean / jobs.max(1) as f64;
                report(&SweepEvent::Finished {
                    index: i,
                    status: sol.status,
                    iterations: sol.iterations,
                    seconds,
                    done: s.0,
                    total: n,
                    seconds_left: left,
                });
            }
            Err(e) => s.2 = Some(format!("member {} ({}): {e}", i, member_dir(&members[i]))),
        }
    };
    std::thread::scope(|scope| {
        for _ in 0..jobs.max(1).min(todo.len().max(1)) {
            scope.spawn(worker);
        }
    });
    let state = state.into_inner().unwrap_or_else(|e| e.into_inner());
    if let Some(e) = state.2 {
        return Err(e);
    }
    read_results(members, out)
}

/// Solves member `i` alone into `out/<member_dir>/` from its own starts, as
/// [`run_sweep`] does for each member, unless its folder is complete; returns its result.
/// It touches only member `i`'s folders (its staging folder included), so tasks of one
/// sweep may run it for different members at once (a cluster's job array).
pub fn run_member(
    study: &Study,
    members: &[Member],
    out: &Path,
    i: usize,
    report: &(dyn Fn(&SweepEvent) + Sync),
) -> Result<MemberResult, String> {
    let m = members.get(i).ok_or_else(|| {
        format!(
            "member {i}: the sweep has {} members (0 to {})",
            members.len(),
            members.len().saturating_sub(1)
        )
    })?;
    std::fs::create_dir_all(out).map_err(|e| format!("{}: cannot create: {e}", out.display()))?;
    prepare_check(study, m)?;
    let dir = out.join(member_dir(m));
    if dir.join("summary.json").exists() {
        report(&SweepEvent::Skipped { index: i });
    } else {
        let staged = staging_dir(out, m);
        if staged.exists() {
            std::fs::remove_dir_all(&staged)
                .map_err(|e| format!("{}: cannot remove: {e}", staged.display()))?;
        }
        // A member solved anew invalidates earlier polishing.
        let _ = std::fs::remove_file(out.join("polish.json"));
        report(&SweepEvent::Started { index: i });
        let t = Instant::now();
        let mut progress = member_progress(i, report);
        let p = prepare(study, m)?;
        let sol = solve_own(&p, &mut progress)?;
        write_results(&staged, &p, &sol)?;
        commit_member(&staged, &dir)?;
        report(&SweepEvent::Finished {
            index: i,
            status: sol.status,
            iterations: sol.iterations,
            seconds: t.elapsed().as_secs_f64(),
            done: 1,
            total: 1,
            seconds_left: 0.0,
        });
    }
    Ok(MemberResult {
        member: m.clone(),
        dir: dir.clone(),
        summary: Summary::read(&dir.join("summary.json")).map_err(|e| e.to_string())?,
    })
}

/// The members of `members` whose folders in `out` are complete, and the indices of
/// those that are not.
pub fn read_existing(
    members: &[Member],
    out: &Path,
) -> Result<(Vec<MemberResult>, Vec<usize>), String> {
    let mut done = Vec::new();
    let mut missing = Vec::new();
    for (i, m) in members.iter().enumerate() {
        let dir = out.join(member_dir(m));
        let path = dir.join("summary.json");
        if path.exists() {
            let summary = Summary::read(&path).map_err(|e| e.to_string())?;
            done.push(MemberResult {
                member: m.clone(),
                dir,
                summary,
            });
        } else {
            missing.push(i);
        }
    }
    Ok((done, missing))
}

/// Applies a member's parameters and checks the study, without solving anything.
fn prepare_check(study: &Study, member: &Member) -> Result<(), String> {
    let mut s = study.clone();
    for (k, v) in member {
        s.set_parameter(k, *v)
            .map_err(|e| format!("{}: {e}", study.source.display()))?;
    }
    s.check_prediction().map(|_| ())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distances_scale_each_parameter_by_its_spread() {
        let m: Vec<Member> = vec![
            vec![("a".into(), 0.0), ("b".into(), 0.0)],
            vec![("a".into(), 1000.0), ("b".into(), 0.0)],
            vec![("a".into(), 0.0), ("b".into(), 0.01)],
        ];
        assert!((distance(&m, 0, 1) - 1.0).abs() < 1e-12);
        assert!((distance(&m, 0, 2) - 1.0).abs() < 1e-12);
        assert_eq!(member_dir(&m[2]), "a=0_b=0.01");
        assert_eq!(
            member_dir(&vec![("bounds.x.max".into(), 15f64.to_radians())]),
            "bounds.x.max=0.261799"
        );
    }
}

//! Running every member of a sweep: each in its own folder, warm-started from the nearest
//! member already solved, several at once, resumable.
//!
//! Members are picked so that warm starts are short: while nothing is solved, the next
//! member is the one farthest from every member started (the first member first); after
//! that, the unstarted member nearest to a solved one, warm-started from its trajectory
//! (primal only: starting ripopt from the neighbour's multipliers as well took over
//! two minutes on a member that converges in 50 iterations from the trajectory alone;
//! members solved by an earlier run are read from their `solution.sto`). A member whose folder already has `summary.json` is finished and is
//! not run again, so a sweep killed half-way loses nothing when restarted.

use crate::output::Summary;
use crate::prepare::prepare;
use crate::results::write_results;
use crate::study::Study;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};
use std::time::Instant;
use upright_ocp::{SolveStatus, Trajectory};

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

/// What a sweep reports as it goes.
#[derive(Debug, Clone)]
pub enum SweepEvent {
    /// A member was found finished by an earlier run.
    Skipped {
        /// Member index.
        index: usize,
    },
    /// A member started; `warm_from` names the member it starts from.
    Started {
        /// Member index.
        index: usize,
        /// The solved member it is warm-started from.
        warm_from: Option<usize>,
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

struct State {
    started: Vec<bool>,
    /// Per member: its trajectory once solved (the warm start of its neighbours).
    solved: Vec<Option<Arc<Trajectory>>>,
    done: usize,
    member_seconds: Vec<f64>,
    error: Option<String>,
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

/// The next member to start and the solved member to warm-start it from.
fn pick(state: &State, members: &[Member]) -> Option<(usize, Option<usize>)> {
    let unstarted: Vec<usize> = (0..members.len()).filter(|&i| !state.started[i]).collect();
    if unstarted.is_empty() {
        return None;
    }
    let solved: Vec<usize> = (0..members.len())
        .filter(|&i| state.solved[i].is_some())
        .collect();
    if !solved.is_empty() {
        let mut best = (f64::INFINITY, unstarted[0], solved[0]);
        for &u in &unstarted {
            for &s in &solved {
                let d = distance(members, u, s);
                if d < best.0 {
                    best = (d, u, s);
                }
            }
        }
        return Some((best.1, Some(best.2)));
    }
    let started: Vec<usize> = (0..members.len()).filter(|&i| state.started[i]).collect();
    if started.is_empty() {
        return Some((unstarted[0], None));
    }
    let far = unstarted
        .iter()
        .copied()
        .max_by(|&a, &b| {
            let da = started
                .iter()
                .map(|&s| distance(members, a, s))
                .fold(f64::INFINITY, f64::min);
            let db = started
                .iter()
                .map(|&s| distance(members, b, s))
                .fold(f64::INFINITY, f64::min);
            da.total_cmp(&db)
        })
        .unwrap_or(unstarted[0]);
    Some((far, None))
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

/// Runs every member of `members` on `study` into `out/<member_dir>/`, `jobs` at a time.
/// Returns the results in member order.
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
    let n = members.len();
    let mut state = State {
        started: vec![false; n],
        solved: (0..n).map(|_| None).collect(),
        done: 0,
        member_seconds: Vec::new(),
        error: None,
    };
    for (i, m) in members.iter().enumerate() {
        let dir = out.join(member_dir(m));
        if dir.join("summary.json").exists() {
            state.started[i] = true;
            state.done += 1;
            if let Ok(p) = prepare(study, m) {
                if let Ok(t) = p.read_trajectory(&dir.join("solution.sto")) {
                    state.solved[i] = Some(Arc::new(t));
                }
            }
            report(&SweepEvent::Skipped { index: i });
        }
    }
    let state = Mutex::new(state);
    let worker = || loop {
        let next = {
            let mut s = state.lock().unwrap_or_else(|e| e.into_inner());
            if s.error.is_some() {
                return;
            }
            match pick(&s, members) {
                None => return,
                Some((i, from)) => {
                    s.started[i] = true;
                    let warm = from.and_then(|f| s.solved[f].clone().map(|w| (f, w)));
                    Some((i, warm))
                }
            }
        };
        let Some((i, warm)) = next else { return };
        report(&SweepEvent::Started {
            index: i,
            warm_from: warm.as_ref().map(|(f, _)| *f),
        });
        let t = Instant::now();
        let mut progress = member_progress(i, report);
        let result = prepare(study, &members[i]).and_then(|p| {
            let sol = p.solve(warm.as_ref().map(|(_, w)| w.as_ref()), Some(&mut progress))?;
            write_results(&out.join(member_dir(&members[i])), &p, &sol)?;
            Ok(sol)
        });
        let seconds = t.elapsed().as_secs_f64();
        let mut s = state.lock().unwrap_or_else(|e| e.into_inner());
        match result {
            Ok(sol) => {
                s.done += 1;
                s.member_seconds.push(seconds);
                let mean = s.member_seconds.iter().sum::<f64>() / s.member_seconds.len() as f64;
                let left = (n - s.done) as f64 * mean / jobs.max(1) as f64;
                report(&SweepEvent::Finished {
                    index: i,
                    status: sol.status,
                    iterations: sol.iterations,
                    seconds,
                    done: s.done,
                    total: n,
                    seconds_left: left,
                });
                if sol.converged() {
                    s.solved[i] = Some(Arc::new(sol.reached().clone()));
                }
            }
            Err(e) => s.error = Some(format!("member {} ({}): {e}", i, member_dir(&members[i]))),
        }
    };
    std::thread::scope(|scope| {
        for _ in 0..jobs.max(1).min(n.max(1)) {
            scope.spawn(worker);
        }
    });
    let state = state.into_inner().unwrap_or_else(|e| e.into_inner());
    if let Some(e) = state.error {
        return Err(e);
    }
    read_results(members, out)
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

/// A second pass over a finished sweep, for problems with several local optima: each
/// converged member is solved again from the solutions of its two nearest members, and a
/// solution that converges to a lower objective replaces the member's files. Returns how
/// many members improved. Members run one after the other (each solve uses the cores).
pub fn polish_sweep(
    study: &Study,
    members: &[Member],
    out: &Path,
    report: &(dyn Fn(&SweepEvent) + Sync),
) -> Result<usize, String> {
    let dirs: Vec<PathBuf> = members.iter().map(|m| out.join(member_dir(m))).collect();
    let mut improved = 0;
    for i in 0..members.len() {
        let p = prepare(study, &members[i])?;
        let mut best = Summary::read(&dirs[i].join("summary.json")).map_err(|e| e.to_string())?;
        if !best.converged {
            continue;
        }
        let mut near: Vec<usize> = (0..members.len()).filter(|&j| j != i).collect();
        near.sort_by(|&a, &b| distance(members, i, a).total_cmp(&distance(members, i, b)));
        for &j in near.iter().take(2) {
            let Ok(t) = p.read_trajectory(&dirs[j].join("solution.sto")) else {
                continue;
            };
            let mut progress = member_progress(i, report);
            let sol = p.solve(Some(&t), Some(&mut progress))?;
            let after = if sol.converged() {
                sol.objective
            } else {
                f64::NAN
            };
            let kept = after < best.objective - 1e-9 * best.objective.abs();
            report(&SweepEvent::Polished {
                index: i,
                from: j,
                before: best.objective,
                after,
                kept,
            });
            if kept {
                best = write_results(&dirs[i], &p, &sol)?;
                improved += 1;
            }
        }
    }
    Ok(improved)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn members(values: &[f64]) -> Vec<Member> {
        values
            .iter()
            .map(|&v| vec![("prosthesis.stiffness".to_string(), v)])
            .collect()
    }

    fn state(n: usize) -> State {
        State {
            started: vec![false; n],
            solved: (0..n).map(|_| None).collect(),
            done: 0,
            member_seconds: vec![],
            error: None,
        }
    }

    #[test]
    fn picks_spread_first_then_nearest_to_solved() {
        let m = members(&[400.0, 600.0, 800.0, 1000.0]);
        let mut s = state(4);
        assert_eq!(
            pick(&s, &m),
            Some((0, None)),
            "the first member first, cold"
        );
        s.started[0] = true;
        assert_eq!(
            pick(&s, &m),
            Some((3, None)),
            "nothing solved: the farthest, cold"
        );
        s.started[3] = true;
        s.solved[3] = Some(Arc::new(Trajectory::default()));
        assert_eq!(
            pick(&s, &m),
            Some((2, Some(3))),
            "nearest to the solved 1000"
        );
        s.started[2] = true;
        s.solved[0] = Some(Arc::new(Trajectory::default()));
        assert_eq!(
            pick(&s, &m),
            Some((1, Some(0))),
            "600 is nearer the solved 400 than the solved 1000"
        );
        s.started[1] = true;
        assert_eq!(pick(&s, &m), None);
    }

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

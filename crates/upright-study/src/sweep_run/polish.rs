//! Polishing rounds over a finished sweep: every member solved again from its two nearest
//! members' solutions of the previous round, the lowest converged objective kept (see the
//! parent module's text for why the result does not depend on scheduling).

use super::{commit_member, distance, member_dir, member_progress, Member, SweepEvent};
use crate::output::Summary;
use crate::prepare::prepare;
use crate::results::write_results;
use crate::study::Study;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

/// The polishing rounds done so far (`polish.json` in the sweep's folder).
#[derive(Debug, Clone, Default, serde::Serialize, serde::Deserialize)]
struct PolishState {
    /// Rounds committed.
    rounds: usize,
    /// Whether the last round improved nothing (no further round can).
    settled: bool,
    /// Per member, whether its solution changed in the last round (empty before the
    /// first round: every solution is new). A later round tries only neighbours that
    /// changed, since the others were tried already.
    #[serde(default)]
    changed: Vec<bool>,
}

fn read_state(path: &Path) -> PolishState {
    std::fs::read_to_string(path)
        .ok()
        .and_then(|t| serde_json::from_str(&t).ok())
        .unwrap_or_default()
}

/// Polishing rounds over a finished sweep, at most `max_rounds` (see the module docs),
/// `jobs` members at a time; returns how many member solutions improved in this call.
pub fn polish_sweep(
    study: &Study,
    members: &[Member],
    out: &Path,
    jobs: usize,
    max_rounds: usize,
    report: &(dyn Fn(&SweepEvent) + Sync),
) -> Result<usize, String> {
    let dirs: Vec<PathBuf> = members.iter().map(|m| out.join(member_dir(m))).collect();
    let state_path = out.join("polish.json");
    let mut state = read_state(&state_path);
    let staging = out.join(".polish");
    let mut improved = 0;
    while state.rounds < max_rounds && !state.settled {
        // The previous round's objectives (NaN: not converged).
        let before: Vec<f64> = dirs
            .iter()
            .map(|d| {
                Summary::read(&d.join("summary.json"))
                    .map(|s| if s.converged { s.objective } else { f64::NAN })
                    .map_err(|e| e.to_string())
            })
            .collect::<Result<_, _>>()?;
        let _ = std::fs::remove_dir_all(&staging);
        let next = AtomicUsize::new(0);
        let kept: Mutex<Vec<Option<usize>>> = Mutex::new(vec![None; members.len()]);
        let error: Mutex<Option<String>> = Mutex::new(None);
        let worker = || loop {
            let i = next.fetch_add(1, Ordering::SeqCst);
            if i >= members.len() {
                return;
            }
            let r = crate::search::on_one_thread(|| {
                polish_member(
                    study,
                    members,
                    &dirs,
                    &before,
                    &state.changed,
                    &staging,
                    i,
                    report,
                )
            })
            .and_then(|r| r);
            match r {
                Ok(k) => {
                    if let Ok(mut v) = kept.lock() {
                        v[i] = k;
                    }
                }
                Err(e) => {
                    if let Ok(mut v) = error.lock() {
                        v.get_or_insert(e);
                    }
                    return;
                }
            }
        };
        std::thread::scope(|scope| {
            for _ in 0..jobs.max(1).min(members.len().max(1)) {
                scope.spawn(worker);
            }
        });
        if let Some(e) = error.into_inner().unwrap_or_else(|e| e.into_inner()) {
            return Err(e);
        }
        let kept = kept.into_inner().unwrap_or_else(|e| e.into_inner());
        // Commit the round: every improved member's files replace its own.
        let mut round_improved = 0;
        for (i, k) in kept.iter().enumerate() {
            if k.is_some() {
                // Whole folders: a kill leaves each member as it was, as it is now, or
                // absent (solved again), never mixed.
                commit_member(&staging.join(member_dir(&members[i])), &dirs[i])?;
                round_improved += 1;
            }
        }
        let _ = std::fs::remove_dir_all(&staging);
        improved += round_improved;
        state.rounds += 1;
        state.settled = round_improved == 0;
        state.changed = kept.iter().map(Option::is_some).collect();
        let text = serde_json::to_string_pretty(&state).map_err(|e| e.to_string())?;
        std::fs::write(&state_path, text).map_err(|e| format!("{}: {e}", state_path.display()))?;
    }
    Ok(improved)
}

/// Member `i` solved from its two nearest members' solutions of the previous round
/// (objectives `before`; only those that `changed` in it, all when it is empty); the
/// lowest converged objective below its own is written into `staging` and the member it
/// came from returned.
#[allow(clippy::too_many_arguments)]
fn polish_member(
    study: &Study,
    members: &[Member],
    dirs: &[PathBuf],
    before: &[f64],
    changed: &[bool],
    staging: &Path,
    i: usize,
    report: &(dyn Fn(&SweepEvent) + Sync),
) -> Result<Option<usize>, String> {
    let p = prepare(study, &members[i])?;
    let mut near: Vec<usize> = (0..members.len()).filter(|&j| j != i).collect();
    near.sort_by(|&a, &b| {
        distance(members, i, a)
            .total_cmp(&distance(members, i, b))
            .then(a.cmp(&b))
    });
    let mut best: Option<(f64, usize, upright_ocp::Solution)> = None;
    for &j in near.iter().take(2) {
        if before[j].is_nan() || changed.get(j) == Some(&false) {
            continue;
        }
        let t = p.read_trajectory(&dirs[j].join("solution.sto"))?;
        let mut reporting = member_progress(i, report);
        // Held to the search's iteration budget, like the member's own starts.
        let budget = crate::search::Budget::new(study.search.iteration_budget);
        let mut progress = |it: &upright_ocp::Iteration| reporting(it) && budget.spend();
        let sol = p.solve(Some(&t), Some(&mut progress))?;
        let after = if sol.converged() {
            sol.objective
        } else {
            f64::NAN
        };
        let reference = best.as_ref().map_or(before[i], |b| b.0);
        let better =
            after.is_finite() && (reference.is_nan() || after < reference - 1e-9 * reference.abs());
        report(&SweepEvent::Polished {
            index: i,
            from: j,
            before: before[i],
            after,
            kept: better,
        });
        if better {
            best = Some((after, j, sol));
        }
    }
    match best {
        None => Ok(None),
        Some((_, j, sol)) => {
            let dir = staging.join(member_dir(&members[i]));
            let mut summary = write_results(&dir, &p, &sol)?;
            summary.origin = Some(format!("polished from {}", member_dir(&members[j])));
            summary
                .write(&dir.join("summary.json"))
                .map_err(|e| e.to_string())?;
            Ok(Some(j))
        }
    }
}

//! The search for the best optimum of one prediction: solve from every start of the
//! study's `[search]` section (in parallel), keep the lowest converged objective, and say
//! which starts ended in the same optimum.
//!
//! The result does not depend on how many threads run it: each start's guess depends on
//! the study alone (see [`crate::study::Search`]), each solve runs on one thread of its
//! own ([`on_one_thread`]), and the best is chosen by objective with ties broken by start
//! index.

use crate::output::{SearchSummary, StartRecord};
use crate::prepare::{prepare_reusing, Prepared};
use crate::study::Strategy;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::Instant;
use upright_ocp::{Iteration, Solution, Trajectory};

/// Runs `f` on a thread pool of one thread, so that nothing in it is split across
/// threads. The interior-point solver's sparse factorisation (feral) assembles its
/// fronts in parallel in the order its threads finish, which changes the last digits of
/// a solve with the machine's load and with how many solves share the cores: measured,
/// the same start solved alone and beside another ended at objectives differing in the
/// 13th digit, and a perturbed start in 131 against 118 iterations.
pub fn on_one_thread<T: Send>(f: impl FnOnce() -> T + Send) -> Result<T, String> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .map_err(|e| format!("cannot build a one-thread pool: {e}"))?;
    Ok(pool.install(f))
}

/// Hears of every solver iteration of every start: the start's index, the mesh
/// (`coarse` or `fine`) and the iteration.
pub type IterationReport<'a> = &'a (dyn Fn(usize, &str, &Iteration) + Sync);

/// Two converged starts are in the same optimum when their objectives agree to this
/// relative tolerance and their coordinates to [`SAME_COORDINATES`] everywhere.
pub const SAME_OBJECTIVE: f64 = 1e-6;
/// Largest coordinate difference (rad or m) at any grid point within one optimum.
pub const SAME_COORDINATES: f64 = 1e-3;

/// A small deterministic generator (SplitMix64) for the perturbations.
struct SplitMix(u64);

impl SplitMix {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [-1, 1].
    fn symmetric(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }
}

/// The first guess of start `k` of `prepared`'s search, in the problem's own variables.
pub fn start_guess(prepared: &Prepared, k: usize) -> Result<Trajectory, String> {
    let search = &prepared.study.search;
    let (times, via) = &prepared.guess_path;
    Ok(match search.strategy(k) {
        Strategy::Interpolation => prepared.guess_through(times, &prepared.interpolation_path()),
        Strategy::Template => match &prepared.template_path {
            Some(q) => prepared.guess_through(times, q),
            // prepare() builds the template path whenever a strategy names it.
            None => {
                return Err(format!(
                    "start {k}: strategy `template`, but the problem was set up without                      its path (a bug: please report it)"
                ))
            }
        },
        Strategy::Perturbation => {
            let model = prepared.model();
            let mut rng = SplitMix(search.seed ^ (k as u64).wrapping_mul(0xA076_1D64_78BD_642F));
            let rotational: Vec<bool> = model
                .dofs()
                .iter()
                .map(|&c| {
                    model.coordinates[c].motion == upright_model::coordinate::MotionType::Rotational
                })
                .collect();
            let r: Vec<f64> = rotational
                .iter()
                .map(|&rot| if rot { rng.symmetric() } else { 0.0 })
                .collect();
            let duration = times.last().copied().unwrap_or(1.0).max(f64::MIN_POSITIVE);
            let bounds = &prepared.task.coordinate_bounds;
            let q: Vec<Vec<f64>> = times
                .iter()
                .zip(via)
                .map(|(&t, q)| {
                    let bump = (std::f64::consts::PI * t / duration).sin();
                    q.iter()
                        .zip(&r)
                        .zip(bounds)
                        .map(|((&v, &ri), b)| {
                            (v + search.perturbation * ri * bump).clamp(b.lower, b.upper)
                        })
                        .collect()
                })
                .collect();
            prepared.guess_through(times, &q)
        }
        // The via postures' guess, or the trajectory file's when the study names one.
        Strategy::Via => prepared.guess.clone(),
    })
}

/// At most this many iterations on the coarse mesh: its solution is only a first guess
/// for the full mesh, so a coarse solve that has not converged by then (measured: one
/// from a trajectory file stalled at an infeasibility of 0.17 for 2900 iterations, 108 s)
/// hands over where it stopped. The nominal studies' coarse solves take 49-60.
pub const COARSE_MAX_ITERATIONS: usize = 500;

/// The problem of `prepared` on half its mesh intervals (at least 5), its solver
/// stopping after [`COARSE_MAX_ITERATIONS`].
fn coarse_problem(prepared: &Prepared) -> Result<Prepared, String> {
    let mut study = prepared.study.clone();
    let mesh = study
        .mesh
        .as_mut()
        .ok_or("search.coarse_first needs a [mesh] section")?;
    mesh.intervals = (mesh.intervals / 2).max(5);
    // KKT matrices are written for the study's own mesh only.
    study.solver.kkt_dump = None;
    let mut coarse = prepare_reusing(&study, prepared)?;
    coarse.settings.max_iterations = coarse.settings.max_iterations.min(COARSE_MAX_ITERATIONS);
    Ok(coarse)
}

/// The name start `k`'s record carries: its strategy, `file` for the first start when
/// it comes from `first_guess.file` (or `--guess`) instead of the via postures.
pub fn strategy_label(prepared: &Prepared, k: usize) -> String {
    let search = &prepared.study.search;
    match from_file(prepared, k) {
        true => "file".into(),
        false => search.strategy(k).name().into(),
    }
}

/// Whether start `k` is the study's trajectory file (`first_guess.file` or `--guess`).
fn from_file(prepared: &Prepared, k: usize) -> bool {
    prepared.study.search.strategy(k) == Strategy::Via && prepared.study.first_guess.file.is_some()
}

/// Counts a start's solver iterations against the search's `iteration_budget`: every
/// report of the solver (both meshes, the restoration phase's inner iterations included)
/// spends one. The count depends on the start's own solve alone, never on the clock or on
/// the other starts, so a start given up is given up on every machine.
pub struct Budget {
    limit: Option<usize>,
    spent: AtomicUsize,
}

impl Budget {
    /// A budget of `limit` iterations (`None`: unlimited).
    pub fn new(limit: Option<usize>) -> Self {
        Self {
            limit,
            spent: AtomicUsize::new(0),
        }
    }

    /// Spends one iteration; false once more than the budget has been asked for (the
    /// solver's callback then asks it to stop).
    pub fn spend(&self) -> bool {
        let n = self.spent.fetch_add(1, Ordering::SeqCst) + 1;
        self.limit.is_none_or(|l| n <= l)
    }

    /// Whether the solve asked for more iterations than the budget holds.
    pub fn exhausted(&self) -> bool {
        self.limit
            .is_some_and(|l| self.spent.load(Ordering::SeqCst) > l)
    }
}

/// How one start ended: its solution (on the study's mesh), the coarse solve's
/// iterations, and whether its iteration budget ran out.
pub struct StartOutcome {
    /// The start's solution on the study's mesh.
    pub solution: Solution,
    /// Iterations on the coarse mesh first, if any.
    pub coarse_iterations: Option<usize>,
    /// Whether the start was given up at its iteration budget.
    pub budget_spent: bool,
}

/// Start `k` on problems of its own, built afresh from `prepared`'s study: a solve
/// leaves state in its transcription (caches, adaptive choices) that would make a start's
/// last digits depend on which starts ran before it, or beside it, on the same problem.
fn fresh_start(
    prepared: &Prepared,
    k: usize,
    iteration: IterationReport<'_>,
) -> Result<StartOutcome, String> {
    let own = prepare_reusing(&prepared.study, prepared)?;
    // A trajectory file is already a guess of the motion: solved on the coarse mesh first
    // it would lose what the coarse mesh cannot hold (from its own 12-interval optimum the
    // nominal study ended 0.8 % higher that way), so it starts on the full mesh.
    let coarse = match prepared.study.search.coarse_first && !from_file(prepared, k) {
        true => Some(coarse_problem(&own)?),
        false => None,
    };
    solve_start(&own, coarse.as_ref(), k, iteration)
}

/// Start `k`: on the coarse problem first when there is one, then on `prepared`'s mesh
/// from that solution, within the search's iteration budget (a budget spent on the coarse
/// mesh leaves the fine solve one report: it ends where the coarse solution puts it).
fn solve_start(
    prepared: &Prepared,
    coarse: Option<&Prepared>,
    k: usize,
    iteration: IterationReport<'_>,
) -> Result<StartOutcome, String> {
    let budget = Budget::new(prepared.study.search.iteration_budget);
    let mut fine = |it: &Iteration| {
        iteration(k, "fine", it);
        budget.spend()
    };
    let (solution, coarse_iterations) = match coarse {
        None => (
            prepared.solve_guess(&start_guess(prepared, k)?, Some(&mut fine))?,
            None,
        ),
        Some(c) => {
            let mut on_coarse = |it: &Iteration| {
                iteration(k, "coarse", it);
                budget.spend()
            };
            let first = c.solve_guess(&start_guess(c, k)?, Some(&mut on_coarse))?;
            let s = prepared.solve(Some(first.reached()), Some(&mut fine))?;
            (s, Some(first.iterations))
        }
    };
    Ok(StartOutcome {
        solution,
        coarse_iterations,
        budget_spent: budget.exhausted(),
    })
}

/// Whether converged solutions `a` and `b` are the same optimum.
fn same_optimum(a: &Solution, b: &Solution, ndof: usize) -> bool {
    let scale = a.objective.abs().max(b.objective.abs()).max(1.0);
    if (a.objective - b.objective).abs() > SAME_OBJECTIVE * scale {
        return false;
    }
    let (ta, tb) = (a.reached(), b.reached());
    ta.states.len() == tb.states.len()
        && ta.states.iter().zip(&tb.states).all(|(x, y)| {
            x[..ndof]
                .iter()
                .zip(&y[..ndof])
                .all(|(p, q)| (p - q).abs() <= SAME_COORDINATES)
        })
}

/// A prediction's solve: the study's multi-start search when it has one (`jobs` starts at
/// once, `done` after each start, `iteration` as each goes), else one solve from its first
/// guess reporting to `progress`. What `upright predict` and the Python package run.
pub fn solve_prediction(
    prepared: &Prepared,
    jobs: usize,
    done: &(dyn Fn(&StartRecord, usize, f64) + Sync),
    iteration: IterationReport<'_>,
    progress: upright_ocp::Progress<'_>,
) -> Result<(Solution, Option<SearchSummary>), String> {
    if prepared.study.search.is_search() {
        let (s, summary) = search(prepared, jobs, done, iteration)?;
        Ok((s, Some(summary)))
    } else {
        Ok((prepared.solve(None, Some(progress))?, None))
    }
}

/// Solves every start of `prepared`'s search on at most `jobs` threads; `done` hears of
/// each finished start (its record, how many are done, seconds since the search
/// began), `iteration` of every solver iteration. Returns the kept solution (the lowest converged objective, ties to the lower
/// index; the lowest objective of all if none converged) and the search's summary.
pub fn search(
    prepared: &Prepared,
    jobs: usize,
    done: &(dyn Fn(&StartRecord, usize, f64) + Sync),
    iteration: IterationReport<'_>,
) -> Result<(Solution, SearchSummary), String> {
    let n = prepared.study.search.starts;
    let begin = Instant::now();

    let next = AtomicUsize::new(0);
    let finished = AtomicUsize::new(0);
    type Outcome = Result<(StartOutcome, f64), String>;
    let results: Mutex<Vec<Option<Outcome>>> = Mutex::new((0..n).map(|_| None).collect());
    std::thread::scope(|scope| {
        for _ in 0..jobs.clamp(1, n) {
            scope.spawn(|| loop {
                let k = next.fetch_add(1, Ordering::SeqCst);
                if k >= n {
                    break;
                }
                let t0 = Instant::now();
                let r = on_one_thread(|| fresh_start(prepared, k, iteration))
                    .and_then(|r| r)
                    .map(|o| (o, t0.elapsed().as_secs_f64()));
                let record = r.as_ref().ok().map(|(o, secs)| StartRecord {
                    index: k,
                    strategy: strategy_label(prepared, k),
                    status: o.solution.status,
                    iterations: o.solution.iterations,
                    coarse_iterations: o.coarse_iterations,
                    budget_spent: o.budget_spent,
                    objective: o.solution.objective,
                    seconds: *secs,
                    optimum: None,
                });
                if let Ok(mut all) = results.lock() {
                    all[k] = Some(r);
                }
                let count = finished.fetch_add(1, Ordering::SeqCst) + 1;
                if let Some(rec) = record {
                    done(&rec, count, begin.elapsed().as_secs_f64());
                }
            });
        }
    });
    let all = results
        .into_inner()
        .map_err(|_| "a search thread panicked".to_string())?;
    let mut solved: Vec<(usize, Solution, f64)> = Vec::new();
    let mut coarse_its: Vec<Option<usize>> = vec![None; n];
    let mut spent = vec![false; n];
    let mut errors = Vec::new();
    for (k, r) in all.into_iter().enumerate() {
        match r {
            Some(Ok((o, secs))) => {
                coarse_its[k] = o.coarse_iterations;
                spent[k] = o.budget_spent;
                solved.push((k, o.solution, secs));
            }
            Some(Err(e)) => errors.push(format!("start {k}: {e}")),
            None => errors.push(format!("start {k}: not run")),
        }
    }
    if solved.is_empty() {
        return Err(format!("every start failed: {}", errors.join("; ")));
    }
    let ndof = prepared.model().ndof();
    let mut records: Vec<StartRecord> = Vec::new();
    for (i, (k, s, secs)) in solved.iter().enumerate() {
        let optimum = s.converged().then(|| {
            solved[..i]
                .iter()
                .find(|(_, o, _)| o.converged() && same_optimum(o, s, ndof))
                .map_or(*k, |(j, _, _)| *j)
        });
        records.push(StartRecord {
            index: *k,
            strategy: strategy_label(prepared, *k),
            status: s.status,
            iterations: s.iterations,
            coarse_iterations: coarse_its[*k],
            budget_spent: spent[*k],
            objective: s.objective,
            seconds: *secs,
            optimum,
        });
    }
    let any_converged = solved.iter().any(|(_, s, _)| s.converged());
    let best = solved
        .iter()
        .filter(|(_, s, _)| s.converged() || !any_converged)
        .min_by(|a, b| a.1.objective.total_cmp(&b.1.objective).then(a.0.cmp(&b.0)))
        .map(|(k, _, _)| *k)
        .unwrap_or(solved[0].0);
    // Within the best start's optimum, the earliest start is kept (the same optimum to
    // the tolerances, reached first in start order).
    let best = records
        .iter()
        .find(|r| r.index == best)
        .and_then(|r| r.optimum)
        .unwrap_or(best);
    let mut optima: Vec<usize> = records.iter().filter_map(|r| r.optimum).collect();
    optima.sort_unstable();
    optima.dedup();
    let solution = solved
        .into_iter()
        .find(|(k, _, _)| *k == best)
        .map(|(_, s, _)| s)
        .ok_or("the best start vanished")?;
    Ok((
        solution,
        SearchSummary {
            starts: records,
            best,
            optima: optima.len(),
        },
    ))
}

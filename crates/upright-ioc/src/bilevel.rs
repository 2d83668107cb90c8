//! The bilevel loop: the upper level proposes weights, the lower level (supplied by the
//! caller) predicts and scores them; evaluations run in parallel batches, warm-start from the
//! nearest weights already evaluated, are appended to a CSV history as they finish, and a
//! killed run restarts from that history. A stop request ([`upright_ocp::stop`]) ends the
//! run after the batch in flight, whose cut-short solves the history leaves out.

pub use crate::lower::{LowerLevel, LowerOutcome, LowerStatus};
use crate::optimizer::OptimizerSettings;
use crate::simplex::{from_simplex, to_simplex};
use std::io::Write;
use std::path::Path;
use std::time::Instant;
use upright_ocp::SolveStatus;

/// One evaluation of the upper level, as written to the history.
#[derive(Debug, Clone, PartialEq)]
pub struct Evaluation {
    /// Weights.
    pub weights: Vec<f64>,
    /// Loss (the penalty when the lower level failed).
    pub loss: f64,
    /// Lower-level status.
    pub status: LowerStatus,
    /// Lower-level iterations.
    pub iterations: usize,
    /// Wall time of the lower-level solve (s).
    pub seconds: f64,
}

/// What the Gaussian process models: a monotone transform of the loss (same minimiser).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Surrogate {
    /// The loss itself.
    Identity,
    /// The squared loss (default): a root-mean-square loss has a cone at a zero-loss
    /// minimum, which a Gaussian process fits badly; its square is a smooth bowl.
    #[default]
    Square,
    /// The logarithm of the loss.
    Log,
}

impl Surrogate {
    /// The modelled value of `loss`.
    pub fn apply(&self, loss: f64) -> f64 {
        match self {
            Surrogate::Identity => loss,
            Surrogate::Square => loss * loss,
            Surrogate::Log => (loss + 1e-12).ln(),
        }
    }
}

/// Settings of a bilevel run.
#[derive(Debug, Clone)]
pub struct BilevelSettings {
    /// The upper-level optimiser and its settings.
    pub optimizer: OptimizerSettings,
    /// Seed of the optimiser's random choices: a run is reproducible for a seed.
    pub seed: u64,
    /// Lower-level solves in all.
    pub budget: usize,
    /// Solves per batch, run in parallel.
    pub batch: usize,
    /// Loss given to a failed lower-level solve.
    pub failure_loss: f64,
    /// What the optimiser models.
    pub surrogate: Surrogate,
    /// Print one progress line per evaluation to stderr.
    pub progress: bool,
    /// Text at the start of each progress line (for example the seed), may be empty.
    pub label: String,
}

/// The result of a bilevel run.
#[derive(Debug, Clone)]
pub struct BilevelResult {
    /// Every evaluation in order.
    pub history: Vec<Evaluation>,
    /// Best weights found.
    pub best_weights: Vec<f64>,
    /// Their loss.
    pub best_loss: f64,
    /// Wall time of the run (s).
    pub seconds: f64,
}

fn read_history(path: &Path, d: usize) -> Vec<Evaluation> {
    let Ok(text) = std::fs::read_to_string(path) else {
        return Vec::new();
    };
    text.lines()
        .skip(1)
        .filter_map(|line| {
            let f: Vec<&str> = line.split(',').collect();
            if f.len() != d + 4 {
                return None;
            }
            let w: Option<Vec<f64>> = f[..d].iter().map(|s| s.parse().ok()).collect();
            Some(Evaluation {
                weights: w?,
                loss: f[d].parse().ok()?,
                status: LowerStatus::parse(f[d + 1]),
                iterations: f[d + 2].parse().ok()?,
                seconds: f[d + 3].parse().ok()?,
            })
        })
        .collect()
}

fn append(path: Option<&Path>, d: usize, e: &Evaluation) -> std::io::Result<()> {
    let Some(path) = path else { return Ok(()) };
    let new = !path.exists();
    let mut f = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(path)?;
    if new {
        let names: Vec<String> = (1..=d).map(|i| format!("w{i}")).collect();
        writeln!(f, "{},loss,status,iterations,seconds", names.join(","))?;
    }
    let w: Vec<String> = e.weights.iter().map(|v| format!("{v:.17e}")).collect();
    writeln!(
        f,
        "{},{:.17e},{},{},{:.6}",
        w.join(","),
        e.loss,
        e.status,
        e.iterations,
        e.seconds
    )
}

fn distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).powi(2))
        .sum::<f64>()
        .sqrt()
}

/// One progress line to stderr: evaluations done, last and best loss, best weights, time
/// of the last solve and wall time per evaluation so far.
fn progress_line(label: &str, evaluations: &[Evaluation], budget: usize, elapsed: f64) {
    let Some(last) = evaluations.last() else {
        return;
    };
    let Some(best) = evaluations.iter().min_by(|a, b| a.loss.total_cmp(&b.loss)) else {
        return;
    };
    let w: Vec<String> = best.weights.iter().map(|v| format!("{v:.4}")).collect();
    eprintln!(
        "{label}evaluation {:>4}/{budget}  loss {:.3e}  best {:.3e} at w = ({})  {} in {:.3} s  ({:.3} s/evaluation)",
        evaluations.len(),
        last.loss,
        best.loss,
        w.join(", "),
        last.status,
        last.seconds,
        elapsed / evaluations.len() as f64
    );
}

/// Folder of the warm starts saved beside `history` (`history.csv` -> `history.warm/`).
pub fn warm_folder(history: &Path) -> std::path::PathBuf {
    history.with_extension("warm")
}

/// File of evaluation `index`'s warm start beside `history`.
pub fn warm_file(history: &Path, index: usize) -> std::path::PathBuf {
    warm_folder(history).join(format!("{index:06}.json"))
}

/// Saves evaluation `index`'s warm start beside `history`.
pub fn save_warm<W: serde::Serialize>(history: &Path, index: usize, w: &W) -> std::io::Result<()> {
    std::fs::create_dir_all(warm_folder(history))?;
    let text = serde_json::to_string(w).map_err(std::io::Error::other)?;
    // Written aside and renamed: a reader (or a second writer) never sees half a file.
    let path = warm_file(history, index);
    let tmp = path.with_extension(format!("json.{}.partial", std::process::id()));
    std::fs::write(&tmp, text)?;
    std::fs::rename(&tmp, &path)
}

/// Evaluation `index`'s warm start saved beside `history`, if any.
pub fn load_warm<W: serde::de::DeserializeOwned>(history: &Path, index: usize) -> Option<W> {
    let text = std::fs::read_to_string(warm_file(history, index)).ok()?;
    serde_json::from_str(&text).ok()
}

/// Runs the chosen upper-level optimiser over the weight simplex with `lower` as the lower level.
/// With `history`, evaluations already in the file are reused (and not repeated) and new
/// ones appended as they finish.
pub fn run<L: LowerLevel>(
    lower: &L,
    settings: &BilevelSettings,
    history: Option<&Path>,
) -> std::io::Result<BilevelResult> {
    run_with(lower, settings, history, &crate::batch::Threads)
}

/// [`run`] with the batches' solves run by `runner` (e.g. a cluster's job array): the
/// same evaluations whoever runs them.
pub fn run_with<L: LowerLevel>(
    lower: &L,
    settings: &BilevelSettings,
    history: Option<&Path>,
    runner: &dyn crate::batch::BatchRunner<L>,
) -> std::io::Result<BilevelResult> {
    let start = Instant::now();
    let d = lower.num_weights();
    let mut bo = settings.optimizer.build(d - 1, settings.seed);
    let done = history.map(|p| read_history(p, d)).unwrap_or_default();
    let mut evaluations: Vec<Evaluation> = Vec::new();
    // Warm starts of finished solves: weights, data, history index.
    let mut warm: Vec<(Vec<f64>, L::Warm, usize)> = Vec::new();
    // Replay: the optimiser proposes the same points for the same seed and data.
    let mut replay = done.into_iter();
    while evaluations.len() < settings.budget {
        let want = settings
            .batch
            .max(1)
            .min(settings.budget - evaluations.len());
        let mut proposals = bo.ask(want);
        proposals.truncate(want);
        let q = proposals.len();
        if q == 0 {
            break;
        }
        let weights: Vec<Vec<f64>> = proposals.iter().map(|u| to_simplex(u)).collect();
        let mut results: Vec<Option<Evaluation>> = vec![None; q];
        for (i, r) in results.iter_mut().enumerate() {
            *r = replay.next();
            if let Some(e) = r {
                // A history written by another study, optimiser or seed cannot be replayed.
                if distance(&e.weights, &weights[i]) > 1e-9 {
                    return Err(std::io::Error::new(
                        std::io::ErrorKind::InvalidData,
                        format!(
                            "evaluation {} of the history has weights {:?}, but this run proposes {:?}: \
                             the history belongs to another run (other study, optimiser or seed, \
                             or an earlier version of upright's optimiser); \
                             remove it or choose another output folder",
                            evaluations.len() + i + 1,
                            e.weights,
                            weights[i]
                        ),
                    ));
                }
            }
        }
        let first = evaluations.len();
        let mut batch_warm: Vec<Option<L::Warm>> = vec![None; q];
        if lower.uses_warm_start() {
            for (i, w) in batch_warm.iter_mut().enumerate() {
                if results[i].is_some() {
                    *w = history.and_then(|h| load_warm(h, first + i));
                }
            }
        }
        let pending: Vec<usize> = (0..q).filter(|&i| results[i].is_none()).collect();
        let jobs: Vec<crate::batch::BatchJob<'_, L::Warm>> = pending
            .iter()
            .map(|&i| {
                let w = &weights[i];
                let near = warm
                    .iter()
                    .min_by(|a, b| distance(&a.0, w).total_cmp(&distance(&b.0, w)));
                crate::batch::BatchJob {
                    index: first + i,
                    weights: w,
                    warm: near.map(|p| &p.1),
                    warm_index: near.map(|p| p.2),
                }
            })
            .collect();
        let solved = runner.run(lower, &jobs)?;
        let outcomes: Vec<(usize, LowerOutcome<L::Warm>, f64)> = pending
            .iter()
            .zip(solved)
            .map(|(&i, (o, secs))| (i, o, secs))
            .collect();
        let stopping = upright_ocp::stop::stop_requested();
        let mut cut = false;
        for (i, o, secs) in outcomes {
            // A solve cut short by a stop request is no evaluation of its weights: it and
            // the rest of its batch are left out of the history (whose rows follow the
            // batch's order), so the restarted run solves them again.
            cut |= stopping && o.status == LowerStatus::Solved(SolveStatus::Stopped);
            if cut {
                continue;
            }
            let e = Evaluation {
                weights: weights[i].clone(),
                loss: o.loss.unwrap_or(settings.failure_loss),
                status: o.status,
                iterations: o.iterations,
                seconds: secs,
            };
            // The warm start is saved before its history row, so a row never lacks it.
            if let Some(wm) = o.warm.filter(|_| lower.uses_warm_start()) {
                if let Some(h) = history {
                    save_warm(h, first + i, &wm)?;
                }
                batch_warm[i] = Some(wm);
            }
            append(history, d, &e)?;
            results[i] = Some(e);
        }
        if stopping {
            return Err(std::io::Error::new(
                std::io::ErrorKind::Interrupted,
                format!(
                    "stopped on request after {} evaluations; the history keeps every finished one and a restart goes on from there",
                    evaluations.len() + results.iter().filter(|r| r.is_some()).count()
                ),
            ));
        }
        for (i, w) in batch_warm.into_iter().enumerate() {
            if let Some(w) = w {
                warm.push((weights[i].clone(), w, first + i));
            }
        }
        for (i, r) in results.into_iter().enumerate() {
            let e = r.unwrap_or(Evaluation {
                weights: weights[i].clone(),
                loss: settings.failure_loss,
                status: LowerStatus::Failed("crashed".into()),
                iterations: 0,
                seconds: 0.0,
            });
            bo.tell(from_simplex(&e.weights), settings.surrogate.apply(e.loss));
            evaluations.push(e);
            if settings.progress {
                progress_line(
                    &settings.label,
                    &evaluations,
                    settings.budget,
                    start.elapsed().as_secs_f64(),
                );
            }
        }
    }
    let best = evaluations
        .iter()
        .min_by(|a, b| a.loss.total_cmp(&b.loss))
        .cloned();
    Ok(BilevelResult {
        best_weights: best.as_ref().map(|e| e.weights.clone()).unwrap_or_default(),
        best_loss: best.map_or(f64::INFINITY, |e| e.loss),
        history: evaluations,
        seconds: start.elapsed().as_secs_f64(),
    })
}

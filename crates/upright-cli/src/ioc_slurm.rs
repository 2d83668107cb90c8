//! `upright ioc --slurm`: the upper level runs here (a small driver, on a login node or as
//! a job of its own) and each batch of lower-level solves runs as a SLURM job array.
//!
//! For a batch the driver writes `slurm/batch-<first index>.json` beside the seed's
//! history (the solves still to run: history index, weights, the history index of the
//! warm start), submits an array with one task per solve, and waits until it has left
//! the queue. Each task runs `upright ioc STUDY --out DIR --evaluate BATCH --task K`: it
//! builds the same lower level, loads its warm start from the history's warm folder,
//! solves, saves its own warm start there and writes `slurm/eval-<index>.json`
//! (renamed into place when complete). The driver then reads the results in order and
//! appends them to the history as a local run does; a driver killed while waiting,
//! restarted, reuses every result file already there and submits only the rest.

use crate::slurm::{quote, sbatch, wait};
use crate::CliError;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use upright_ioc::batch::{BatchJob, BatchRunner};
use upright_ioc::bilevel::{load_warm, save_warm, LowerLevel, LowerOutcome, LowerStatus};

/// One solve of a submitted batch.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct BatchEntry {
    /// History index.
    pub index: usize,
    /// Weights.
    pub weights: Vec<f64>,
    /// History index of the warm start, if any.
    pub warm_index: Option<usize>,
}

/// A batch file.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct BatchFile {
    /// The seed's history file (as the driver names it).
    pub history: PathBuf,
    /// The solves, one per array task.
    pub entries: Vec<BatchEntry>,
}

/// A task's result, with the solve it answers (a file left by another run, with other
/// weights, is not taken for this one).
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
struct EvalResult {
    weights: Vec<f64>,
    warm_index: Option<usize>,
    loss: Option<f64>,
    status: String,
    iterations: usize,
    seconds: f64,
}

/// The result file of evaluation `index` if it answers exactly these weights and warm start.
fn read_result(
    history: &Path,
    index: usize,
    weights: &[f64],
    warm: Option<usize>,
) -> Option<EvalResult> {
    let text = std::fs::read_to_string(eval_file(history, index)).ok()?;
    let r: EvalResult = serde_json::from_str(&text).ok()?;
    (r.weights == weights && r.warm_index == warm).then_some(r)
}

/// Writes `text` to `path` through a temporary name, so no reader sees half of it.
fn write_atomic(path: &Path, text: &str) -> std::io::Result<()> {
    let tmp = path.with_extension(format!("partial.{}", std::process::id()));
    std::fs::write(&tmp, text).map_err(|e| io(format!("{}: {e}", tmp.display())))?;
    std::fs::rename(&tmp, path).map_err(|e| io(format!("{}: {e}", path.display())))
}

/// File recording the array job of the batch that starts at history index `first`.
fn job_file(history: &Path, first: usize) -> PathBuf {
    slurm_dir(history).join(format!("batch-{first:06}.job"))
}

/// Runs a seed's batches through SLURM.
pub struct SlurmRunner<'a> {
    /// The command that runs upright on the nodes.
    pub command: &'a str,
    /// The study file, as the user gave it.
    pub study: &'a Path,
    /// The output folder, as the user gave it.
    pub out: &'a Path,
    /// The seed's history file.
    pub history: PathBuf,
    /// `--partition`.
    pub partition: Option<&'a str>,
    /// `--time` per task.
    pub time: Option<&'a str>,
    /// Cores per task.
    pub cpus_per_task: usize,
}

fn slurm_dir(history: &Path) -> PathBuf {
    history.parent().unwrap_or(Path::new(".")).join("slurm")
}

fn eval_file(history: &Path, index: usize) -> PathBuf {
    slurm_dir(history).join(format!("eval-{index:06}.json"))
}

fn io(e: impl std::fmt::Display) -> std::io::Error {
    std::io::Error::other(e.to_string())
}

impl SlurmRunner<'_> {
    /// The array script for the batch file `batch` with `n` tasks.
    pub fn script(&self, batch: &Path, n: usize) -> String {
        let mut s = String::from("#!/bin/sh\n#SBATCH --job-name=upright-ioc\n");
        let _ = writeln!(s, "#SBATCH --cpus-per-task={}", self.cpus_per_task);
        if let Some(p) = self.partition {
            let _ = writeln!(s, "#SBATCH --partition={}", quote(p));
        }
        if let Some(t) = self.time {
            let _ = writeln!(s, "#SBATCH --time={}", quote(t));
        }
        let _ = writeln!(s, "#SBATCH --array=0-{}", n.saturating_sub(1));
        let _ = writeln!(
            s,
            "#SBATCH --output={}/task-%A_%a.out",
            slurm_dir(&self.history).to_string_lossy()
        );
        let _ = writeln!(
            s,
            "{} ioc {} --out {} --evaluate {} --task \"$SLURM_ARRAY_TASK_ID\" --quiet",
            self.command,
            quote(&self.study.to_string_lossy()),
            quote(&self.out.to_string_lossy()),
            quote(&batch.to_string_lossy())
        );
        s
    }
}

impl<L: LowerLevel> BatchRunner<L> for SlurmRunner<'_> {
    fn run(
        &self,
        _lower: &L,
        jobs: &[BatchJob<'_, L::Warm>],
    ) -> std::io::Result<Vec<(LowerOutcome<L::Warm>, f64)>> {
        let dir = slurm_dir(&self.history);
        std::fs::create_dir_all(&dir).map_err(|e| io(format!("{}: {e}", dir.display())))?;
        let first = jobs.first().map_or(0, |j| j.index);
        // A killed driver's array may still be queued or running: wait for it, so that no
        // solve runs twice at once, then use what its tasks wrote.
        if let Ok(id) = std::fs::read_to_string(job_file(&self.history, first)) {
            wait(id.trim()).map_err(io)?;
        }
        let entries: Vec<BatchEntry> = jobs
            .iter()
            .filter(|j| read_result(&self.history, j.index, j.weights, j.warm_index).is_none())
            .map(|j| BatchEntry {
                index: j.index,
                weights: j.weights.to_vec(),
                warm_index: j.warm_index,
            })
            .collect();
        if !entries.is_empty() {
            // Each submission its own batch file: tasks of an earlier one read theirs.
            let attempt = (0..)
                .find(|k| !dir.join(format!("batch-{first:06}-{k}.json")).exists())
                .unwrap_or(0);
            let batch = dir.join(format!("batch-{first:06}-{attempt}.json"));
            let file = BatchFile {
                history: self.history.clone(),
                entries: entries.clone(),
            };
            write_atomic(&batch, &serde_json::to_string_pretty(&file).map_err(io)?)?;
            let script = batch.with_extension("sbatch");
            std::fs::write(&script, self.script(&batch, entries.len()))
                .map_err(|e| io(format!("{}: {e}", script.display())))?;
            let id = sbatch(&[], &script).map_err(io)?;
            write_atomic(&job_file(&self.history, first), &id)?;
            wait(&id).map_err(io)?;
        }
        // A task that wrote nothing (killed, out of time, a wrong --command) stops the
        // run: its solve is not recorded as failed, so a restart submits it again.
        let lost: Vec<usize> = jobs
            .iter()
            .filter(|j| read_result(&self.history, j.index, j.weights, j.warm_index).is_none())
            .map(|j| j.index)
            .collect();
        if !lost.is_empty() {
            return Err(io(format!(
                "the cluster tasks of evaluations {lost:?} wrote no result (their logs: {}/task-*.out); \
                 run the same command again to submit them again",
                dir.display()
            )));
        }
        Ok(jobs
            .iter()
            .filter_map(|j| {
                let r = read_result(&self.history, j.index, j.weights, j.warm_index)?;
                Some((
                    LowerOutcome {
                        loss: r.loss,
                        status: LowerStatus::parse(&r.status),
                        iterations: r.iterations,
                        warm: load_warm(&self.history, j.index),
                    },
                    r.seconds,
                ))
            })
            .collect())
    }
}

/// One array task: solve entry `task` of the batch file `batch` and write its result.
pub fn evaluate<L: LowerLevel>(lower: &L, batch: &Path, task: usize) -> Result<(), CliError> {
    let text = std::fs::read_to_string(batch).map_err(|e| format!("{}: {e}", batch.display()))?;
    let file: BatchFile =
        serde_json::from_str(&text).map_err(|e| format!("{}: {e}", batch.display()))?;
    let e = file.entries.get(task).ok_or_else(|| {
        format!(
            "{}: task {task}, but the batch has {} solves",
            batch.display(),
            file.entries.len()
        )
    })?;
    let warm: Option<L::Warm> = if lower.uses_warm_start() {
        e.warm_index.and_then(|w| load_warm(&file.history, w))
    } else {
        None
    };
    let t = std::time::Instant::now();
    let o = lower.solve(&e.weights, warm.as_ref());
    let seconds = t.elapsed().as_secs_f64();
    // The warm start first, then the result that makes the driver read it.
    if let Some(w) = o.warm.as_ref().filter(|_| lower.uses_warm_start()) {
        save_warm(&file.history, e.index, w)?;
    }
    let r = EvalResult {
        weights: e.weights.clone(),
        warm_index: e.warm_index,
        loss: o.loss,
        status: o.status.to_string(),
        iterations: o.iterations,
        seconds,
    };
    write_atomic(
        &eval_file(&file.history, e.index),
        &serde_json::to_string(&r)?,
    )?;
    Ok(())
}

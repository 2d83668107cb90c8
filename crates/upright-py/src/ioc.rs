//! `upright.ioc`: inverse optimal control on a study file, as `upright ioc` runs it (the
//! same files, the same numbers), with Ctrl-C ending the run restartably.

use crate::interrupt::run_stoppable;
use crate::study::scratch;
use crate::{SolveError, StudyError};
use numpy::{PyArray1, PyArray2};
use pyo3::exceptions::PyKeyboardInterrupt;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use std::path::PathBuf;
use upright_ioc::bilevel::BilevelResult;
use upright_ioc::OptimizerKind;
use upright_study::ioc_run::{IocFile, IocOptions, IocOutcome, LocalRunner};

/// A seed's history as numpy arrays: `weights` (evaluations × weights), `loss`,
/// `iterations`, `seconds`, and `status` as a list of text.
fn history<'py>(py: Python<'py>, r: &BilevelResult) -> PyResult<Bound<'py, PyDict>> {
    let h = &r.history;
    let d = h.first().map_or(0, |e| e.weights.len());
    let w: Vec<Vec<f64>> = h.iter().map(|e| e.weights.clone()).collect();
    let out = PyDict::new(py);
    let weights = if w.is_empty() {
        PyArray2::zeros(py, [0, d], false)
    } else {
        PyArray2::from_vec2(py, &w).map_err(|e| SolveError::new_err(e.to_string()))?
    };
    out.set_item("weights", weights)?;
    out.set_item(
        "loss",
        PyArray1::from_vec(py, h.iter().map(|e| e.loss).collect()),
    )?;
    out.set_item(
        "iterations",
        PyArray1::from_vec(py, h.iter().map(|e| e.iterations as i64).collect()),
    )?;
    out.set_item(
        "seconds",
        PyArray1::from_vec(py, h.iter().map(|e| e.seconds).collect()),
    )?;
    out.set_item(
        "status",
        PyList::new(py, h.iter().map(|e| e.status.to_string()))?,
    )?;
    Ok(out)
}

/// The run's `summary.json` as a dict, with `out` (the folder), `table` (the seed's table
/// 5.1, every-seed runs) and each seed's `history`.
fn outcome_dict<'py>(
    py: Python<'py>,
    o: &IocOutcome,
    dir: &std::path::Path,
) -> PyResult<Bound<'py, PyDict>> {
    let text = serde_json::to_string(&o.summary).map_err(|e| SolveError::new_err(e.to_string()))?;
    let summary = py.import("json")?.call_method1("loads", (text,))?;
    let summary = summary.downcast_into::<PyDict>()?;
    summary.set_item("out", dir.to_path_buf())?;
    match &o.table {
        None => {
            if let Some(r) = o.seeds.first() {
                summary.set_item("history", history(py, &r.result)?)?;
            }
        }
        Some(t) => {
            summary.set_item("table", t)?;
            let seeds = summary.get_item("seeds")?;
            if let Some(list) = seeds {
                for (entry, r) in list.try_iter()?.zip(&o.seeds) {
                    entry?.set_item("history", history(py, &r.result)?)?;
                }
            }
        }
    }
    Ok(summary)
}

/// Runs the inverse optimal control of `study` (a TOML file: the seed's general case or
/// the squat-to-stand) for `seed`, or for every seed of the study when `seed` is None,
/// into `out` (default: a scratch folder) with `upright ioc`'s files, and returns its
/// `summary.json` as a dict plus `out`, `table` (every-seed runs) and each seed's
/// `history` (numpy arrays). `optimizer` ("bayes", "pso", "ga"), `budget` (lower-level
/// solves per seed) and `jobs` (seeds at a time) override the study's. A run into a
/// folder that holds a history goes on from it. The GIL is released while it runs;
/// Ctrl-C ends it after the solves in flight (KeyboardInterrupt), the history kept.
#[pyfunction]
#[pyo3(signature = (study, seed = None, out = None, optimizer = None, budget = None, jobs = None, progress = false))]
#[allow(clippy::too_many_arguments)]
pub fn ioc<'py>(
    py: Python<'py>,
    study: PathBuf,
    seed: Option<u64>,
    out: Option<PathBuf>,
    optimizer: Option<String>,
    budget: Option<usize>,
    jobs: Option<usize>,
    progress: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let optimizer = match optimizer {
        None => None,
        Some(name) => Some(
            OptimizerKind::ALL
                .into_iter()
                .find(|k| k.name() == name)
                .ok_or_else(|| {
                    StudyError::new_err(format!(
                        "optimizer {name:?}: not one of {}",
                        OptimizerKind::ALL
                            .iter()
                            .map(|k| k.name())
                            .collect::<Vec<_>>()
                            .join(", ")
                    ))
                })?,
        ),
    };
    if budget == Some(0) {
        return Err(StudyError::new_err("budget: 0 (at least 1)"));
    }
    if jobs == Some(0) {
        return Err(StudyError::new_err("jobs: 0 (at least 1)"));
    }
    let options = IocOptions {
        seed,
        optimizer,
        budget,
        jobs,
        quiet: !progress,
    };
    let dir = out.unwrap_or_else(scratch);
    let file = py
        .allow_threads(|| IocFile::read(&study, !progress))
        .map_err(StudyError::new_err)?;
    let (outcome, interrupted) = run_stoppable(py, || file.run(&options, &dir, &LocalRunner));
    if interrupted {
        return Err(PyKeyboardInterrupt::new_err(format!(
            "the run was stopped; its history is in {} (run again into that folder to go on)",
            dir.display()
        )));
    }
    let outcome = outcome.map_err(SolveError::new_err)?;
    outcome_dict(py, &outcome, &dir)
}

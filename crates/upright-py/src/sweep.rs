//! `upright.sweep`: every member of a parameter sweep, as `upright sweep` runs it (each
//! from its own starts, then polishing from neighbours; the numbers of the command line).

use crate::study::{scratch, PredictResult, Study};
use crate::{SolveError, StudyError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;
use upright_study::study::Quantity;
use upright_study::sweep_run::{members_from_columns, polish_sweep, read_results, run_sweep};
use upright_study::sweep_table::write_tables;

/// Runs the sweep of `study` over `parameters` (name -> list of values, every list as
/// long; numbers in SI units or text with a unit such as `"10deg"`), `jobs` members at a
/// time, into `out` (default: a scratch folder) with `sweep.csv` and `sweep.md`, and
/// returns each member's `Result` in order. The GIL is released while it solves.
#[pyfunction]
#[pyo3(signature = (study, parameters, jobs = None, out = None, intervals = None, polish_rounds = 2))]
pub fn sweep(
    py: Python<'_>,
    study: &Study,
    parameters: &Bound<'_, PyDict>,
    jobs: Option<usize>,
    out: Option<PathBuf>,
    intervals: Option<usize>,
    polish_rounds: usize,
) -> PyResult<Vec<PredictResult>> {
    let mut columns: Vec<(String, Vec<f64>)> = Vec::new();
    for (k, v) in parameters.iter() {
        let name: String = k.extract()?;
        let mut values = Vec::new();
        for item in v.try_iter()? {
            let item = item?;
            let text = match item.extract::<f64>() {
                Ok(x) => x.to_string(),
                Err(_) => item.extract::<String>()?,
            };
            values.push(
                Quantity::Text(text)
                    .si(&name)
                    .map_err(|e| StudyError::new_err(e.to_string()))?,
            );
        }
        columns.push((name, values));
    }
    let members = members_from_columns(&columns).map_err(StudyError::new_err)?;
    let mut s = study.inner.clone();
    for (k, v) in &study.parameters {
        s.set_parameter(k, *v)
            .map_err(|e| StudyError::new_err(e.to_string()))?;
    }
    if let Some(k) = intervals {
        match s.mesh.as_mut() {
            Some(m) => m.intervals = k,
            None => {
                return Err(StudyError::new_err(
                    "intervals: the study has no [mesh] section",
                ))
            }
        }
    }
    let dir = out.unwrap_or_else(scratch);
    let jobs = jobs.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let results = py
        .allow_threads(|| -> Result<_, String> {
            run_sweep(&s, &members, &dir, jobs, &|_| {})?;
            if polish_rounds > 0 {
                polish_sweep(&s, &members, &dir, jobs, polish_rounds, &|_| {})?;
            }
            let results = read_results(&members, &dir)?;
            write_tables(&dir, &format!("Sweep of {}", s.source.display()), &results)?;
            Ok(results)
        })
        .map_err(SolveError::new_err)?;
    results
        .into_iter()
        .map(|r| PredictResult::read(py, r.dir))
        .collect()
}

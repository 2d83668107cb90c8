//! `upright.sweep`: every member of a parameter sweep, as `upright sweep` runs it (each
//! from its own starts, then polishing from neighbours; the numbers of the command line).

use crate::study::{scratch, PredictResult, Study};
use crate::{SolveError, StudyError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;
use upright_study::study::Quantity;
use upright_study::sweep_run::{polish_sweep, read_results, run_sweep, Member};
use upright_study::sweep_table::{sweep_csv, sweep_md};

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
        if let Some((first, vals)) = columns.first() {
            if vals.len() != values.len() {
                return Err(StudyError::new_err(format!(
                    "parameter `{name}` has {} values, `{first}` {}; give each the same number",
                    values.len(),
                    vals.len()
                )));
            }
        }
        columns.push((name, values));
    }
    let n = columns.first().map_or(0, |c| c.1.len());
    if n == 0 {
        return Err(StudyError::new_err(
            "nothing to sweep: give at least one value",
        ));
    }
    let members: Vec<Member> = (0..n)
        .map(|i| columns.iter().map(|(k, v)| (k.clone(), v[i])).collect())
        .collect();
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
            std::fs::write(dir.join("sweep.csv"), sweep_csv(&results))
                .map_err(|e| e.to_string())?;
            let title = format!("Sweep of {}", s.source.display());
            std::fs::write(dir.join("sweep.md"), sweep_md(&title, &results))
                .map_err(|e| e.to_string())?;
            Ok(results)
        })
        .map_err(SolveError::new_err)?;
    results
        .into_iter()
        .map(|r| PredictResult::read(py, r.dir))
        .collect()
}

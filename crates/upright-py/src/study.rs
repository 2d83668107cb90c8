//! `upright.Study` and its `predict`: the command line's prediction pipeline (set-up,
//! solve or multi-start search, result files), returning the files' contents as Python
//! objects and numpy arrays.

use crate::interrupt::run_stoppable;
use crate::{SolveError, StudyError};
use numpy::IntoPyArray;
use pyo3::exceptions::{PyKeyboardInterrupt, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};
use upright_analysis::process::table::parse_table;
use upright_study::prepare::prepare;
use upright_study::results::write_prediction;
use upright_study::study::Quantity;

/// A prediction study (the TOML file's structure).
#[pyclass(module = "upright._upright", name = "Study")]
#[derive(Clone)]
pub struct Study {
    pub(crate) inner: upright_study::study::Study,
    pub(crate) parameters: Vec<(String, f64)>,
}

/// Folder for a prediction's files before `write` copies them where the user wants.
pub(crate) fn scratch() -> PathBuf {
    static NEXT: AtomicUsize = AtomicUsize::new(0);
    std::env::temp_dir().join(format!(
        "upright-py-{}-{}",
        std::process::id(),
        NEXT.fetch_add(1, Ordering::SeqCst)
    ))
}

fn study_err(e: impl std::fmt::Display) -> PyErr {
    StudyError::new_err(e.to_string())
}

#[pymethods]
impl Study {
    /// Reads a study file (TOML); its paths are relative to the file.
    #[staticmethod]
    fn from_file(path: PathBuf) -> PyResult<Self> {
        let inner = upright_study::study::Study::read(&path).map_err(study_err)?;
        Ok(Self {
            inner,
            parameters: Vec::new(),
        })
    }

    /// A study from a dict with the TOML file's structure; its paths are relative to the
    /// working directory.
    #[staticmethod]
    fn from_dict(py: Python<'_>, d: &Bound<'_, PyDict>) -> PyResult<Self> {
        let json: String = py.import("json")?.call_method1("dumps", (d,))?.extract()?;
        let value: serde_json::Value = serde_json::from_str(&json).map_err(study_err)?;
        let mut inner: upright_study::study::Study =
            serde_json::from_value(value).map_err(|e| study_err(format!("study dict: {e}")))?;
        inner.source = std::env::current_dir()
            .map_err(study_err)?
            .join("study-from-dict.toml");
        Ok(Self {
            inner,
            parameters: Vec::new(),
        })
    }

    /// Sets a sweepable parameter (`prosthesis.stiffness`, `bounds.ankle_angle_l.max`,
    /// ...): a number in SI units, or text with a unit such as `"10deg"`.
    fn set(&mut self, name: &str, value: &Bound<'_, PyAny>) -> PyResult<()> {
        let text = match value.extract::<f64>() {
            Ok(v) => v.to_string(),
            Err(_) => value.extract::<String>()?,
        };
        let v = Quantity::Text(text).si(name).map_err(study_err)?;
        let mut check = self.inner.clone();
        check.set_parameter(name, v).map_err(study_err)?;
        self.parameters.retain(|(k, _)| k != name);
        self.parameters.push((name.to_string(), v));
        Ok(())
    }

    /// Predicts the motion: the same set-up, solve (or the study's multi-start search) and
    /// files as `upright predict`. `intervals` overrides the mesh; `progress(iteration,
    /// objective, infeasibility)` is called as the solve goes (a false return stops it);
    /// Ctrl-C stops it too (KeyboardInterrupt). The GIL is released while it solves.
    #[pyo3(signature = (intervals = None, progress = None, jobs = None))]
    fn predict(
        &self,
        py: Python<'_>,
        intervals: Option<usize>,
        progress: Option<PyObject>,
        jobs: Option<usize>,
    ) -> PyResult<PredictResult> {
        let mut study = self.inner.clone();
        if let Some(n) = intervals {
            match study.mesh.as_mut() {
                Some(m) => m.intervals = n,
                None => return Err(study_err("intervals: the study has no [mesh] section")),
            }
        }
        let parameters = self.parameters.clone();
        let dir = scratch();
        let solve = || -> Result<(), String> {
            let prepared = prepare(&study, &parameters)?;
            let report = |it: &upright_ocp::Iteration| -> bool {
                match &progress {
                    None => true,
                    Some(cb) => Python::with_gil(|py| {
                        cb.call1(py, (it.iteration, it.objective, it.primal_infeasibility))
                            .map(|r| r.extract::<bool>(py).unwrap_or(true))
                            .unwrap_or(true)
                    }),
                }
            };
            let jobs =
                jobs.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
            // In a multi-start search a false return stops every start, as Ctrl-C does.
            let each = |_: usize, _: &str, it: &upright_ocp::Iteration| {
                if !report(it) {
                    upright_ocp::stop::request_stop();
                }
            };
            let mut single = report;
            let (solution, search) = upright_study::search::solve_prediction(
                &prepared,
                jobs,
                &|_, _, _| {},
                &each,
                &mut single,
            )?;
            write_prediction(&dir, &prepared, &solution, search)?;
            Ok(())
        };
        let (outcome, interrupted) = run_stoppable(py, solve);
        if interrupted {
            // The files of the stopped solve are kept, as the command line keeps them.
            return Err(PyKeyboardInterrupt::new_err(format!(
                "the solve was stopped; its files are in {}",
                dir.display()
            )));
        }
        outcome.map_err(SolveError::new_err)?;
        PredictResult::read(py, dir)
    }

    /// The parameters set so far, `(name, SI value)`.
    #[getter]
    fn parameters(&self) -> Vec<(String, f64)> {
        self.parameters.clone()
    }

    fn __repr__(&self) -> String {
        format!("Study('{}')", self.inner.source.display())
    }
}

/// A prediction's result: the contents of its files.
#[pyclass(module = "upright._upright", name = "Result", frozen)]
pub struct PredictResult {
    dir: PathBuf,
    /// The solve's status (`optimal`, `acceptable`, ...).
    #[pyo3(get)]
    status: String,
    /// Whether the solve converged.
    #[pyo3(get)]
    converged: bool,
    /// The objective.
    #[pyo3(get)]
    objective: f64,
    /// Each goal's value, by name.
    #[pyo3(get)]
    goals: PyObject,
    /// `summary.json` as a dict.
    #[pyo3(get)]
    summary: PyObject,
    /// Numpy arrays by column: `timeseries.csv`'s (with `time`) and `solution.sto`'s
    /// states and controls by their `.sto` names.
    #[pyo3(get)]
    series: PyObject,
}

impl PredictResult {
    pub(crate) fn read(py: Python<'_>, dir: PathBuf) -> PyResult<Self> {
        let text = |name: &str| {
            std::fs::read_to_string(dir.join(name))
                .map_err(|e| SolveError::new_err(format!("{}: {e}", dir.join(name).display())))
        };
        let summary = py
            .import("json")?
            .call_method1("loads", (text("summary.json")?,))?;
        let status: String = summary.get_item("status")?.extract()?;
        let converged: bool = summary.get_item("converged")?.extract()?;
        let objective: f64 = summary.get_item("objective")?.extract()?;
        let goals = summary.get_item("goals")?;
        let series = PyDict::new(py);
        let csv = text("timeseries.csv")?;
        let mut lines = csv.lines();
        let header: Vec<&str> = lines.next().unwrap_or("").split(',').collect();
        let mut cols: Vec<Vec<f64>> = vec![Vec::new(); header.len()];
        for line in lines {
            for (c, v) in cols.iter_mut().zip(line.split(',')) {
                c.push(v.trim().parse().unwrap_or(f64::NAN));
            }
        }
        for (name, col) in header.iter().zip(cols) {
            series.set_item(*name, col.into_pyarray(py))?;
        }
        let sto = parse_table(&text("solution.sto")?, "solution.sto")
            .map_err(|e| SolveError::new_err(e.to_string()))?;
        for (name, col) in sto.names.iter().zip(&sto.columns) {
            if series.contains(name)? {
                continue;
            }
            series.set_item(name, col.clone().into_pyarray(py))?;
        }
        Ok(Self {
            dir,
            status,
            converged,
            objective,
            goals: goals.unbind(),
            summary: summary.unbind(),
            series: series.into_any().unbind(),
        })
    }
}

#[pymethods]
impl PredictResult {
    /// Writes the prediction's files (`solution.sto`, `timeseries.csv`, `summary.json`)
    /// into `dir`, as `upright predict --out dir` does.
    fn write(&self, dir: PathBuf) -> PyResult<()> {
        std::fs::create_dir_all(&dir)
            .map_err(|e| SolveError::new_err(format!("{}: {e}", dir.display())))?;
        for entry in std::fs::read_dir(&self.dir)
            .map_err(|e| SolveError::new_err(format!("{}: {e}", self.dir.display())))?
            .flatten()
        {
            let to = dir.join(entry.file_name());
            std::fs::copy(entry.path(), &to)
                .map_err(|e| SolveError::new_err(format!("{}: {e}", to.display())))?;
        }
        Ok(())
    }

    /// `timeseries.csv` as a pandas DataFrame (pandas must be installed).
    fn to_pandas(&self, py: Python<'_>) -> PyResult<PyObject> {
        let pd = py
            .import("pandas")
            .map_err(|_| PyValueError::new_err("to_pandas needs pandas: pip install pandas"))?;
        let frame = pd.call_method1("read_csv", (self.dir.join("timeseries.csv"),))?;
        Ok(frame.unbind())
    }

    /// The folder holding the files until `write` copies them.
    #[getter]
    fn files(&self) -> PathBuf {
        self.dir.clone()
    }

    fn __repr__(&self, py: Python<'_>) -> String {
        let n = self
            .series
            .bind(py)
            .downcast::<PyDict>()
            .map(|d| d.len())
            .unwrap_or(0);
        let _ = PyList::empty(py);
        format!(
            "Result(status='{}', objective={:.6}, {} series)",
            self.status, self.objective, n
        )
    }
}

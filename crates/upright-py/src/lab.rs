//! `upright.ik`: inverse kinematics of a marker trial, as `upright ik` runs it, returned
//! as numpy arrays.

use crate::{Error, ModelError};
use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;
use upright_lab::ik::{frames_in, solve_trial, IkFiles};
use upright_lab::lsq::Options;

fn err(e: impl std::fmt::Display) -> PyErr {
    Error::new_err(e.to_string())
}

/// Inverse kinematics of the marker trial `markers` (`.trc`) on `model` (`.osim`), as
/// OpenSim's InverseKinematicsTool poses it (see `upright ik`). `setup` (an IK set-up XML)
/// or `tasks` (a task-set XML) give the weights; without either every marker the model
/// and the file share is tracked with weight 1. `time` is `(start, end)` in s. With
/// `out`, the command's files (`ik.mot`, `marker_errors.sto`) are written there too.
///
/// Returns a dict: `time` (s), `coordinates` (name -> numpy array, rad or m),
/// `marker_errors` (tracked marker -> numpy array of its distance, m, NaN where the frame
/// lacks it), `rms_error` and `max_error` per frame (m), `converged` (per frame).
#[pyfunction]
#[pyo3(signature = (model, markers = None, setup = None, tasks = None, time = None, out = None))]
pub fn ik<'py>(
    py: Python<'py>,
    model: PathBuf,
    markers: Option<PathBuf>,
    setup: Option<PathBuf>,
    tasks: Option<PathBuf>,
    time: Option<(f64, f64)>,
    out: Option<PathBuf>,
) -> PyResult<Bound<'py, PyDict>> {
    let files = IkFiles::read(
        &model,
        markers.as_deref(),
        setup.as_deref(),
        tasks.as_deref(),
        time.map(|(a, b)| [a, b]),
    )
    .map_err(|e| match e {
        upright_lab::IkError::Model(e) => ModelError::new_err(e.to_string()),
        e => err(e),
    })?;
    let problem = files.problem().map_err(err)?;
    let (data, name) = (&files.data, &files.data_name);
    let frames = frames_in(data, name, files.range).map_err(err)?;
    let r =
        py.allow_threads(|| solve_trial(&problem, data, &frames, Options::default(), |_, _| {}));
    if let Some(dir) = &out {
        upright_lab::ik::output::write(&r, dir).map_err(err)?;
    }
    let d = PyDict::new(py);
    let times: Vec<f64> = r.frames.iter().map(|f| f.time).collect();
    d.set_item("time", times.into_pyarray(py))?;
    let coords = PyDict::new(py);
    for &c in &r.column_order {
        let col: Vec<f64> = r.frames.iter().map(|f| f.q[c]).collect();
        coords.set_item(&r.coordinates[c], col.into_pyarray(py))?;
    }
    d.set_item("coordinates", coords)?;
    let errors = PyDict::new(py);
    for (k, name) in r.markers.iter().enumerate() {
        let col: Vec<f64> = r
            .frames
            .iter()
            .map(|f| f.marker_errors[k].unwrap_or(f64::NAN))
            .collect();
        errors.set_item(name, col.into_pyarray(py))?;
    }
    d.set_item("marker_errors", errors)?;
    let rms: Vec<f64> = r.frames.iter().map(|f| f.rms_error()).collect();
    let max: Vec<f64> = r.frames.iter().map(|f| f.max_error().0).collect();
    let conv: Vec<bool> = r.frames.iter().map(|f| f.converged).collect();
    d.set_item("rms_error", rms.into_pyarray(py))?;
    d.set_item("max_error", max.into_pyarray(py))?;
    d.set_item("converged", conv)?;
    Ok(d)
}

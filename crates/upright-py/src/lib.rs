//! Python bindings of upright (the `upright._upright` extension; the `upright` package
//! around it is in `python/upright/`): models with inverse dynamics and marker positions
//! on numpy arrays, studies and predictions whose files are the command line's.
//!
//! Must not know: how a prediction is formulated or solved (it calls the study, model and
//! lab crates as the command line does, with the same files).

mod equilibrium;
mod interrupt;
mod ioc;
mod lab;
mod model;
mod study;
mod sweep;

use pyo3::prelude::*;

pyo3::create_exception!(
    _upright,
    Error,
    pyo3::exceptions::PyException,
    "Every error upright raises; the message is Rust's, naming file and line."
);
pyo3::create_exception!(
    _upright,
    ModelError,
    Error,
    "A model file upright cannot read."
);
pyo3::create_exception!(
    _upright,
    StudyError,
    Error,
    "A study that cannot be read or set up."
);
pyo3::create_exception!(_upright, SolveError, Error, "A solve that could not run.");

#[pymodule]
fn _upright(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("Error", py.get_type::<Error>())?;
    m.add("ModelError", py.get_type::<ModelError>())?;
    m.add("StudyError", py.get_type::<StudyError>())?;
    m.add("SolveError", py.get_type::<SolveError>())?;
    m.add_class::<model::Model>()?;
    m.add_class::<study::Study>()?;
    m.add_class::<study::PredictResult>()?;
    m.add_function(wrap_pyfunction!(lab::ik, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep, m)?)?;
    m.add_function(wrap_pyfunction!(equilibrium::equilibrium, m)?)?;
    m.add_function(wrap_pyfunction!(ioc::ioc, m)?)?;
    Ok(())
}

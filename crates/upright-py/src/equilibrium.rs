//! `upright.equilibrium`: a static posture, as `upright equilibrium` finds it (free fall,
//! the direct static solve, or both), from a model and locks or from a study's end posture.

use crate::study::scratch;
use crate::{Error, StudyError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;
use upright_model::{read_file, ReadOptions};
use upright_sim::{equilibrium_model, ContactSelection, EquilibriumOptions, Method};
use upright_study::study::{Phase, Study};

/// A coordinate value: a number (rad or m) or text such as `"-35deg"`.
fn value(name: &str, v: &Bound<'_, PyAny>) -> PyResult<f64> {
    if let Ok(x) = v.extract::<f64>() {
        return Ok(x);
    }
    let t: String = v.extract()?;
    let t = t.trim();
    let parsed = match t.strip_suffix("deg") {
        Some(d) => d.trim().parse::<f64>().map(f64::to_radians),
        None => t.parse::<f64>(),
    };
    parsed.map_err(|_| {
        StudyError::new_err(format!(
            "{name} = '{t}': expected a number (rad or m) or a number followed by deg"
        ))
    })
}

fn assignments(d: Option<&Bound<'_, PyDict>>) -> PyResult<Vec<(String, f64)>> {
    let mut out = Vec::new();
    if let Some(d) = d {
        for (k, v) in d.iter() {
            let name: String = k.extract()?;
            out.push((name.clone(), value(&name, &v)?));
        }
    }
    Ok(out)
}

/// The static posture of `model` (an `.osim`) with the coordinates in `lock` held (name ->
/// value), the contact pairs in `contacts` (all by default) and `guess` start values, by
/// `method` (`"free-fall"`, `"static"` or `"both"`); or, given a study file as `model` and
/// `phase` (`"initial"` or `"final"`), that end posture of the study. Writes
/// `equilibrium.json` into `out` (default: a scratch folder) and returns it as a dict.
#[pyfunction]
#[pyo3(signature = (model, lock = None, contacts = None, method = None, guess = None, phase = None, out = None))]
#[allow(clippy::too_many_arguments)]
pub fn equilibrium<'py>(
    py: Python<'py>,
    model: PathBuf,
    lock: Option<&Bound<'py, PyDict>>,
    contacts: Option<Vec<String>>,
    method: Option<String>,
    guess: Option<&Bound<'py, PyDict>>,
    phase: Option<String>,
    out: Option<PathBuf>,
) -> PyResult<Bound<'py, PyAny>> {
    let method_of = |m: &str| match m {
        "free-fall" => Ok(Method::FreeFall),
        "static" => Ok(Method::Static),
        "both" => Ok(Method::Both),
        other => Err(StudyError::new_err(format!(
            "method '{other}': expected free-fall, static or both"
        ))),
    };
    let is_study = model.extension().is_some_and(|e| e == "toml");
    let (path, locks, guesses, selection, method) = if is_study {
        if lock.is_some() || guess.is_some() || contacts.is_some() {
            return Err(StudyError::new_err(
                "with a study file the locks, guesses and contacts come from the study",
            ));
        }
        let study = Study::read(&model).map_err(|e| StudyError::new_err(e.to_string()))?;
        let phase = match phase.as_deref() {
            Some("initial") => Phase::Initial,
            Some("final") => Phase::Final,
            _ => {
                return Err(StudyError::new_err(
                    "a study file needs phase='initial' or phase='final'",
                ))
            }
        };
        let where_ = |e: String| StudyError::new_err(format!("{}: postures: {e}", model.display()));
        let p = study.postures().map_err(where_)?.get(phase);
        let m = match method.as_deref() {
            Some(m) => method_of(m)?,
            None => p.method.unwrap_or(Method::FreeFall),
        };
        (
            study.model_path(),
            p.locks().map_err(where_)?,
            p.guesses().map_err(where_)?,
            p.contact_selection(),
            m,
        )
    } else {
        if phase.is_some() {
            return Err(StudyError::new_err("phase= needs a study file (.toml)"));
        }
        (
            model.clone(),
            assignments(lock)?,
            assignments(guess)?,
            contacts.map_or(ContactSelection::All, ContactSelection::Only),
            method_of(method.as_deref().unwrap_or("both"))?,
        )
    };
    let m = read_file(&path, ReadOptions::default())
        .map_err(|e| crate::ModelError::new_err(e.to_string()))?;
    let dir = out.unwrap_or_else(scratch);
    let options = EquilibriumOptions {
        guess: guesses,
        ..Default::default()
    };
    py.allow_threads(|| {
        equilibrium_model(
            m,
            &locks,
            &selection,
            method,
            &options,
            Some(&dir),
            &mut |_| {},
        )
    })
    .map_err(|e| Error::new_err(e.to_string()))?;
    let text = std::fs::read_to_string(dir.join("equilibrium.json"))
        .map_err(|e| Error::new_err(format!("{}: {e}", dir.join("equilibrium.json").display())))?;
    py.import("json")?.call_method1("loads", (text,))
}

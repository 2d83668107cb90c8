//! What the torque- and muscle-driven preparations share: a study with its parameters
//! applied, a coordinate looked up by name, and a solve from the first guess.

use crate::study::Study;
use upright_model::Model;
use upright_ocp::{
    NlpStart, OcpFunctions, Progress, Solution, SolverSettings, Trajectory, Transcription,
};

/// `study` with `parameters` (name, SI value) applied, and its file name for messages.
pub(crate) fn with_parameters(
    study: &Study,
    parameters: &[(String, f64)],
) -> Result<(String, Study), String> {
    let file = study.source.display().to_string();
    let mut study = study.clone();
    for (k, v) in parameters {
        study
            .set_parameter(k, *v)
            .map_err(|e| format!("{file}: {e}"))?;
    }
    Ok((file, study))
}

/// Index of coordinate `name` in `model`, or a message (starting with `key`) listing the
/// coordinates.
pub(crate) fn dof(model: &Model, name: &str, key: &str) -> Result<usize, String> {
    model.dof_index(name).ok_or_else(|| {
        format!(
            "{key}: model `{}` has no coordinate `{name}`; it has: {}",
            model.name,
            model.dof_names().join(", ")
        )
    })
}

/// Solves `t` from `guess`, or from `start` (e.g. a neighbouring problem's trajectory;
/// primal only).
pub(crate) fn solve_from_guess<F: OcpFunctions>(
    t: &Transcription<F>,
    guess: &Trajectory,
    settings: &SolverSettings,
    start: Option<&Trajectory>,
    progress: Option<Progress<'_>>,
) -> Result<Solution, String> {
    let x = t
        .initial_point(start.unwrap_or(guess))
        .map_err(|e| e.to_string())?;
    let start = NlpStart {
        x,
        multipliers: None,
    };
    t.solve_from(&start, settings, progress, 0.0)
        .map_err(|e| e.to_string())
}

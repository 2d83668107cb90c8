//! A study with a `[muscles]` section turned into a solvable muscle-driven prediction:
//! parameters applied, muscles converted and changed, end values and bounds read,
//! problem transcribed, first guess built.

use crate::prepare_common::{solve_from_guess, with_parameters};
use crate::study::{Study, TendonChoice};
use upright_model::{read_file, Model, ReadOptions};
use upright_ocp::{Ocp, Progress, Solution, SolverSettings, Trajectory, Transcription};
use upright_problem::formulation::muscle::MuscleDriven;
use upright_problem::{Formulation, FormulationKind, Requests, Task};

/// Everything needed to solve one muscle-driven prediction and write its results.
pub struct MusclePrepared {
    /// The study with its parameters applied.
    pub study: Study,
    /// The parameters applied (name, SI value), in order.
    pub parameters: Vec<(String, f64)>,
    /// The model as read.
    pub model: Model,
    /// The problem's functions (muscle properties as used).
    pub functions: MuscleDriven,
    /// The task handed to the problem.
    pub task: Task,
    /// The transcribed problem.
    pub transcription: Transcription<MuscleDriven>,
    /// The first guess.
    pub guess: Trajectory,
    /// Solver settings.
    pub settings: SolverSettings,
}

/// Every coordinate's value from `map` (key `what`, e.g. `task.initial`), in model order.
fn end_values(
    model: &Model,
    map: &std::collections::BTreeMap<String, crate::study::Quantity>,
    what: &str,
) -> Result<Vec<f64>, String> {
    let names = model.dof_names();
    for k in map.keys() {
        if !names.contains(&k.as_str()) {
            return Err(format!(
                "`{what}.{k}`: model `{}` has no coordinate `{k}`; accepted: {}",
                model.name,
                names.join(", ")
            ));
        }
    }
    names
        .iter()
        .map(|n| {
            map.get(*n)
                .ok_or_else(|| {
                    format!(
                        "`{what}` must give every coordinate; `{n}` is missing (coordinates: {})",
                        names.join(", ")
                    )
                })
                .and_then(|q| q.si(&format!("{what}.{n}")))
        })
        .collect()
}

/// Applies `parameters` to `study` (which must have a `[muscles]` section) and builds
/// the problem; every message names the study file and what is wrong.
pub fn prepare_muscle(
    study: &Study,
    parameters: &[(String, f64)],
) -> Result<MusclePrepared, String> {
    let (file, study) = with_parameters(study, parameters)?;
    let spec = study
        .muscles
        .clone()
        .ok_or_else(|| format!("{file}: a muscle-driven prediction needs a [muscles] section"))?;
    let (task_spec, mesh) = study.check_prediction()?;
    let (task_spec, mesh) = (task_spec.clone(), mesh.clone());
    if study.prosthesis.is_some() {
        return Err(format!(
            "{file}: [prosthesis] is not supported in a muscle-driven prediction yet"
        ));
    }
    let model = read_file(study.model_path(), ReadOptions::default()).map_err(|e| e.to_string())?;
    let muscles = spec.apply(&model).map_err(|e| format!("{file}: {e}"))?;
    let q_start = end_values(&model, &task_spec.initial, "task.initial")
        .map_err(|e| format!("{file}: {e}"))?;
    let q_end =
        end_values(&model, &task_spec.end, "task.final").map_err(|e| format!("{file}: {e}"))?;
    let ga = task_spec.guess_activation;
    if !(0.0..=1.0).contains(&ga) {
        return Err(format!(
            "{file}: `task.guess_activation` = {ga}: accepted a number in [0, 1]"
        ));
    }
    FormulationKind::Muscle {
        compliant: spec.tendon == TendonChoice::Implicit,
    }
    .check_fit(&study.goals, &study.constraints)
    .map_err(|e| format!("{file}: {e}"))?;
    let requests =
        Requests::gather(&model, &study.constraints).map_err(|e| format!("{file}: {e}"))?;
    let coordinate_bounds = requests.coordinate_bounds.clone();
    for (i, n) in model.dof_names().iter().enumerate() {
        let b = coordinate_bounds[i];
        for (what, v) in [("task.initial", q_start[i]), ("task.final", q_end[i])] {
            if v < b.lower || v > b.upper {
                return Err(format!(
                    "{file}: `{what}.{n}` = {v} lies outside the coordinate's bounds [{}, {}]",
                    b.lower, b.upper
                ));
            }
        }
    }
    let functions = MuscleDriven::new(model.clone(), muscles.clone(), &requests, &study.goals)
        .map_err(|e| format!("{file}: {e}"))?;
    let settings = study.solver.settings();
    let statics = functions
        .statics(&q_start, &q_end, requests.static_tendon_forces, &settings)
        .map_err(|e| format!("{file}: {e}"))?;
    let (dmin, dmax, dguess) = task_spec
        .duration
        .range()
        .map_err(|e| format!("{file}: {e}"))?;
    let task = Task {
        duration: (dmin, dmax),
        q_start: q_start.clone(),
        q_end: q_end.clone(),
        free_at_end: Vec::new(),
        coordinate_bounds,
        max_acceleration: task_spec.max_acceleration,
        statics,
        guess_activation: ga,
    };
    let ocp_spec = functions.spec(&task);
    let ts = functions.transcription_settings(mesh.scheme(), mesh.intervals);
    let ocp = Ocp::new(ocp_spec, functions.clone()).map_err(|e| format!("{file}: {e}"))?;
    let transcription = Transcription::new(ocp, ts).map_err(|e| format!("{file}: {e}"))?;
    let rows = 2 * mesh.intervals + 1;
    let mut times = Vec::with_capacity(rows);
    let mut qs = Vec::with_capacity(rows);
    for r in 0..rows {
        let f = r as f64 / (rows - 1) as f64;
        times.push(f * dguess);
        qs.push(
            q_start
                .iter()
                .zip(&q_end)
                .map(|(a, b)| a + (b - a) * f)
                .collect::<Vec<f64>>(),
        );
    }
    let guess = functions.guess(&task, &times, &qs);
    Ok(MusclePrepared {
        parameters: parameters.to_vec(),
        study,
        model,
        functions,
        task,
        transcription,
        guess,
        settings,
    })
}

impl MusclePrepared {
    /// Solves from the first guess, or from `start` (primal only).
    pub fn solve(
        &self,
        start: Option<&Trajectory>,
        progress: Option<Progress<'_>>,
    ) -> Result<Solution, String> {
        solve_from_guess(
            &self.transcription,
            &self.guess,
            &self.settings,
            start,
            progress,
        )
    }
}

//! A study turned into a solvable torque-driven prediction: parameters applied, model
//! changed, end postures found, problem transcribed, first guess built.

use crate::prepare_common::{dof, solve_from_guess, with_parameters};
use crate::study::{solve_posture, Study};
use upright_model::{read_file, Model, ReadOptions};
use upright_ocp::{Ocp, Progress, Solution, SolverSettings, Trajectory, Transcription};
use upright_problem::formulation::torque::TorqueDriven;
use upright_problem::guess::{place_centroid, planted_interpolation, sphere_centroid};
use upright_problem::{Formulation, FormulationKind, Requests, Statics, Task};

/// Everything needed to solve one prediction and write its results.
pub struct Prepared {
    /// The study with its parameters applied.
    pub study: Study,
    /// The parameters applied (name, SI value), in order.
    pub parameters: Vec<(String, f64)>,
    /// The model as the problem uses it (prosthesis applied, smooth friction).
    pub model: Model,
    /// The task handed to the problem (postures, bounds, weights).
    pub task: Task,
    /// The transcribed problem.
    pub transcription: Transcription<TorqueDriven>,
    /// The first guess.
    pub guess: Trajectory,
    /// Solver settings.
    pub settings: SolverSettings,
}

/// Applies `parameters` to `study` and builds the problem; every message names the study
/// file and what is wrong.
pub fn prepare(study: &Study, parameters: &[(String, f64)]) -> Result<Prepared, String> {
    let (file, study) = with_parameters(study, parameters)?;
    let (task_spec, mesh) = study.check_prediction()?;
    let (task_spec, mesh) = (task_spec.clone(), mesh.clone());
    FormulationKind::Torque
        .check_fit(&study.goals, &study.constraints)
        .map_err(|e| format!("{file}: {e}"))?;
    let model_path = study.model_path();
    let mut model = read_file(&model_path, ReadOptions::default()).map_err(|e| e.to_string())?;
    if let Some(p) = &study.prosthesis {
        p.apply(&mut model).map_err(|e| format!("{file}: {e}"))?;
    }
    let postures = study.postures()?.clone();
    let q_start = solve_posture(&model, &postures.initial)
        .map_err(|e| format!("{file}: start posture ([postures.initial]): {e}"))?;
    let mut q_end = solve_posture(&model, &postures.end)
        .map_err(|e| format!("{file}: end posture ([postures.final]): {e}"))?;

    let free_at_end = task_spec
        .free_at_end
        .iter()
        .map(|n| dof(&model, n, &format!("{file}: task.free_at_end")))
        .collect::<Result<Vec<_>, _>>()?;
    let requests =
        Requests::gather(&model, &study.constraints).map_err(|e| format!("{file}: {e}"))?;
    let sphere_bounds = &requests.sphere_forces;
    let planted_names: Vec<String> = if task_spec.planted.is_empty() {
        sphere_bounds.iter().map(|(n, _)| n.clone()).collect()
    } else {
        task_spec.planted.clone()
    };
    let where_ = if task_spec.planted.is_empty() {
        "constraints (contact-force spheres)"
    } else {
        "task.planted"
    };
    let known: Vec<&str> = model.spheres.iter().map(|s| s.name.as_str()).collect();
    let planted = planted_names
        .iter()
        .map(|n| {
            model
                .spheres
                .iter()
                .position(|s| &s.name == n)
                .ok_or_else(|| {
                    format!(
                        "{file}: {where_}: model `{}` has no contact sphere `{n}`; it has: {}",
                        model.name,
                        known.join(", ")
                    )
                })
        })
        .collect::<Result<Vec<_>, _>>()?;
    // The standing equilibrium holds anywhere along the floor: when the end position is
    // free, start the guess with the feet where they are at the start.
    if !free_at_end.is_empty() && !planted.is_empty() {
        let c0 = sphere_centroid(&model, &q_start, &planted);
        let c1 = sphere_centroid(&model, &q_end, &planted);
        let mut moved = q_end.clone();
        place_centroid(&model, &mut moved, &planted, [c0[0], c1[1]]);
        for &i in &free_at_end {
            q_end[i] = moved[i];
        }
    }

    let functions = TorqueDriven::new(model.clone(), &requests, &study.goals)
        .map_err(|e| format!("{file}: {e}"))?;
    let (dmin, dmax, dguess) = task_spec
        .duration
        .range()
        .map_err(|e| format!("{file}: {e}"))?;
    let task = Task {
        duration: (dmin, dmax),
        q_start: q_start.clone(),
        q_end: q_end.clone(),
        free_at_end,
        coordinate_bounds: requests.coordinate_bounds.clone(),
        max_acceleration: task_spec.max_acceleration,
        statics: Statics::default(),
        guess_activation: task_spec.guess_activation,
    };
    let spec = functions.spec(&task);
    let ts = functions.transcription_settings(mesh.scheme(), mesh.intervals);
    let model = functions.model().clone();
    let ocp = Ocp::new(spec, functions.clone()).map_err(|e| format!("{file}: {e}"))?;
    let transcription = Transcription::new(ocp, ts).map_err(|e| format!("{file}: {e}"))?;
    // Knots of the first guess: start, via postures, end.
    let mut knots = vec![(0.0, q_start.clone())];
    for (i, v) in study.first_guess.via.iter().enumerate() {
        let mut q = solve_posture(&model, &v.posture())
            .map_err(|e| format!("{file}: first_guess.via[{i}]: {e}"))?;
        if !planted.is_empty() {
            let c0 = sphere_centroid(&model, &q_start, &planted);
            let cv = sphere_centroid(&model, &q, &planted);
            place_centroid(&model, &mut q, &planted, [c0[0], cv[1]]);
        }
        knots.push((v.at, q));
    }
    knots.push((1.0, q_end.clone()));
    let rows = 2 * mesh.intervals + 1;
    let mut fractions = Vec::with_capacity(rows);
    let mut qs = Vec::with_capacity(rows);
    for r in 0..rows {
        let f = r as f64 / (rows - 1) as f64;
        let k = knots
            .iter()
            .rposition(|(a, _)| *a <= f)
            .unwrap_or(0)
            .min(knots.len() - 2);
        let (fa, qa) = &knots[k];
        let (fb, qb) = &knots[k + 1];
        let s = ((f - fa) / (fb - fa)).clamp(0.0, 1.0);
        qs.extend(planted_interpolation(&model, qa, qb, &planted, &[s]));
        fractions.push(f);
    }
    let times: Vec<f64> = fractions.iter().map(|f| f * dguess).collect();
    let guess = functions.guess(&task, &times, &qs);
    let settings = study.solver.settings();
    Ok(Prepared {
        parameters: parameters.to_vec(),
        study,
        model,
        task,
        transcription,
        guess,
        settings,
    })
}

impl Prepared {
    /// Solves from the first guess, or from `start` (e.g. a neighbouring problem's
    /// trajectory; primal only).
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

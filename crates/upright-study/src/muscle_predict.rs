//! A study with a `[muscles]` section turned into a solvable muscle-driven prediction:
//! parameters applied, muscles converted and changed, end values and bounds read,
//! problem transcribed, first guess built.

use crate::muscle_driven::{MuscleDriven, MuscleTask};
use crate::muscle_goals::MuscleGoal;
use crate::prepare_common::{coordinate_bound, solve_from_guess, with_parameters};
use crate::static_posture::{PostureSolution, StaticPosture};
use crate::study::{Constraint, Goal, Study};
use upright_model::{read_file, Model, ReadOptions};
use upright_ocp::{
    Bounds, MidpointControls, Ocp, Progress, Solution, SolverSettings, Trajectory, Transcription,
    TranscriptionSettings,
};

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
    pub task: MuscleTask,
    /// The transcribed problem.
    pub transcription: Transcription<MuscleDriven>,
    /// The first guess.
    pub guess: Trajectory,
    /// Solver settings.
    pub settings: SolverSettings,
    /// The static postures solved for end conditions (`task.initial` / `task.final`).
    pub statics: Vec<(String, PostureSolution)>,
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
    let mut coordinate_bounds: Vec<Bounds> = model
        .dofs()
        .iter()
        .map(|&c| Bounds::new(model.coordinates[c].range[0], model.coordinates[c].range[1]))
        .collect();
    let mut static_ends = (false, false);
    let mut rest = (false, false);
    for (i, c) in study.constraints.iter().enumerate() {
        let key = format!("{file}: constraints[{i}]");
        match c {
            Constraint::ContactForce { .. } => {
                return Err(format!(
                    "{key}: contact-force constraints are not supported in a muscle-driven prediction yet; accepted: coordinate-bounds, static-tendon-forces, activation-rest"
                ))
            }
            Constraint::CoordinateBounds {
                coordinate,
                min,
                max,
            } => {
                let so_far = coordinate_bounds.clone();
                let (d, b) = coordinate_bound(
                    &model,
                    coordinate,
                    (min.as_ref(), max.as_ref()),
                    &|d| so_far[d],
                    &key,
                )?;
                coordinate_bounds[d] = b;
            }
            Constraint::StaticTendonForces { at } => {
                static_ends.0 |= at.start();
                static_ends.1 |= at.end();
            }
            Constraint::ActivationRest { at } => {
                rest.0 |= at.start();
                rest.1 |= at.end();
            }
        }
    }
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
    let mut goals = Vec::new();
    let mut goal_factors = Vec::new();
    for (i, g) in study.goals.iter().enumerate() {
        let goal = match g {
            Goal::ControlEffort {
                exponent, weights, ..
            } => {
                let named: Vec<(String, f64)> =
                    weights.iter().map(|(k, v)| (k.clone(), *v)).collect();
                MuscleGoal::ControlEffort(
                    MuscleDriven::effort(&model, &named, *exponent)
                        .map_err(|e| format!("{file}: goals[{i}]: {e}"))?,
                )
            }
            Goal::SquaredAccelerations { .. } => MuscleGoal::SquaredAccelerations,
            Goal::SquaredActivations { .. } => MuscleGoal::SquaredActivations,
            Goal::SquaredTendonForces { .. } => MuscleGoal::SquaredTendonForces,
            Goal::ComBaseOfSupport {
                base_of_support: [a, b],
                ..
            } => MuscleGoal::ComBaseOfSupport {
                target_x: 0.5 * (a + b),
            },
            Goal::SquaredTendonForceDerivatives { .. } => MuscleGoal::SquaredTendonForceDerivatives,
        };
        if goals.iter().any(|o: &MuscleGoal| o.name() == goal.name()) {
            return Err(format!(
                "{file}: goals[{i}]: a second `{}` goal; give each goal type once",
                g.type_name()
            ));
        }
        goals.push(goal);
        goal_factors.push(g.factor());
    }
    let functions = MuscleDriven::new(model.clone(), muscles.clone(), goals)
        .map_err(|e| format!("{file}: {e}"))?
        .with_activation_rest(rest.0, rest.1);
    if (static_ends.0 || static_ends.1) && functions.compliant().is_empty() {
        return Err(format!(
            "{file}: a static-tendon-forces constraint needs compliant tendons; accepted: muscles.tendon = \"implicit\""
        ));
    }
    let mut statics = Vec::new();
    let mut static_forces = |q: &[f64], what: &str| -> Result<Vec<f64>, String> {
        let sp = StaticPosture::new(model.clone(), muscles.clone(), q.to_vec())
            .map_err(|e| format!("{file}: {e}"))?;
        let sol = sp.solve(&study.solver.settings()).map_err(|e| {
            format!("{file}: static posture at `{what}` (static-tendon-forces): {e}")
        })?;
        if !sol.converged {
            return Err(format!(
                "{file}: static posture at `{what}` (static-tendon-forces) did not converge: {}; the muscles may be unable to hold that posture",
                sol.status
            ));
        }
        let f = functions
            .compliant()
            .iter()
            .map(|&k| sol.normalized_tendon_forces[k])
            .collect();
        statics.push((what.to_string(), sol));
        Ok(f)
    };
    let tendon_forces_start = match static_ends.0 {
        true => Some(static_forces(&q_start, "task.initial")?),
        false => None,
    };
    let tendon_forces_end = match static_ends.1 {
        true => Some(static_forces(&q_end, "task.final")?),
        false => None,
    };
    let (dmin, dmax, dguess) = task_spec
        .duration
        .range()
        .map_err(|e| format!("{file}: {e}"))?;
    let task = MuscleTask {
        duration: (dmin, dmax),
        q_start: q_start.clone(),
        q_end: q_end.clone(),
        coordinate_bounds,
        max_acceleration: task_spec.max_acceleration,
        goal_factors,
        tendon_forces_start,
        tendon_forces_end,
    };
    let ocp_spec = functions.spec(&task);
    let mut ts = TranscriptionSettings::new(mesh.scheme(), mesh.intervals);
    ts.midpoint_controls = MidpointControls::Interpolated;
    ts.path_constraints_at_midpoints = true;
    // Each muscle's states couple only with its own controls and the coordinates: keep
    // the NLP's Jacobian and Hessian as sparse as the functions are.
    ts.sparse_local_patterns = true;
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
    // Activations of the first guess: the static postures' where they were solved
    // (linear between the two, or constant from one), else `task.guess_activation`.
    let nm = model.muscles.len();
    let start_act = statics.iter().find(|(w, _)| w == "task.initial");
    let end_act = statics.iter().find(|(w, _)| w == "task.final");
    let (a0, a1) = match (start_act, end_act) {
        (Some((_, s)), Some((_, e))) => (s.activations.clone(), e.activations.clone()),
        (Some((_, s)), None) => (s.activations.clone(), s.activations.clone()),
        (None, Some((_, e))) => (e.activations.clone(), e.activations.clone()),
        (None, None) => (vec![ga; nm], vec![ga; nm]),
    };
    let acts: Vec<Vec<f64>> = (0..rows)
        .map(|r| {
            let f = r as f64 / (rows - 1) as f64;
            a0.iter().zip(&a1).map(|(a, b)| a + (b - a) * f).collect()
        })
        .collect();
    let guess = functions.guess(&times, &qs, &acts);
    let settings = study.solver.settings();
    Ok(MusclePrepared {
        parameters: parameters.to_vec(),
        study,
        model,
        functions,
        task,
        transcription,
        guess,
        settings,
        statics,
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

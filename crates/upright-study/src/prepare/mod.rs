//! A study turned into a solvable prediction, one pipeline for every formulation: the
//! parameters applied, the study checked completely (values, and every goal and
//! constraint against the formulation) before anything is simulated, the model read and
//! changed, the formulation bound (names resolved against the model), the end postures
//! found, the problem transcribed and the first guess built.
//!
//! The formulation is chosen here, once: a study with a `[muscles]` section is
//! muscle-driven, any other torque-driven. Everything after that goes through
//! [`upright_problem::Formulation`].

mod ends;
mod path;
mod template;

use crate::output::Side;
use crate::study::{Strategy, Study};
use std::path::Path;
use upright_model::{read_file, Model, ReadOptions};
use upright_ocp::{NlpStart, Ocp, Progress, Solution, SolverSettings, Trajectory, Transcription};
use upright_problem::formulation::muscle::MuscleDriven;
use upright_problem::formulation::torque::TorqueDriven;
use upright_problem::{AnyFormulation, Formulation, FormulationKind, Requests, Task};

/// Everything needed to solve one prediction and write its results; `Sync`, so that
/// several solves (from different starts) may share it.
#[derive(Debug)]
pub struct Prepared {
    /// The study with its parameters applied.
    pub study: Study,
    /// The parameters applied (name, SI value), in order.
    pub parameters: Vec<(String, f64)>,
    /// The task handed to the formulation (postures, bounds, static postures).
    pub task: Task,
    /// The transcribed problem (its functions are the formulation).
    pub transcription: Transcription<AnyFormulation>,
    /// The first guess.
    pub guess: Trajectory,
    /// Solver settings.
    pub settings: SolverSettings,
    /// The spheres (indices into the model's spheres) a first guess keeps on the floor.
    pub planted: Vec<usize>,
    /// The times and coordinates the first guess passes through (the via path).
    pub guess_path: (Vec<f64>, Vec<Vec<f64>>),
    /// The coordinates of the `template` strategy's path on the same times, when the
    /// search has a template start.
    pub template_path: Option<Vec<Vec<f64>>>,
    /// The postures the set-up found by simulation, for [`prepare_reusing`].
    found: Found,
    /// Whether those postures were taken from another problem ([`prepare_reusing`])
    /// instead of simulated.
    pub reused_postures: bool,
}

/// The postures a set-up finds by simulation (free fall or static solves): the ends and
/// the knots of the first guesses. They depend on the study's model, postures, task and
/// first guess, not on its mesh or solver settings.
#[derive(Debug, Clone)]
struct Found {
    q_start: Vec<f64>,
    q_end: Vec<f64>,
    knots: Vec<(f64, Vec<f64>)>,
    template_knots: Option<Vec<(f64, Vec<f64>)>>,
}

/// `study` with `parameters` (name, SI value) applied, and its file name for messages.
fn with_parameters(study: &Study, parameters: &[(String, f64)]) -> Result<(String, Study), String> {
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
fn dof(model: &Model, name: &str, key: &str) -> Result<usize, String> {
    model.dof_index(name).ok_or_else(|| {
        format!(
            "{key}: model `{}` has no coordinate `{name}`; it has: {}",
            model.name,
            model.dof_names().join(", ")
        )
    })
}

/// The spheres a first guess keeps planted: `task.planted`, or the spheres of the
/// contact-force constraints. Messages start with `file`.
fn planted_spheres(
    model: &Model,
    named: &[String],
    requests: &Requests,
    file: &str,
) -> Result<Vec<usize>, String> {
    let (names, where_): (Vec<String>, &str) = if named.is_empty() {
        let n = requests
            .sphere_forces
            .iter()
            .map(|(n, _)| n.clone())
            .collect();
        (n, "constraints (contact-force spheres)")
    } else {
        (named.to_vec(), "task.planted")
    };
    let known: Vec<&str> = model.spheres.iter().map(|s| s.name.as_str()).collect();
    names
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
        .collect()
}

/// Applies `parameters` to `study` and builds the problem; every message names the study
/// file and what is wrong.
pub fn prepare(study: &Study, parameters: &[(String, f64)]) -> Result<Prepared, String> {
    prepare_with(study, parameters, None)
}

/// The problem of `study` (no parameters to apply) with the postures `from` found by
/// simulation, when `study` differs from `from`'s study only in its mesh, solver or
/// search settings (a search's own problems for each start, its coarse mesh); otherwise
/// the same as [`prepare`]. The postures are deterministic, so the result is the same
/// bit for bit as [`prepare`]'s, without simulating them again.
pub fn prepare_reusing(study: &Study, from: &Prepared) -> Result<Prepared, String> {
    let mut same = study.clone();
    same.mesh.clone_from(&from.study.mesh);
    same.solver.clone_from(&from.study.solver);
    same.search.clone_from(&from.study.search);
    let strategies_match = study.search.strategies.contains(&Strategy::Template)
        == from.found.template_knots.is_some();
    let reuse = (same == from.study && strategies_match).then_some(&from.found);
    prepare_with(study, &[], reuse)
}

fn prepare_with(
    study: &Study,
    parameters: &[(String, f64)],
    reuse: Option<&Found>,
) -> Result<Prepared, String> {
    let (file, study) = with_parameters(study, parameters)?;
    let checked = study.check_prediction()?;
    let (task_spec, mesh) = (checked.task.clone(), checked.mesh.clone());
    let mut model =
        read_file(study.model_path(), ReadOptions::default()).map_err(|e| e.to_string())?;
    if let Some(p) = &study.prosthesis {
        p.apply(&mut model).map_err(|e| format!("{file}: {e}"))?;
    }
    let requests =
        Requests::gather(&model, &study.constraints).map_err(|e| format!("{file}: {e}"))?;
    let formulation = match &study.muscles {
        None => {
            TorqueDriven::new(model.clone(), &requests, &study.goals).map(AnyFormulation::Torque)
        }
        Some(spec) => {
            let muscles = spec.apply(&model).map_err(|e| format!("{file}: {e}"))?;
            MuscleDriven::new(model.clone(), muscles, &requests, &study.goals)
                .map(AnyFormulation::Muscle)
        }
    }
    .map_err(|e| format!("{file}: {e}"))?;
    debug_assert_eq!(formulation.kind(), checked.kind);
    let (dmin, dmax, dguess) = task_spec
        .duration
        .range()
        .map_err(|e| format!("{file}: {e}"))?;
    for g in formulation.goals() {
        let Some(span) = g.time_span() else {
            continue;
        };
        let slack = 1e-9 * dmax.max(1.0);
        if span.from > slack || span.to < dmax - slack {
            return Err(format!(
                "{file}: goal `{}`: its reference {} covers t = {} to {} s of the motion, which runs from 0 to {dmax} s: accepted a reference covering the whole motion (`time_offset` shifts a reference whose motion starts later)",
                g.name(),
                span.source,
                span.from,
                span.to
            ));
        }
    }
    let free_at_end = task_spec
        .free_at_end
        .iter()
        .map(|n| dof(&model, n, &format!("{file}: task.free_at_end")))
        .collect::<Result<Vec<_>, _>>()?;
    let planted = planted_spheres(&model, &task_spec.planted, &requests, &file)?;
    let (q_start, q_end) = match reuse {
        Some(f) => (f.q_start.clone(), f.q_end.clone()),
        None => {
            let (q_start, mut q_end) = ends::end_postures(
                &study,
                &task_spec,
                &model,
                &requests.coordinate_bounds,
                &file,
            )?;
            ends::keep_feet_in_place(&model, &q_start, &mut q_end, &free_at_end, &planted);
            (q_start, q_end)
        }
    };
    let settings = study.solver.settings();
    // KKT matrices are written for the prediction's solve only, not the static postures'.
    let static_settings = upright_ocp::SolverSettings {
        kkt_dump: None,
        ..settings.clone()
    };
    let statics = formulation
        .statics(
            &q_start,
            &q_end,
            requests.static_tendon_forces,
            &static_settings,
        )
        .map_err(|e| format!("{file}: {e}"))?;
    let task = Task {
        duration: (dmin, dmax),
        q_start,
        q_end,
        free_at_end,
        coordinate_bounds: requests.coordinate_bounds.clone(),
        max_acceleration: task_spec.max_acceleration,
        statics,
        guess_activation: task_spec.guess_activation,
    };
    let spec = formulation.spec(&task);
    let ts = formulation.transcription_settings(mesh.scheme, mesh.intervals);
    let ocp = Ocp::new(spec, formulation).map_err(|e| format!("{file}: {e}"))?;
    let transcription = Transcription::new(ocp, ts).map_err(|e| format!("{file}: {e}"))?;
    // The via postures are found on the problem's own model (the torque-driven one with
    // its smooth friction law).
    let f = transcription.ocp().functions();
    let (knots, template_knots) = match reuse {
        Some(found) => (found.knots.clone(), found.template_knots.clone()),
        None => {
            let knots = path::knots(
                f.model(),
                &study.first_guess,
                &task.q_start,
                &task.q_end,
                &planted,
                &file,
            )?;
            let template_knots = match study.search.strategies.contains(&Strategy::Template) {
                false => None,
                true => Some(template::knots(
                    f.model(),
                    &study,
                    &task.q_start,
                    &task.q_end,
                    &planted,
                    &file,
                )?),
            };
            (knots, template_knots)
        }
    };
    let rows = 2 * mesh.intervals + 1;
    let (times, qs) = path::through_knots(f.model(), &knots, &planted, rows, dguess);
    let template_path = template_knots
        .as_ref()
        .map(|k| path::through_knots(f.model(), k, &planted, rows, dguess).1);
    let found = Found {
        q_start: task.q_start.clone(),
        q_end: task.q_end.clone(),
        knots,
        template_knots,
    };
    let mut guess = f.guess(&task, &times, &qs);
    let guess_path = (times, qs);
    if let Some(path) = &study.first_guess.file {
        let path = study.resolve(path);
        guess = read_guess(f, &path).map_err(|e| format!("{file}: first_guess.file: {e}"))?;
    }
    Ok(Prepared {
        parameters: parameters.to_vec(),
        study,
        task,
        transcription,
        guess,
        settings,
        planted,
        guess_path,
        template_path,
        found,
        reused_postures: reuse.is_some(),
    })
}

/// The trajectory in `path` in `f`'s variables.
fn read_guess(f: &AnyFormulation, path: &Path) -> Result<Trajectory, String> {
    match f {
        AnyFormulation::Torque(t) => crate::output::read_sto(path, t.model())
            .map(|traj| f.in_own_variables(&traj))
            .map_err(|e| e.to_string()),
        AnyFormulation::Muscle(m) => {
            crate::output::layout::read_muscle_sto(path, m.model(), m.compliant())
                .map_err(|e| e.to_string())
        }
    }
}

impl Prepared {
    /// The formulation (torque- or muscle-driven).
    pub fn formulation(&self) -> &AnyFormulation {
        self.transcription.ocp().functions()
    }

    /// The model as the problem uses it (prosthesis applied; the torque-driven problem's
    /// with its smooth friction law).
    pub fn model(&self) -> &Model {
        self.formulation().model()
    }

    /// The muscle-driven formulation, if the study is muscle-driven.
    pub fn muscle(&self) -> Option<&MuscleDriven> {
        self.formulation().muscle()
    }

    /// Which formulation the study uses.
    pub fn kind(&self) -> FormulationKind {
        self.formulation().kind()
    }

    /// The sides of the study's body (left/right when it names none).
    pub fn sides(&self) -> Vec<Side> {
        if self.study.sides.is_empty() {
            Side::left_right()
        } else {
            self.study
                .sides
                .iter()
                .map(|(label, suffix)| Side::new(label, suffix))
                .collect()
        }
    }

    /// The problem in one line: formulation, NLP size.
    pub fn describe(&self) -> String {
        format!(
            "{}, {} variables, {} constraints",
            self.formulation().describe(),
            self.transcription.num_variables(),
            self.transcription.num_constraints()
        )
    }

    /// A trajectory of this problem read from a MocoTrajectory file (upright's own
    /// `solution.sto`), to start a solve from.
    pub fn read_trajectory(&self, path: &Path) -> Result<Trajectory, String> {
        match self.formulation() {
            AnyFormulation::Torque(f) => {
                crate::output::read_sto(path, f.model()).map_err(|e| e.to_string())
            }
            AnyFormulation::Muscle(m) => {
                crate::output::layout::read_muscle_sto(path, m.model(), m.compliant())
                    .map_err(|e| e.to_string())
            }
        }
    }

    /// A first guess of this problem through coordinates `q[i]` at `times[i]`.
    pub fn guess_through(&self, times: &[f64], q: &[Vec<f64>]) -> Trajectory {
        self.formulation().guess(&self.task, times, q)
    }

    /// The coordinates of the straight path from the start to the end posture on the
    /// first guess's times (planted spheres kept in place).
    pub fn interpolation_path(&self) -> Vec<Vec<f64>> {
        let knots = [
            (0.0, self.task.q_start.clone()),
            (1.0, self.task.q_end.clone()),
        ];
        let (times, _) = &self.guess_path;
        let duration = times.last().copied().unwrap_or(0.0);
        path::through_knots(self.model(), &knots, &self.planted, times.len(), duration).1
    }

    /// Solves from `guess`, a trajectory in this problem's own variables.
    pub fn solve_guess(
        &self,
        guess: &Trajectory,
        progress: Option<Progress<'_>>,
    ) -> Result<Solution, String> {
        let t = &self.transcription;
        let x = t.initial_point(guess).map_err(|e| e.to_string())?;
        let start = NlpStart {
            x,
            multipliers: None,
        };
        let mut solution = t
            .solve_from(&start, &self.settings, progress, 0.0)
            .map_err(|e| e.to_string())?;
        let written = self.formulation().written(solution.reached());
        solution.replace_trajectory(written);
        Ok(solution)
    }

    /// Solves from the first guess, or from `start` (e.g. a neighbouring problem's
    /// trajectory, as results give it; primal only). The solution's trajectory is the
    /// written one ([`Formulation::written`]).
    pub fn solve(
        &self,
        start: Option<&Trajectory>,
        progress: Option<Progress<'_>>,
    ) -> Result<Solution, String> {
        match start {
            Some(s) => self.solve_guess(&self.formulation().in_own_variables(s), progress),
            None => self.solve_guess(&self.guess, progress),
        }
    }
}

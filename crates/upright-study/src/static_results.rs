//! The static posture of a muscle-driven study (`upright static`): the activations that
//! hold the task's start or end posture with the least `Σ a²` (see
//! [`crate::static_posture`]), as `static.json`.

use crate::prepare::prepare;
use crate::study::Study;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::Path;
use upright_model::coordinate::MotionType;
use upright_ocp::SolveStatus;
use upright_problem::static_posture::StaticPosture;
use upright_problem::Formulation;

/// Which end of the study's task to hold.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TaskEnd {
    /// `task.initial`.
    Start,
    /// `task.final`.
    End,
}

impl TaskEnd {
    /// `start` or `end`.
    pub fn name(self) -> &'static str {
        match self {
            TaskEnd::Start => "start",
            TaskEnd::End => "end",
        }
    }
}

/// One muscle at the static posture.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StaticMuscle {
    /// Activation.
    pub activation: f64,
    /// Tendon force over max isometric force.
    pub normalized_tendon_force: f64,
    /// Tendon force (N).
    pub tendon_force_n: f64,
}

/// The contents of `static.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StaticResult {
    /// The study file, as given.
    pub study_file: String,
    /// The model file.
    pub model_file: String,
    /// `start` (task.initial) or `end` (task.final).
    pub posture: String,
    /// Solver status (written `optimal`, ...).
    pub status: SolveStatus,
    /// Whether it converged.
    pub converged: bool,
    /// `Σ a²` over the muscles.
    pub sum_squared_activations: f64,
    /// Every generalised coordinate's value (rad or m).
    pub coordinates: BTreeMap<String, f64>,
    /// Rotational coordinates in degrees.
    pub coordinates_deg: BTreeMap<String, f64>,
    /// Per muscle: activation and tendon force.
    pub muscles: BTreeMap<String, StaticMuscle>,
    /// Muscle order of the model (the maps above are sorted by name).
    pub muscle_order: Vec<String>,
    /// Per coordinate: inverse dynamics at rest minus the muscles' moment (N·m or N).
    pub residuals: BTreeMap<String, f64>,
    /// The largest |residual|.
    pub max_abs_residual: f64,
}

impl StaticResult {
    /// Write `static.json` into `dir` (created).
    pub fn write(&self, dir: &Path) -> Result<(), String> {
        std::fs::create_dir_all(dir)
            .map_err(|e| format!("{}: cannot create: {e}", dir.display()))?;
        let path = dir.join("static.json");
        let text = serde_json::to_string_pretty(self).map_err(|e| e.to_string())?;
        std::fs::write(&path, text + "\n")
            .map_err(|e| format!("{}: cannot write: {e}", path.display()))
    }
}

/// Solves the static posture of `study` (which needs a `[muscles]` section) at `end` of
/// its task, with the study's muscles and solver settings.
pub fn solve_static(study: &Study, end: TaskEnd) -> Result<StaticResult, String> {
    let file = study.source.display().to_string();
    if study.muscles.is_none() {
        return Err(format!(
            "{file}: `upright static` needs a `[muscles]` section (the study has none); accepted: a muscle-driven study such as studies/squat_to_stand_compliant.toml"
        ));
    }
    let p = prepare(study, &[])?;
    let f = p.muscle().ok_or_else(|| {
        format!("{file}: `upright static` needs a muscle-driven study ([muscles] section)")
    })?;
    let q = match end {
        TaskEnd::Start => p.task.q_start.clone(),
        TaskEnd::End => p.task.q_end.clone(),
    };
    let muscles = f.muscles().to_vec();
    let problem = StaticPosture::new(f.model().clone(), muscles, q.clone())?;
    let s = problem.solve(&p.settings)?;
    let m = f.model();
    let names = m.dof_names();
    let mut coordinates = BTreeMap::new();
    let mut coordinates_deg = BTreeMap::new();
    for ((name, &c), v) in names.iter().zip(m.dofs()).zip(&q) {
        coordinates.insert(name.to_string(), *v);
        if m.coordinates[c].motion == MotionType::Rotational {
            coordinates_deg.insert(name.to_string(), v.to_degrees());
        }
    }
    let muscles = m
        .muscles
        .iter()
        .enumerate()
        .map(|(k, mu)| {
            (
                mu.name.clone(),
                StaticMuscle {
                    activation: s.activations[k],
                    normalized_tendon_force: s.normalized_tendon_forces[k],
                    tendon_force_n: s.tendon_forces[k],
                },
            )
        })
        .collect();
    let model_file = study.model_path();
    let model_file = std::fs::canonicalize(&model_file).unwrap_or(model_file);
    Ok(StaticResult {
        study_file: file,
        model_file: model_file.display().to_string(),
        posture: end.name().to_string(),
        status: s.status,
        converged: s.converged,
        sum_squared_activations: s.objective,
        coordinates,
        coordinates_deg,
        muscles,
        muscle_order: m.muscles.iter().map(|mu| mu.name.clone()).collect(),
        residuals: names
            .iter()
            .map(|n| n.to_string())
            .zip(s.residuals.iter().copied())
            .collect(),
        max_abs_residual: s.residuals.iter().fold(0.0, |a, r| a.max(r.abs())),
    })
}

//! Study files (TOML): what a person writes to describe a study.
//!
//! A study names its model, the sides of the body, the two end postures (each found by
//! the equilibrium method with the locked angles listed), and, for a prediction, the
//! task (duration, what may differ at the end), the mesh, the goals with their weights,
//! the constraints, model changes (a prosthesis), solver options, outputs and an optional
//! sweep. Unknown keys are errors naming the key and its line; bad values are errors
//! naming the key and what is accepted ([`Study::check`]).

mod first_guess;
mod mesh;
mod muscles;
mod posture;
mod prosthesis;
mod search;
mod solver;
mod sweep;
mod task;

pub use first_guess::{FirstGuess, ViaPosture};
pub use mesh::MeshSpec;
pub use muscles::{MuscleSpec, TendonChoice};
pub use posture::{solve_posture, Phase, PostureSpec, Postures};
pub use prosthesis::Prosthesis;
pub use search::{Search, Strategy, STRATEGIES};
pub use solver::SolverSpec;
use std::collections::BTreeMap;
pub use sweep::{Sweep, PARAMETERS};
pub use task::{Duration, Task};
pub use upright_problem::constraint::{AnyConstraint, Ends};
pub use upright_problem::goal::{goal_types, AnyGoal};
use upright_problem::FormulationKind;
pub use upright_problem::Quantity;

use serde::Deserialize;
use std::path::{Path, PathBuf};

/// Errors reading a study file.
#[derive(Debug, thiserror::Error)]
pub enum StudyError {
    /// The file cannot be read.
    #[error("{file}: cannot read: {message}")]
    Io {
        /// File.
        file: String,
        /// The system's message.
        message: String,
    },
    /// The TOML is malformed or has unknown keys or bad values (the message has the line).
    #[error("{file}: {message}")]
    Parse {
        /// File.
        file: String,
        /// What the parser said, with line and column.
        message: String,
    },
}

/// The outputs section.
#[derive(Debug, Clone, PartialEq, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct Outputs {
    /// Default output folder, relative to the working directory (used when `--out` is
    /// not given).
    pub directory: Option<PathBuf>,
}

/// What [`Study::check_prediction`] found: the sections a prediction needs, checked.
#[derive(Debug, Clone, Copy)]
pub struct Checked<'a> {
    /// The task.
    pub task: &'a Task,
    /// The mesh.
    pub mesh: &'a MeshSpec,
    /// The formulation.
    pub kind: FormulationKind,
}

/// A study file.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Study {
    /// Model file, relative to the study file.
    pub model: PathBuf,
    /// Sides of the body: label (e.g. `amputated`, `intact`, `affected`) → the suffix of
    /// that side's coordinate names (e.g. `_l`).
    #[serde(default)]
    pub sides: BTreeMap<String, String>,
    /// End postures found by the equilibrium method (torque-driven predictions; a
    /// muscle-driven one gives them in `[task.initial]` and `[task.final]`).
    pub postures: Option<Postures>,
    /// The muscle model of a muscle-driven prediction (its presence makes the
    /// prediction muscle-driven).
    pub muscles: Option<MuscleSpec>,
    /// The task (needed for a prediction).
    pub task: Option<Task>,
    /// The mesh (needed for a prediction).
    pub mesh: Option<MeshSpec>,
    /// Goals (needed for a prediction).
    #[serde(default)]
    pub goals: Vec<AnyGoal>,
    /// Constraints besides the end postures and zero end speeds.
    #[serde(default)]
    pub constraints: Vec<AnyConstraint>,
    /// A passive prosthetic joint's spring-damper.
    pub prosthesis: Option<Prosthesis>,
    /// Solver options.
    #[serde(default)]
    pub solver: SolverSpec,
    /// Outputs.
    #[serde(default)]
    pub outputs: Outputs,
    /// The first guess (intermediate postures).
    #[serde(default)]
    pub first_guess: FirstGuess,
    /// Parameter lists for `upright sweep`.
    #[serde(default)]
    pub sweep: Sweep,
    /// Starts of the search for the best optimum.
    #[serde(default)]
    pub search: Search,
    /// Where the file was read from (set by [`Study::read`]).
    #[serde(skip)]
    pub source: PathBuf,
}

impl Study {
    /// Reads and checks a study file.
    pub fn read(path: &Path) -> Result<Self, StudyError> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| StudyError::Io {
            file: file.clone(),
            message: e.to_string(),
        })?;
        let mut s = Self::parse(&text, &file)?;
        s.source = path.to_path_buf();
        // Files the goals name are relative to the study file, as the model is.
        let mut goals = std::mem::take(&mut s.goals);
        for g in &mut goals {
            g.resolve_paths(&|p| s.resolve(p));
        }
        s.goals = goals;
        Ok(s)
    }

    /// Parses study text; `file` names it in errors.
    pub fn parse(text: &str, file: &str) -> Result<Self, StudyError> {
        toml::from_str(text).map_err(|e| StudyError::Parse {
            file: file.to_string(),
            message: e.to_string(),
        })
    }

    /// The formulation the study asks for: muscle-driven with a `[muscles]` section,
    /// torque-driven without.
    pub fn formulation_kind(&self) -> FormulationKind {
        match &self.muscles {
            None => FormulationKind::Torque,
            Some(m) => FormulationKind::Muscle {
                compliant: m.tendon == TendonChoice::Implicit,
            },
        }
    }

    /// The task, mesh and formulation of a prediction, after checking every value and
    /// that the formulation takes every goal and constraint (nothing is read or simulated
    /// yet); the message names the file and key.
    pub fn check_prediction(&self) -> Result<Checked<'_>, String> {
        let file = self.source.display();
        let task = self.task.as_ref().ok_or_else(|| {
            format!("{file}: a prediction needs a [task] section (duration = <seconds>)")
        })?;
        let mesh = self.mesh.as_ref().ok_or_else(|| {
            format!("{file}: a prediction needs a [mesh] section (intervals = <n>)")
        })?;
        task.duration.range().map_err(|e| format!("{file}: {e}"))?;
        if mesh.intervals == 0 {
            return Err(format!("{file}: `mesh.intervals` must be at least 1"));
        }
        if !(task.max_acceleration.is_finite() && task.max_acceleration > 0.0) {
            return Err(format!(
                "{file}: `task.max_acceleration` = {} must be positive",
                task.max_acceleration
            ));
        }
        if self.goals.is_empty() {
            return Err(format!(
                "{file}: a prediction needs at least one [[goals]] entry (type = one of {})",
                goal_types()
            ));
        }
        for (i, g) in self.goals.iter().enumerate() {
            g.check(i).map_err(|e| format!("{file}: {e}"))?;
        }
        for (i, c) in self.constraints.iter().enumerate() {
            c.check(i).map_err(|e| format!("{file}: {e}"))?;
        }
        self.sweep.members().map_err(|e| format!("{file}: {e}"))?;
        self.first_guess
            .check()
            .map_err(|e| format!("{file}: {e}"))?;
        self.search.check().map_err(|e| format!("{file}: {e}"))?;
        let ga = task.guess_activation;
        if !(0.0..=1.0).contains(&ga) {
            return Err(format!(
                "{file}: `task.guess_activation` = {ga}: accepted a number in [0, 1]"
            ));
        }
        let kind = self.formulation_kind();
        if self.prosthesis.is_some() && kind != FormulationKind::Torque {
            return Err(format!(
                "{file}: [prosthesis] is not supported in a muscle-driven prediction yet"
            ));
        }
        kind.check_fit(&self.goals, &self.constraints)
            .map_err(|e| format!("{file}: {e}"))?;
        Ok(Checked { task, mesh, kind })
    }

    /// The end postures, or a message saying the study has none.
    pub fn postures(&self) -> Result<&Postures, String> {
        self.postures.as_ref().ok_or_else(|| {
            format!(
                "{}: this needs [postures.initial] and [postures.final] sections",
                self.source.display()
            )
        })
    }

    /// The model file, resolved against the study file's folder.
    pub fn model_path(&self) -> PathBuf {
        self.resolve(&self.model)
    }

    /// `path` as given in the study file: relative to the file's folder unless absolute.
    pub fn resolve(&self, path: &Path) -> PathBuf {
        match self.source.parent() {
            Some(dir) if path.is_relative() => dir.join(path),
            _ => path.to_path_buf(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const GOOD: &str = r#"
model = "../models/sts_amputee_left.osim"

[postures.initial]
contacts = ["seat", "ground"]
lock = { lumbar = "-35deg", hip_flexion_l = "60deg", knee_angle_l = -1.4835 }

[postures.final]
contacts = ["ground"]
lock = { lumbar = "-10deg" }
guess = { pelvis_tilt = "-3.76deg" }
method = "static"
"#;

    #[test]
    fn reads_postures_in_degrees_and_si() {
        let s = Study::parse(GOOD, "s.toml").unwrap();
        let init = s.postures.as_ref().unwrap().get(Phase::Initial);
        let locks = init.locks().unwrap();
        assert!(locks
            .iter()
            .any(|(k, v)| k == "lumbar" && (v + 35f64.to_radians()).abs() < 1e-15));
        assert!(locks
            .iter()
            .any(|(k, v)| k == "knee_angle_l" && *v == -1.4835));
        assert_eq!(
            s.postures.as_ref().unwrap().get(Phase::Final).method,
            Some(upright_sim::Method::Static)
        );
    }

    #[test]
    fn unknown_keys_and_bad_values_name_the_key_and_line() {
        let bad = GOOD.replace("contacts = [\"ground\"]", "contact = [\"ground\"]");
        let e = Study::parse(&bad, "s.toml").unwrap_err().to_string();
        assert!(e.contains("contact") && e.contains("line"), "{e}");
        let bad = GOOD.replace("\"-10deg\"", "\"-10 furlongs\"");
        let s = Study::parse(&bad, "s.toml").unwrap();
        let e = s
            .postures
            .as_ref()
            .unwrap()
            .get(Phase::Final)
            .locks()
            .unwrap_err();
        assert!(e.contains("lumbar") && e.contains("furlongs"), "{e}");
    }
}

//! `summary.json`: the machine-readable figures of a prediction (solver outcome,
//! objective breakdown, timings, peaks).

use super::error::{io, OutputError, Result};
use super::muscle_settings::MuscleSettings;
use super::peaks::{MotionFigures, SidePeaks};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::Path;
use upright_ocp::{Solution, SolveStatus};

/// Size of the nonlinear program.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct NlpSize {
    /// Variables.
    pub variables: usize,
    /// Constraints.
    pub constraints: usize,
}

/// One violated constraint or bound of the solve.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WorstViolation {
    /// What it is, with its name.
    pub description: String,
    /// Time of the point, if it has one (s).
    #[serde(with = "super::nullable::option")]
    pub time: Option<f64>,
    /// How much the bound is exceeded by.
    #[serde(with = "super::nullable")]
    pub amount: f64,
}

/// The contents of `summary.json`. Non-finite numbers are written as `null` (and read
/// back as NaN).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// How the solve ended (written `optimal`, `acceptable`, `infeasible-suspected`, ...).
    pub status: SolveStatus,
    /// Whether it converged (optimal or acceptable).
    pub converged: bool,
    /// Solver iterations.
    pub iterations: usize,
    /// Objective value.
    #[serde(with = "super::nullable")]
    pub objective: f64,
    /// Each goal's share of the objective: weight × value, by goal name.
    #[serde(with = "super::nullable::map")]
    pub goals: BTreeMap<String, f64>,
    /// Wall-clock time of the whole solve (s).
    #[serde(with = "super::nullable")]
    pub solve_seconds: f64,
    /// Size of the nonlinear program.
    pub nlp: NlpSize,
    /// Body weight: total mass × |g| (N).
    #[serde(with = "super::nullable")]
    pub body_weight_newtons: f64,
    /// When the seat lets go for good (s), `null` if it does not.
    #[serde(with = "super::nullable::option")]
    pub seat_off_time: Option<f64>,
    /// Peak figures by side label.
    pub peaks: BTreeMap<String, SidePeaks>,
    /// Static parameter values by name (may be empty).
    #[serde(with = "super::nullable::map")]
    pub parameters: BTreeMap<String, f64>,
    /// The worst violated constraints, largest first.
    pub worst_violations: Vec<WorstViolation>,
    /// How the result was made: files, solver, transcription, timings (absent in
    /// summaries written before it existed).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub run: Option<RunInfo>,
    /// Muscle-driven predictions: each muscle's activation dynamics (time constants and
    /// smoothing b) and tendon model as used (absent for torque-driven ones).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub muscles: Option<MuscleSettings>,
    /// Torque-driven predictions: the motion against published bands
    /// ([`super::plausibility`]; absent in summaries written before it existed).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub plausibility: Option<super::Plausibility>,
    /// Multi-start predictions: every start and which one was kept (absent for a single
    /// start).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub search: Option<super::SearchSummary>,
    /// Where the kept solution came from when not from the member's own starts (a sweep's
    /// polishing: `polished from <member>`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub origin: Option<String>,
}

/// How a result was made: what `upright report` shows besides the figures, and where it
/// finds the model to draw.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunInfo {
    /// The study file, as given.
    pub study_file: String,
    /// The model file, absolute when it could be resolved.
    pub model_file: String,
    /// Sides of the body: label → coordinate-name suffix, in the study's order.
    pub sides: Vec<(String, String)>,
    /// Solver backend (`ripopt`, `ipopt`).
    pub backend: String,
    /// The solver's own status text.
    pub backend_status: String,
    /// Transcription scheme.
    pub transcription: String,
    /// Mesh intervals.
    pub intervals: usize,
    /// Convergence tolerance.
    #[serde(with = "super::nullable")]
    pub tolerance: f64,
    /// Largest constraint violation reached.
    #[serde(with = "super::nullable")]
    pub max_violation: f64,
    /// Building the transcription and the first point (s).
    #[serde(with = "super::nullable")]
    pub setup_seconds: f64,
    /// Problem functions and their derivatives (s).
    #[serde(with = "super::nullable")]
    pub evaluation_seconds: f64,
    /// Inside the solver (s).
    #[serde(with = "super::nullable")]
    pub solver_seconds: f64,
}

impl Summary {
    /// The summary of `solution` and the figures of the motion it reached; the static
    /// parameters are named `parameter_names` (in the trajectory's order).
    pub fn new(solution: &Solution, parameter_names: &[String], figures: &MotionFigures) -> Self {
        Self {
            status: solution.status,
            converged: solution.converged(),
            iterations: solution.iterations,
            objective: solution.objective,
            goals: solution
                .terms
                .iter()
                .map(|t| (t.name.clone(), t.weighted))
                .collect(),
            solve_seconds: solution.timings.total_seconds,
            nlp: NlpSize {
                variables: solution.nlp_variables,
                constraints: solution.nlp_constraints,
            },
            body_weight_newtons: figures.body_weight_newtons,
            seat_off_time: figures.seat_off_time,
            peaks: figures.peaks.clone(),
            parameters: parameter_names
                .iter()
                .cloned()
                .zip(solution.reached().parameters.iter().copied())
                .collect(),
            worst_violations: solution
                .worst_violations
                .iter()
                .map(|v| WorstViolation {
                    description: v.description.clone(),
                    time: v.time,
                    amount: v.amount,
                })
                .collect(),
            run: None,
            muscles: None,
            plausibility: None,
            search: None,
            origin: None,
        }
    }

    /// Pretty-printed JSON.
    pub fn to_json(&self) -> String {
        // Serialising plain structs, string-keyed maps and numbers cannot fail.
        serde_json::to_string_pretty(self).unwrap_or_default()
    }

    /// Write the pretty JSON to `path`.
    pub fn write(&self, path: &Path) -> Result<()> {
        let mut text = self.to_json();
        text.push('\n');
        std::fs::write(path, text).map_err(io(path))
    }

    /// Parse a summary; `file` names it in messages.
    pub fn parse(text: &str, file: &str) -> Result<Self> {
        serde_json::from_str(text).map_err(|source| OutputError::Json {
            path: file.into(),
            source,
        })
    }

    /// Read a summary from `path`.
    pub fn read(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(io(path))?;
        Self::parse(&text, &path.display().to_string())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn example() -> Summary {
        let peaks = SidePeaks {
            hip_extension_moment: 95.5,
            knee_extension_moment: 110.0,
            ankle_plantarflexion_moment: 70.25,
            grf_vertical_peak_bw: 0.8,
            ankle_dorsiflexion_peak_deg: 14.3,
            hip_flexion_peak_deg: 91.7,
        };
        Summary {
            status: SolveStatus::Optimal,
            converged: true,
            iterations: 42,
            objective: 1.25,
            goals: [
                ("control_effort".to_string(), 1.0),
                ("squared_accelerations".to_string(), 0.25),
            ]
            .into_iter()
            .collect(),
            solve_seconds: 3.5,
            nlp: NlpSize {
                variables: 1000,
                constraints: 900,
            },
            body_weight_newtons: 608.0123,
            seat_off_time: None,
            peaks: [
                ("amputated".to_string(), peaks),
                ("intact".to_string(), peaks),
            ]
            .into_iter()
            .collect(),
            parameters: BTreeMap::new(),
            worst_violations: vec![WorstViolation {
                description: "residual of `lumbar`".into(),
                time: Some(0.3),
                amount: 1e-7,
            }],
            muscles: None,
            plausibility: None,
            search: None,
            origin: None,
            run: Some(RunInfo {
                study_file: "studies/s.toml".into(),
                model_file: "/m/model.osim".into(),
                sides: vec![("amputated".into(), "_l".into())],
                backend: "ripopt".into(),
                backend_status: "Optimal".into(),
                transcription: "hermite-simpson".into(),
                intervals: 10,
                tolerance: 1e-4,
                max_violation: 1e-9,
                setup_seconds: 0.1,
                evaluation_seconds: 1.0,
                solver_seconds: 2.0,
            }),
        }
    }

    #[test]
    fn reads_a_summary_without_run_information() {
        let mut s = example();
        s.run = None;
        let text = s.to_json();
        assert!(!text.contains("\"run\""));
        assert_eq!(Summary::parse(&text, "s.json").unwrap(), s);
    }

    #[test]
    fn json_round_trip_and_keys() {
        let s = example();
        let text = s.to_json();
        assert_eq!(Summary::parse(&text, "s.json").unwrap(), s);
        let v: serde_json::Value = serde_json::from_str(&text).unwrap();
        for k in [
            "status",
            "converged",
            "iterations",
            "objective",
            "goals",
            "solve_seconds",
            "nlp",
            "body_weight_newtons",
            "seat_off_time",
            "peaks",
            "parameters",
            "worst_violations",
        ] {
            assert!(v.get(k).is_some(), "{k}");
        }
        assert!(v["seat_off_time"].is_null());
        assert_eq!(v["nlp"]["variables"], 1000);
        assert_eq!(v["peaks"]["amputated"]["knee_extension_moment"], 110.0);
        assert_eq!(v["worst_violations"][0]["time"], 0.3);
        assert!(text.contains("\n  \"status\": \"optimal\""));
    }

    #[test]
    fn non_finite_numbers_become_null() {
        let mut s = example();
        s.objective = f64::NAN;
        s.seat_off_time = Some(0.7);
        s.goals.insert("broken".into(), f64::INFINITY);
        let text = s.to_json();
        let v: serde_json::Value = serde_json::from_str(&text).unwrap();
        assert!(v["objective"].is_null() && v["goals"]["broken"].is_null());
        let back = Summary::parse(&text, "s.json").unwrap();
        assert!(back.objective.is_nan() && back.goals["broken"].is_nan());
        assert_eq!(back.seat_off_time, Some(0.7));
    }

    /// From a real (small) solve: the seed's eq. 5.4 problem at N = 10.
    #[test]
    fn from_a_solution() {
        use upright_ocp::problems::ioc_lower;
        use upright_ocp::{Ocp, Scheme, SolverSettings, Transcription, TranscriptionSettings};
        let ocp = Ocp::new(
            ioc_lower::spec(ioc_lower::TRUE_WEIGHTS),
            ioc_lower::IocLower,
        )
        .unwrap();
        let t = Transcription::new(ocp, TranscriptionSettings::new(Scheme::HermiteSimpson, 10))
            .unwrap();
        let sol = t
            .solve(&ioc_lower::guess(), &SolverSettings::default())
            .unwrap();
        let figures = MotionFigures {
            body_weight_newtons: 600.0,
            seat_off_time: Some(0.4),
            peaks: example().peaks,
        };
        let s = Summary::new(&sol, &[], &figures);
        assert_eq!(s.status, SolveStatus::Optimal);
        assert!(s.converged);
        assert_eq!(s.iterations, sol.iterations);
        assert_eq!(s.nlp.variables, sol.nlp_variables);
        let goals: f64 = s.goals.values().sum();
        assert!((goals - s.objective).abs() < 1e-9 * (1.0 + s.objective.abs()));
        assert_eq!(s.goals.len(), ioc_lower::TERMS.len());
        assert!(s.parameters.is_empty());
        assert_eq!(s.peaks.len(), 2);
        assert_eq!(Summary::parse(&s.to_json(), "s.json").unwrap(), s);
    }

    #[test]
    fn file_round_trip_and_errors() {
        let dir = std::env::temp_dir().join(format!("upright-summary-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("summary.json");
        example().write(&path).unwrap();
        assert_eq!(Summary::read(&path).unwrap(), example());
        let e = Summary::parse("{\"status\": 1}", "bad.json")
            .err()
            .map(|e| e.to_string());
        assert!(e.is_some_and(|e| e.starts_with("bad.json: ")));
        assert!(matches!(
            Summary::read(&dir.join("missing.json")),
            Err(OutputError::Io { .. })
        ));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

//! The lower level of the squat-to-stand IOC: one eq.-5.6 prediction per weight vector,
//! scored against the measured joint angles.
//!
//! The loss (the seed's eq. 5.8 as implemented here, in the form of its eq. 5.3): the
//! mean over the joint angles of the root-mean-square difference between prediction and
//! measurement over normalised time (101 points from the motion's start to its end),
//! each divided by the measured angle's range.

use super::data::{normalised, record, rms_per_coordinate, Measured, Recording};
use super::study::SquatIocStudy;
use crate::muscle_driven::{MuscleDriven, MuscleTask};
use crate::muscle_predict::prepare_muscle;
use crate::study::Study;
use upright_ioc::bilevel::{LowerLevel, LowerOutcome};
use upright_ioc::general::LowerStart;
use upright_ocp::{
    NlpStart, Ocp, Parallelism, Solution, SolverSettings, Trajectory, Transcription,
    TranscriptionSettings,
};

/// Points of normalised time the loss compares.
pub const POINTS: usize = 101;

/// The squat-to-stand lower level with its synthetic measurements.
#[derive(Debug, Clone)]
pub struct SquatCase {
    functions: MuscleDriven,
    task: MuscleTask,
    transcription: TranscriptionSettings,
    solver: SolverSettings,
    guess: Trajectory,
    start: LowerStart,
    /// Goal names and scales, in weight order.
    goals: Vec<(String, f64)>,
    /// The weights that made the measurements.
    truth: Vec<f64>,
    /// The processed measurements (noise included).
    measured: Measured,
    /// The truth's own motion in normalised time (no noise, no processing).
    clean: Vec<Vec<f64>>,
    /// Each measured angle's range (rad).
    range: Vec<f64>,
}

/// The coordinates and speeds of a trajectory's rows.
fn coordinates(t: &Trajectory, n: usize) -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
    let q = t.states.iter().map(|x| x[..n].to_vec()).collect();
    let u = t.states.iter().map(|x| x[n..2 * n].to_vec()).collect();
    (q, u)
}

impl SquatCase {
    /// Builds the lower level of `s`: reads its lower-level study, solves it with the
    /// truth weights, records and processes the synthetic trials. Messages name the file.
    pub fn new(s: &SquatIocStudy) -> Result<Self, String> {
        let path = s.lower_study_path();
        let mut study = Study::read(&path).map_err(|e| e.to_string())?;
        if let Some(n) = s.lower.intervals {
            if let Some(m) = study.mesh.as_mut() {
                m.intervals = n;
            }
        }
        let file = s.source.display();
        if study.goals.len() != s.truth.weights.len() {
            return Err(format!(
                "{file}: truth.weights has {} values but the lower-level study {} has {} goals ({})",
                s.truth.weights.len(),
                path.display(),
                study.goals.len(),
                study.goals.iter().map(|g| g.name()).collect::<Vec<_>>().join(", ")
            ));
        }
        let p = prepare_muscle(&study, &[])?;
        let mut ts = p.transcription.settings().clone();
        // The solves of a batch already run on every core: one solve keeps to its thread.
        ts.parallel = Parallelism::Never;
        let mut solver = p.settings.clone();
        solver.max_iterations = s.lower.max_iterations;
        solver.max_wall_seconds = s.lower.max_seconds;
        let goals = study
            .goals
            .iter()
            .map(|g| (g.name().to_string(), g.scale()))
            .collect();
        let mut case = Self {
            functions: p.functions.clone(),
            task: p.task.clone(),
            transcription: ts,
            solver,
            guess: p.guess.clone(),
            start: s.lower.start,
            goals,
            truth: s.truth.weights.clone(),
            measured: Measured {
                names: Vec::new(),
                angles: Vec::new(),
            },
            clean: Vec::new(),
            range: Vec::new(),
        };
        let sol = case
            .predict(&s.truth.weights, None)
            .map_err(|e| format!("{file}: ground truth: {e}"))?;
        let tr = sol.trajectory().ok_or_else(|| {
            format!(
                "{file}: the ground-truth solve with weights {:?} did not converge ({})",
                s.truth.weights, sol.status
            )
        })?;
        let n = p.model.ndof();
        let (q, u) = coordinates(tr, n);
        let names: Vec<String> = p.model.dof_names().iter().map(|s| s.to_string()).collect();
        let t = &s.truth;
        let r = Recording {
            noise: t.noise_deg.to_radians(),
            seed: t.noise_seed,
            trials: t.trials,
            rate_hz: t.rate_hz,
            rest_s: t.rest_s,
            cutoff_hz: t.cutoff_hz,
            points: POINTS,
        };
        case.measured =
            record(&names, &tr.times, &q, &u, &r).map_err(|e| format!("{file}: {e}"))?;
        case.clean = normalised(&tr.times, &q, &u, POINTS);
        case.range = case
            .measured
            .angles
            .iter()
            .map(|c| {
                let (lo, hi) = c
                    .iter()
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                        (a.min(v), b.max(v))
                    });
                (hi - lo).max(1e-9)
            })
            .collect();
        Ok(case)
    }

    /// The weights that made the measurements.
    pub fn truth(&self) -> &[f64] {
        &self.truth
    }

    /// The goal names, in weight order.
    pub fn goal_names(&self) -> Vec<String> {
        self.goals.iter().map(|(n, _)| n.clone()).collect()
    }

    /// The coordinate names, in angle order.
    pub fn coordinate_names(&self) -> &[String] {
        &self.measured.names
    }

    /// Solves the lower level with `weights` from `warm` (primal and dual) or from the
    /// study's first guess.
    pub fn predict(&self, weights: &[f64], warm: Option<&NlpStart>) -> Result<Solution, String> {
        let mut task = self.task.clone();
        task.goal_factors = weights
            .iter()
            .zip(&self.goals)
            .map(|(w, (_, s))| w * s)
            .collect();
        let spec = self.functions.spec(&task);
        let ocp = Ocp::new(spec, self.functions.clone()).map_err(|e| e.to_string())?;
        let t = Transcription::new(ocp, self.transcription.clone()).map_err(|e| e.to_string())?;
        match warm {
            Some(w) => t.solve_from(w, &self.solver, None, 0.0),
            None => t.solve(&self.guess, &self.solver),
        }
        .map_err(|e| e.to_string())
    }

    /// A trajectory's joint angles in normalised time.
    pub fn angles(&self, tr: &Trajectory) -> Vec<Vec<f64>> {
        let (q, u) = coordinates(tr, self.measured.names.len());
        normalised(&tr.times, &q, &u, POINTS)
    }

    /// The upper-level loss of a trajectory.
    pub fn loss(&self, tr: &Trajectory) -> f64 {
        let rms = rms_per_coordinate(&self.angles(tr), &self.measured.angles);
        rms.iter().zip(&self.range).map(|(r, w)| r / w).sum::<f64>() / rms.len().max(1) as f64
    }

    /// Joint-angle RMSE (degrees) of a trajectory against the measurements and against
    /// the truth's own motion.
    pub fn rmse_deg(&self, tr: &Trajectory) -> (Vec<f64>, Vec<f64>) {
        let a = self.angles(tr);
        let deg = |v: Vec<f64>| v.into_iter().map(f64::to_degrees).collect();
        (
            deg(rms_per_coordinate(&a, &self.measured.angles)),
            deg(rms_per_coordinate(&a, &self.clean)),
        )
    }

    /// The prediction's joint angles at `weights` (solved from the study's first guess,
    /// as the upper level does) minus the truth's own motion, in degrees, at every
    /// normalised-time point of every joint, divided by `√(points · joints)` so that its
    /// norm is the RMS over all of them; for [`upright_ioc::identifiability`].
    pub fn residual_deg(&self, weights: &[f64]) -> Result<Vec<f64>, String> {
        let s = self.predict(weights, None)?;
        let tr = s
            .trajectory()
            .ok_or_else(|| format!("the solve ended {}", s.status))?;
        let a = self.angles(tr);
        let m = (a.len() * POINTS).max(1) as f64;
        Ok(a.iter()
            .zip(&self.clean)
            .flat_map(|(p, c)| {
                p.iter()
                    .zip(c)
                    .map(|(x, y)| (x - y).to_degrees() / m.sqrt())
            })
            .collect())
    }

    /// The RMS (degrees) over all joints and points of the measurements against the
    /// truth's motion: the noise level in [`SquatCase::residual_deg`]'s units.
    pub fn noise_rms_deg(&self) -> f64 {
        let f = self.noise_floor_deg();
        (f.iter().map(|v| v * v).sum::<f64>() / f.len().max(1) as f64).sqrt()
    }

    /// The measurements' own RMSE (degrees) against the truth's motion: the noise floor.
    pub fn noise_floor_deg(&self) -> Vec<f64> {
        rms_per_coordinate(&self.measured.angles, &self.clean)
            .into_iter()
            .map(f64::to_degrees)
            .collect()
    }
}

impl LowerLevel for SquatCase {
    type Warm = NlpStart;

    fn num_weights(&self) -> usize {
        self.goals.len()
    }

    fn uses_warm_start(&self) -> bool {
        self.start == LowerStart::Nearest
    }

    /// From the nearest solution when there is one; a warm start that fails is tried
    /// again from the study's first guess (the iterations of both are counted).
    fn solve(&self, weights: &[f64], warm: Option<&NlpStart>) -> LowerOutcome<NlpStart> {
        let warm = warm.filter(|_| self.start == LowerStart::Nearest);
        let mut spent = 0;
        let mut result = self.predict(weights, warm);
        if warm.is_some() && !result.as_ref().is_ok_and(|s| s.converged()) {
            spent = result.as_ref().map_or(0, |s| s.iterations);
            result = self.predict(weights, None);
        }
        match result {
            Ok(s) => LowerOutcome {
                loss: s.trajectory().map(|tr| self.loss(tr)),
                status: s.status.name().to_string(),
                iterations: spent + s.iterations,
                warm: s.converged().then(|| s.warm_start().clone()),
            },
            Err(e) => LowerOutcome {
                loss: None,
                status: e.replace(',', ";"),
                iterations: 0,
                warm: None,
            },
        }
    }
}

//! The lower level of the squat-to-stand IOC: one eq.-5.6 prediction per weight vector,
//! scored against the measured signals.
//!
//! The loss (the seed's eq. 5.8 as implemented here, in the form of its eq. 5.3): for
//! each signal group, the mean over its signals of the root-mean-square difference
//! between prediction and measurement over normalised time (101 points from the motion's
//! start to its end), each divided by a range (an angle's own measured range; for the
//! activations, the largest measured range among the muscles); then the mean of the
//! groups weighted by the study's `[loss]` weights. The groups are the joint angles (the
//! seed's loss) and, when weighted, the muscle activations against synthetic EMG
//! envelopes.

use super::data::{
    normalised, normalised_linear, record, record_signals, rms_per_coordinate, sample_linear,
    Noise, Recording,
};
use super::study::SquatIocStudy;
use crate::prepare::prepare;
use crate::study::Study;
use std::sync::{Arc, OnceLock};
use upright_ioc::bilevel::{LowerLevel, LowerOutcome, LowerStatus};
use upright_ioc::general::LowerStart;
use upright_ocp::{
    NlpStart, Ocp, Parallelism, Solution, SolverSettings, Trajectory, Transcription,
    TranscriptionSettings,
};
use upright_problem::formulation::muscle::MuscleDriven;
use upright_problem::{Formulation, Task};

/// Points of normalised time the loss compares.
pub const POINTS: usize = 101;

/// The eq.-5.6 prediction for any weights.
#[derive(Debug, Clone)]
struct Predictor {
    functions: MuscleDriven,
    task: Task,
    transcription: TranscriptionSettings,
    solver: SolverSettings,
    guess: Trajectory,
    /// Goal names, in weight order.
    goals: Vec<String>,
    /// Coordinates of the model.
    ndof: usize,
    /// The problem, transcribed and probed once at the first prediction; every
    /// prediction solves a copy with its own weights ([`Transcription::with_weights`]).
    problem: OnceLock<Result<Arc<Transcription<MuscleDriven>>, String>>,
}

impl Predictor {
    fn predict(&self, weights: &[f64], warm: Option<&NlpStart>) -> Result<Solution, String> {
        let factors: Vec<f64> = weights
            .iter()
            .zip(self.functions.goals())
            .map(|(&w, g)| g.factor_with(w))
            .collect();
        let t = self
            .problem
            .get_or_init(|| {
                let spec = self.functions.spec(&self.task);
                let ocp = Ocp::new(spec, self.functions.clone()).map_err(|e| e.to_string())?;
                Transcription::new(ocp, self.transcription.clone())
                    .map(Arc::new)
                    .map_err(|e| e.to_string())
            })
            .as_ref()
            .map_err(Clone::clone)?
            .with_weights(&factors, &[])
            .map_err(|e| e.to_string())?;
        match warm {
            Some(w) => t.solve_from(w, &self.solver, None, 0.0),
            None => t.solve(&self.guess, &self.solver),
        }
        .map_err(|e| e.to_string())
    }
}

/// The signals a loss group compares.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    /// Joint angles (rad).
    Angles,
    /// Muscle activations (0-1).
    Activations,
}

/// One group of measured signals in normalised time: `[signal][point]`.
#[derive(Debug, Clone)]
struct Group {
    kind: Kind,
    names: Vec<String>,
    /// The processed measurements (noise included).
    measured: Vec<Vec<f64>>,
    /// The truth's own signals (no noise, no processing).
    clean: Vec<Vec<f64>>,
    /// Each measured signal's range.
    range: Vec<f64>,
    /// The group's share of the loss (the `[loss]` weights divided by their sum).
    share: f64,
}

impl Group {
    /// The range of an angle is its own; activations share the largest range of the
    /// muscles, so that a muscle that hardly varies does not weigh as much as one that
    /// drives the motion.
    fn new(
        kind: Kind,
        names: Vec<String>,
        measured: Vec<Vec<f64>>,
        clean: Vec<Vec<f64>>,
        share: f64,
    ) -> Self {
        let mut range: Vec<f64> = measured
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
        if kind == Kind::Activations {
            let widest = range.iter().copied().fold(1e-9, f64::max);
            range.iter_mut().for_each(|r| *r = widest);
        }
        Self {
            kind,
            names,
            measured,
            clean,
            range,
            share,
        }
    }

    /// The mean over the group's signals of RMS / range between `a` and the measurements.
    fn loss(&self, a: &[Vec<f64>]) -> f64 {
        let rms = rms_per_coordinate(a, &self.measured);
        rms.iter().zip(&self.range).map(|(r, w)| r / w).sum::<f64>() / rms.len().max(1) as f64
    }

    /// `a - reference` per signal and point, divided by the range and scaled so that the
    /// squared norm is the group's share of the mean squared normalised difference.
    fn residual(&self, a: &[Vec<f64>], reference: &[Vec<f64>]) -> Vec<f64> {
        let scale = (self.share / (self.names.len() * POINTS).max(1) as f64).sqrt();
        a.iter()
            .zip(reference)
            .zip(&self.range)
            .flat_map(|((p, c), r)| p.iter().zip(c).map(move |(x, y)| (x - y) / r * scale))
            .collect()
    }
}

/// The squat-to-stand lower level with its synthetic measurements.
#[derive(Debug, Clone)]
pub struct SquatCase {
    predictor: Predictor,
    start: LowerStart,
    /// The weights that made the measurements.
    truth: Vec<f64>,
    /// The measured signal groups: the angles first, then the activations if compared.
    groups: Vec<Group>,
}

/// The coordinates and speeds of a trajectory's rows.
fn coordinates(t: &Trajectory, n: usize) -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
    let q = t.states.iter().map(|x| x[..n].to_vec()).collect();
    let u = t.states.iter().map(|x| x[n..2 * n].to_vec()).collect();
    (q, u)
}

/// The activations of a trajectory's rows (after the coordinates and speeds).
fn activations(t: &Trajectory, n: usize, muscles: usize) -> Vec<Vec<f64>> {
    t.states
        .iter()
        .map(|x| x[2 * n..2 * n + muscles].to_vec())
        .collect()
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
        let p = prepare(&study, &[])?;
        let functions = p
            .muscle()
            .ok_or_else(|| {
                format!(
                    "{file}: the lower-level study {} must be muscle-driven ([muscles] section)",
                    path.display()
                )
            })?
            .clone();
        let mut ts = p.transcription.settings().clone();
        // The solves of a batch already run on every core: one solve keeps to its thread.
        ts.parallel = Parallelism::Never;
        let mut solver = p.settings.clone();
        solver.max_iterations = s.lower.max_iterations;
        solver.max_wall_seconds = s.lower.max_seconds;
        let n = p.model().ndof();
        let predictor = Predictor {
            functions,
            task: p.task.clone(),
            transcription: ts,
            solver,
            guess: p.guess.clone(),
            goals: study.goals.iter().map(|g| g.name().to_string()).collect(),
            ndof: n,
            problem: OnceLock::new(),
        };
        let sol = predictor
            .predict(&s.truth.weights, None)
            .map_err(|e| format!("{file}: ground truth: {e}"))?;
        let tr = sol.trajectory().ok_or_else(|| {
            format!(
                "{file}: the ground-truth solve with weights {:?} did not converge ({})",
                s.truth.weights, sol.status
            )
        })?;
        let (q, u) = coordinates(tr, n);
        let names: Vec<String> = p
            .model()
            .dof_names()
            .iter()
            .map(|s| s.to_string())
            .collect();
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
        let total = s.loss.angles + s.loss.activations;
        let measured = record(&names, &tr.times, &q, &u, &r).map_err(|e| format!("{file}: {e}"))?;
        let mut groups = vec![Group::new(
            Kind::Angles,
            names,
            measured.angles,
            normalised(&tr.times, &q, &u, POINTS),
            s.loss.angles / total,
        )];
        if s.loss.activations > 0.0 {
            let muscles: Vec<String> = p.model().muscles.iter().map(|m| m.name.clone()).collect();
            let a = activations(tr, n, muscles.len());
            // The EMG noise has its own random stream, apart from the angles'.
            let noise = Noise {
                sd: t.activation_noise,
                seed: t.noise_seed.wrapping_add(0x9e37_79b9),
                degrees: false,
            };
            let span = (tr.times[0], tr.times[tr.times.len() - 1]);
            let emg = record_signals(
                &muscles,
                span,
                &|x| sample_linear(&tr.times, &a, x),
                noise,
                &r,
            )
            .map_err(|e| format!("{file}: EMG: {e}"))?;
            groups.push(Group::new(
                Kind::Activations,
                muscles,
                emg,
                normalised_linear(&tr.times, &a, POINTS),
                s.loss.activations / total,
            ));
        }
        Ok(Self {
            predictor,
            start: s.lower.start,
            truth: s.truth.weights.clone(),
            groups,
        })
    }

    /// The weights that made the measurements.
    pub fn truth(&self) -> &[f64] {
        &self.truth
    }

    /// The goal names, in weight order.
    pub fn goal_names(&self) -> Vec<String> {
        self.predictor.goals.clone()
    }

    /// The coordinate names, in angle order.
    pub fn coordinate_names(&self) -> &[String] {
        &self.groups[0].names
    }

    /// Whether the loss compares the activations too.
    pub fn compares_activations(&self) -> bool {
        self.groups.iter().any(|g| g.kind == Kind::Activations)
    }

    /// Solves the lower level with `weights` from `warm` (primal and dual) or from the
    /// study's first guess.
    pub fn predict(&self, weights: &[f64], warm: Option<&NlpStart>) -> Result<Solution, String> {
        self.predictor.predict(weights, warm)
    }

    /// A trajectory's signals of `kind` in normalised time.
    fn signals(&self, kind: Kind, tr: &Trajectory) -> Vec<Vec<f64>> {
        let n = self.predictor.ndof;
        match kind {
            Kind::Angles => {
                let (q, u) = coordinates(tr, n);
                normalised(&tr.times, &q, &u, POINTS)
            }
            Kind::Activations => {
                let m = self
                    .groups
                    .iter()
                    .find(|g| g.kind == kind)
                    .map_or(0, |g| g.names.len());
                normalised_linear(&tr.times, &activations(tr, n, m), POINTS)
            }
        }
    }

    /// A trajectory's joint angles in normalised time.
    pub fn angles(&self, tr: &Trajectory) -> Vec<Vec<f64>> {
        self.signals(Kind::Angles, tr)
    }

    /// The upper-level loss of a trajectory.
    pub fn loss(&self, tr: &Trajectory) -> f64 {
        self.groups
            .iter()
            .map(|g| g.share * g.loss(&self.signals(g.kind, tr)))
            .sum()
    }

    /// Joint-angle RMSE (degrees) of a trajectory against the measurements and against
    /// the truth's own motion.
    pub fn rmse_deg(&self, tr: &Trajectory) -> (Vec<f64>, Vec<f64>) {
        let g = &self.groups[0];
        let a = self.angles(tr);
        let deg = |v: Vec<f64>| v.into_iter().map(f64::to_degrees).collect();
        (
            deg(rms_per_coordinate(&a, &g.measured)),
            deg(rms_per_coordinate(&a, &g.clean)),
        )
    }

    /// The RMS over the muscles of a trajectory's activations against the truth's own
    /// (noise-free) activations, if the loss compares activations.
    pub fn activation_rmse(&self, tr: &Trajectory) -> Option<f64> {
        let g = self.groups.iter().find(|g| g.kind == Kind::Activations)?;
        let r = rms_per_coordinate(&self.signals(g.kind, tr), &g.clean);
        Some((r.iter().map(|v| v * v).sum::<f64>() / r.len().max(1) as f64).sqrt())
    }

    /// The prediction at `weights` (solved from the study's first guess, as the upper
    /// level does with `start = "cold"`) minus the truth's own signals, every signal and point of every
    /// compared group divided by its range and scaled so that the squared norm is the
    /// loss-weighted mean of the squared normalised differences; for
    /// [`upright_ioc::identifiability`].
    pub fn residual(&self, weights: &[f64]) -> Result<Vec<f64>, String> {
        let s = self.predict(weights, None)?;
        let tr = s
            .trajectory()
            .ok_or_else(|| format!("the solve ended {}", s.status))?;
        Ok(self
            .groups
            .iter()
            .flat_map(|g| g.residual(&self.signals(g.kind, tr), &g.clean))
            .collect())
    }

    /// The measurements' own difference from the truth in [`SquatCase::residual`]'s
    /// units (its norm): the noise level the residual is read against.
    pub fn residual_noise(&self) -> f64 {
        self.groups
            .iter()
            .flat_map(|g| g.residual(&g.measured, &g.clean))
            .map(|v| v * v)
            .sum::<f64>()
            .sqrt()
    }

    /// The measurements' own joint-angle RMSE (degrees) against the truth's motion: the
    /// noise floor.
    pub fn noise_floor_deg(&self) -> Vec<f64> {
        let g = &self.groups[0];
        rms_per_coordinate(&g.measured, &g.clean)
            .into_iter()
            .map(f64::to_degrees)
            .collect()
    }
}

impl LowerLevel for SquatCase {
    type Warm = NlpStart;

    fn num_weights(&self) -> usize {
        self.predictor.goals.len()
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
                status: LowerStatus::Solved(s.status),
                iterations: spent + s.iterations,
                warm: s.converged().then(|| s.warm_start().clone()),
            },
            Err(e) => LowerOutcome {
                loss: None,
                status: LowerStatus::Failed(e.replace(',', ";")),
                iterations: 0,
                warm: None,
            },
        }
    }
}

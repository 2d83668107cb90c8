//! The seed's general inverse-optimal-control case (its eqs. 5.3-5.5): recover the weights
//! of eq. 5.4 from trajectories generated with known weights.
//!
//! The lower level is not convex: from different starts the same weights can reach
//! different local minima. Which start each solve uses is a setting ([`LowerStart`]); the
//! default starts every solve from the given trajectories themselves (states as measured,
//! control `u = x3'` by finite differences), so the lower level's answer is a function of
//! the weights alone, independent of the order of evaluation, and lies in the basin of the
//! data.

use crate::lower::{LowerLevel, LowerOutcome, LowerStatus};
use serde::{Deserialize, Serialize};
use std::sync::{Arc, OnceLock};
use upright_ocp::problems::ioc_lower::{self, IocLower};
use upright_ocp::{
    MidpointControls, NlpStart, Ocp, Scheme, SolverSettings, Trajectory, Transcription,
    TranscriptionSettings,
};

/// Where each lower-level solve starts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum LowerStart {
    /// From the given trajectories: deterministic in the weights (measured over six seeds:
    /// mean e_r 0.0008 against 0.0022 for `Nearest`, see BENCHMARKS.md).
    Data,
    /// From the solution (primal and dual) at the nearest weights already evaluated, or
    /// from the data for the first solves (default, as issue 7 asks): fewer iterations, but
    /// path dependent.
    #[default]
    Nearest,
    /// From the seed's guess (states at `x(0)`, control zero) every time.
    Cold,
}

/// The lower level of the general case, with the given trajectories as the target.
#[derive(Debug, Clone)]
pub struct GeneralCase {
    intervals: usize,
    solver: SolverSettings,
    start: LowerStart,
    /// Target states at every grid point (rows of x1, x2, x3).
    target: Vec<Vec<f64>>,
    /// The start built from the target (states, finite-difference control).
    data_guess: Trajectory,
    /// Range of each target state (for normalisation).
    range: [f64; 3],
    /// The lower-level problem, transcribed and probed once at the first solve; every
    /// solve uses a copy with its own weights ([`Transcription::with_weights`]).
    problem: OnceLock<Option<Arc<Transcription<IocLower>>>>,
}

impl GeneralCase {
    fn transcription(intervals: usize, w: [f64; 4]) -> Option<Transcription<IocLower>> {
        let mut ts = TranscriptionSettings::new(Scheme::HermiteSimpson, intervals);
        ts.midpoint_controls = MidpointControls::Free;
        // Solves of a batch already run on all cores; one solve stays on its thread.
        ts.parallel = upright_ocp::Parallelism::Never;
        Transcription::new(Ocp::new(ioc_lower::spec(w), IocLower).ok()?, ts).ok()
    }

    /// The lower-level problem with weights `w`: a copy of the problem built once, or
    /// `None` when the weights make no valid problem.
    fn problem(&self, w: [f64; 4]) -> Option<Transcription<IocLower>> {
        self.problem
            .get_or_init(|| {
                Self::transcription(self.intervals, ioc_lower::TRUE_WEIGHTS).map(Arc::new)
            })
            .as_ref()?
            .with_weights(&w, &[])
            .ok()
    }

    /// Generates the ground truth with weights `truth` on `intervals` Hermite-Simpson
    /// intervals; `None` if that solve fails.
    pub fn new(truth: [f64; 4], intervals: usize) -> Option<Self> {
        let solver = SolverSettings::default();
        let t = Self::transcription(intervals, truth)?;
        let s = t.solve(&ioc_lower::guess(), &solver).ok()?;
        let tr = s.trajectory()?;
        Some(Self::from_target(&tr.times, &tr.states, intervals))
    }

    /// The case for target states `states` at `times` (rows of x1, x2, x3; at least two),
    /// predicted on `intervals` Hermite-Simpson intervals.
    pub fn from_target(times: &[f64], states: &[Vec<f64>], intervals: usize) -> Self {
        let mut range = [0.0; 3];
        for (j, r) in range.iter_mut().enumerate() {
            let (lo, hi) = states
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
                    (a.min(x[j]), b.max(x[j]))
                });
            *r = (hi - lo).max(1e-12);
        }
        let n = times.len();
        let controls: Vec<Vec<f64>> = (0..n)
            .map(|k| {
                let (a, b) = (k.saturating_sub(1), (k + 1).min(n - 1));
                let dt = times[b] - times[a];
                vec![if dt > 0.0 {
                    (states[b][2] - states[a][2]) / dt
                } else {
                    0.0
                }]
            })
            .collect();
        Self {
            intervals,
            solver: SolverSettings::default(),
            start: LowerStart::default(),
            target: states.to_vec(),
            data_guess: Trajectory {
                times: times.to_vec(),
                states: states.to_vec(),
                controls,
                parameters: Vec::new(),
            },
            range,
            problem: OnceLock::new(),
        }
    }

    /// The same case with lower-level solves started as `start` says.
    pub fn with_start(mut self, start: LowerStart) -> Self {
        self.start = start;
        self
    }

    /// The upper-level loss (eq. 5.3 as implemented here): the mean over x1, x2, x3 of the
    /// root-mean-square difference over all grid points, each divided by the target's range.
    pub fn loss(&self, states: &[Vec<f64>]) -> f64 {
        let n = self.target.len().min(states.len()).max(1);
        (0..3)
            .map(|j| {
                let ms: f64 = (0..n)
                    .map(|k| (states[k][j] - self.target[k][j]).powi(2))
                    .sum::<f64>()
                    / n as f64;
                ms.sqrt() / self.range[j]
            })
            .sum::<f64>()
            / 3.0
    }

    /// The prediction's difference from the target at `weights` (solved from the data),
    /// for [`crate::identifiability`]: x1, x2, x3 at every grid point, each divided by the
    /// target's range and by `√(3 n)`, so its norm is the RMS of the normalised states.
    pub fn residual(&self, weights: &[f64]) -> Result<Vec<f64>, String> {
        let [a, b, c, d] = weights else {
            return Err(format!(
                "the general case has 4 weights, got {}",
                weights.len()
            ));
        };
        let t = self
            .problem([*a, *b, *c, *d])
            .ok_or_else(|| format!("weights {weights:?} make no valid problem"))?;
        let s = t
            .solve(&self.data_guess, &self.solver)
            .map_err(|e| e.to_string())?;
        let tr = s
            .trajectory()
            .ok_or_else(|| format!("the solve ended {}", s.status))?;
        let n = self.target.len().min(tr.states.len()).max(1);
        let scale = 1.0 / (3.0 * n as f64).sqrt();
        Ok((0..n)
            .flat_map(|k| {
                (0..3).map(move |j| (tr.states[k][j] - self.target[k][j]) / self.range[j] * scale)
            })
            .collect())
    }
}

/// Relative weight error `‖ŵ - w‖₂ / ‖w‖₂` of the estimate `estimate` against the truth.
pub fn weight_error(estimate: &[f64], truth: &[f64]) -> f64 {
    let num: f64 = estimate
        .iter()
        .zip(truth)
        .map(|(a, b)| (a - b).powi(2))
        .sum::<f64>()
        .sqrt();
    let den: f64 = truth.iter().map(|b| b * b).sum::<f64>().sqrt();
    num / den
}

impl LowerLevel for GeneralCase {
    type Warm = NlpStart;

    fn num_weights(&self) -> usize {
        4
    }

    fn uses_warm_start(&self) -> bool {
        self.start == LowerStart::Nearest
    }

    fn solve(&self, weights: &[f64], warm: Option<&NlpStart>) -> LowerOutcome<NlpStart> {
        let failed = |status: &str| LowerOutcome {
            loss: None,
            status: LowerStatus::Failed(status.to_string()),
            iterations: 0,
            warm: None,
        };
        let [a, b, c, d] = weights else {
            return failed("wrong-number-of-weights");
        };
        let Some(t) = self.problem([*a, *b, *c, *d]) else {
            return failed("invalid-weights");
        };
        let result = match (self.start, warm) {
            (LowerStart::Nearest, Some(start)) => t.solve_from(start, &self.solver, None, 0.0),
            (LowerStart::Cold, _) => t.solve(&ioc_lower::guess(), &self.solver),
            _ => t.solve(&self.data_guess, &self.solver),
        };
        match result {
            Ok(s) => LowerOutcome {
                loss: s.trajectory().map(|tr| self.loss(&tr.states)),
                status: LowerStatus::Solved(s.status),
                iterations: s.iterations,
                warm: s.converged().then(|| s.warm_start().clone()),
            },
            Err(e) => failed(&e.to_string()),
        }
    }
}

//! The seed's general inverse-optimal-control case (its eqs. 5.3-5.5): recover the weights
//! of eq. 5.4 from trajectories generated with known weights.

use crate::bilevel::{LowerLevel, LowerOutcome};
use upright_ocp::problems::ioc_lower::{self, IocLower};
use upright_ocp::{
    MidpointControls, NlpStart, Ocp, Scheme, SolverSettings, Transcription, TranscriptionSettings,
};

/// The lower level of the general case, with the given trajectories as the target.
#[derive(Debug, Clone)]
pub struct GeneralCase {
    intervals: usize,
    solver: SolverSettings,
    /// Target states at every grid point (rows of x1, x2, x3).
    target: Vec<Vec<f64>>,
    /// Range of each target state (for normalisation).
    range: [f64; 3],
}

impl GeneralCase {
    fn transcription(intervals: usize, w: [f64; 4]) -> Option<Transcription<IocLower>> {
        let mut ts = TranscriptionSettings::new(Scheme::HermiteSimpson, intervals);
        ts.midpoint_controls = MidpointControls::Free;
        Transcription::new(Ocp::new(ioc_lower::spec(w), IocLower).ok()?, ts).ok()
    }

    /// Generates the ground truth with weights `truth` on `intervals` Hermite-Simpson
    /// intervals; `None` if that solve fails.
    pub fn new(truth: [f64; 4], intervals: usize) -> Option<Self> {
        let solver = SolverSettings::default();
        let t = Self::transcription(intervals, truth)?;
        let s = t.solve(&ioc_lower::guess(), &solver).ok()?;
        let target = s.trajectory()?.states.clone();
        let mut range = [0.0; 3];
        for (j, r) in range.iter_mut().enumerate() {
            let (lo, hi) = target
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
                    (a.min(x[j]), b.max(x[j]))
                });
            *r = (hi - lo).max(1e-12);
        }
        Some(Self {
            intervals,
            solver,
            target,
            range,
        })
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

    fn solve(&self, weights: &[f64], warm: Option<&NlpStart>) -> LowerOutcome<NlpStart> {
        let w = [weights[0], weights[1], weights[2], weights[3]];
        let failed = |status: &str| LowerOutcome {
            loss: None,
            status: status.to_string(),
            iterations: 0,
            warm: None,
        };
        let Some(t) = Self::transcription(self.intervals, w) else {
            return failed("invalid-weights");
        };
        let result = match warm {
            Some(start) => t.solve_from(start, &self.solver, None, 0.0),
            None => t.solve(&ioc_lower::guess(), &self.solver),
        };
        match result {
            Ok(s) => LowerOutcome {
                loss: s.trajectory().map(|tr| self.loss(&tr.states)),
                status: s.status.name().to_string(),
                iterations: s.iterations,
                warm: s.converged().then(|| s.warm_start().clone()),
            },
            Err(e) => failed(&e.to_string()),
        }
    }
}

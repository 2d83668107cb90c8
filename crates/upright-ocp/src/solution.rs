//! What a solve returns: status, objective breakdown, violations, timings, trajectory.

use crate::nlp::NlpStart;
use crate::settings::Scheme;
use crate::status::SolveStatus;
use crate::trajectory::Trajectory;
use serde::{Deserialize, Serialize};

/// The value of one named cost term at the solution.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TermValue {
    /// Term name.
    pub name: String,
    /// True for an integral term, false for an endpoint term.
    pub integral: bool,
    /// Its weight.
    pub weight: f64,
    /// Its unweighted value.
    pub value: f64,
    /// `weight × value`: its share of the objective.
    pub weighted: f64,
}

/// One violated constraint or bound, located by name and time.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Violation {
    /// What it is, e.g. "Simpson defect of state `theta` in interval 3".
    pub description: String,
    /// Time of the point (or the start of the interval), if it has one (s).
    pub time: Option<f64>,
    /// Amount by which the bound is exceeded (absolute).
    pub amount: f64,
}

impl std::fmt::Display for Violation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: violated by {:.3e}", self.description, self.amount)
    }
}

/// Where the time of a solve went.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Timings {
    /// Building the transcription (layout, sparsity) and the initial point, s.
    pub setup_seconds: f64,
    /// Problem functions and their exact derivatives, assembly included, s.
    pub evaluation_seconds: f64,
    /// Inside the NLP solver (linear algebra, line search), s.
    pub solver_seconds: f64,
    /// Everything, s.
    pub total_seconds: f64,
}

/// The result of solving a transcription.
///
/// A solution that did not converge keeps what was reached, but only hands it out through
/// [`Solution::reached`], so it cannot be mistaken for an answer.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Solution {
    /// How the solve ended.
    pub status: SolveStatus,
    /// The backend's own status text.
    pub backend_status: String,
    /// Backend used.
    pub backend: String,
    /// Transcription scheme.
    pub scheme: Scheme,
    /// Mesh intervals.
    pub intervals: usize,
    /// Iterations.
    pub iterations: usize,
    /// Objective value.
    pub objective: f64,
    /// Every cost term's value.
    pub terms: Vec<TermValue>,
    /// Largest violation of any constraint or bound.
    pub max_violation: f64,
    /// The worst violations, largest first (at most ten).
    pub worst_violations: Vec<Violation>,
    /// Timings.
    pub timings: Timings,
    /// NLP size: variables.
    pub nlp_variables: usize,
    /// NLP size: constraints.
    pub nlp_constraints: usize,
    /// Values at every grid point.
    pub(crate) trajectory: Trajectory,
    /// State derivatives `f` at every grid point (for interpolation).
    pub(crate) state_derivatives: Vec<Vec<f64>>,
    /// Whether each grid point is a mesh point.
    pub(crate) is_mesh: Vec<bool>,
    /// The NLP point and multipliers, for warm starts.
    pub(crate) nlp: NlpStart,
}

impl Solution {
    /// True when the solve converged (optimal or acceptable).
    pub fn converged(&self) -> bool {
        self.status.converged()
    }

    /// The solution trajectory at the grid points, if the solve converged.
    pub fn trajectory(&self) -> Option<&Trajectory> {
        self.converged().then_some(&self.trajectory)
    }

    /// What the solver reached, converged or not (explicitly asked for).
    pub fn reached(&self) -> &Trajectory {
        &self.trajectory
    }

    /// Replaces the trajectory by `traj`, the same grid in other variables (e.g. the
    /// problem's internal states turned into the ones its files write): the states kept
    /// must be the first `traj`'s width of the old ones, whose derivatives are kept for
    /// interpolation. The warm start keeps the problem's own variables.
    pub fn replace_trajectory(&mut self, traj: Trajectory) {
        assert_eq!(traj.times.len(), self.trajectory.times.len(), "same grid");
        let width = traj.states.first().map_or(0, Vec::len);
        for d in &mut self.state_derivatives {
            d.truncate(width);
        }
        self.trajectory = traj;
    }

    /// The NLP point and multipliers, to warm-start another solve of the same transcription.
    pub fn warm_start(&self) -> &NlpStart {
        &self.nlp
    }

    /// Whether each grid point is a mesh point (false: a Hermite-Simpson midpoint).
    pub fn mesh_points(&self) -> &[bool] {
        &self.is_mesh
    }

    /// The value of the named cost term (unweighted).
    pub fn term(&self, name: &str) -> Option<f64> {
        self.terms.iter().find(|t| t.name == name).map(|t| t.value)
    }

    /// States and controls at time `t`, interpolated as the scheme implies: Euler linear
    /// states and held controls; trapezoidal quadratic states and linear controls;
    /// Hermite-Simpson cubic Hermite states and quadratic controls.
    pub fn sample(&self, t: f64) -> (Vec<f64>, Vec<f64>) {
        let tr = &self.trajectory;
        let mesh: Vec<usize> = (0..tr.len()).filter(|&k| self.is_mesh[k]).collect();
        let t = t.clamp(tr.times[0], tr.times[tr.len() - 1]);
        let mut i = mesh
            .windows(2)
            .position(|w| t < tr.times[w[1]])
            .unwrap_or(mesh.len().saturating_sub(2));
        if i + 1 >= mesh.len() {
            i = mesh.len().saturating_sub(2);
        }
        let (ka, kb) = (mesh[i], mesh[i + 1]);
        let h = tr.times[kb] - tr.times[ka];
        let s = if h > 0.0 { (t - tr.times[ka]) / h } else { 0.0 };
        let (xa, xb) = (&tr.states[ka], &tr.states[kb]);
        let (fa, fb) = (&self.state_derivatives[ka], &self.state_derivatives[kb]);
        let (ua, ub) = (&tr.controls[ka], &tr.controls[kb]);
        let nx = xa.len();
        let mut x = vec![0.0; nx];
        let mut u = vec![0.0; ua.len()];
        match self.scheme {
            Scheme::Euler => {
                for j in 0..nx {
                    x[j] = xa[j] + s * (xb[j] - xa[j]);
                }
                u.copy_from_slice(ua);
            }
            Scheme::Trapezoidal => {
                for j in 0..nx {
                    x[j] = xa[j] + h * (fa[j] * s + 0.5 * (fb[j] - fa[j]) * s * s);
                }
                for j in 0..u.len() {
                    u[j] = ua[j] + s * (ub[j] - ua[j]);
                }
            }
            Scheme::HermiteSimpson => {
                let (s2, s3) = (s * s, s * s * s);
                let h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
                let h10 = s3 - 2.0 * s2 + s;
                let h01 = -2.0 * s3 + 3.0 * s2;
                let h11 = s3 - s2;
                for j in 0..nx {
                    x[j] = h00 * xa[j] + h10 * h * fa[j] + h01 * xb[j] + h11 * h * fb[j];
                }
                let um = &tr.controls[ka + 1];
                let (la, lm, lb) = (
                    2.0 * (s - 0.5) * (s - 1.0),
                    -4.0 * s * (s - 1.0),
                    2.0 * s * (s - 0.5),
                );
                for j in 0..u.len() {
                    u[j] = la * ua[j] + lm * um[j] + lb * ub[j];
                }
            }
        }
        (x, u)
    }
}

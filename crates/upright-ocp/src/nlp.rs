//! The nonlinear program every backend solves: our own small trait, no solver types in it.

use serde::{Deserialize, Serialize};

/// A smooth NLP `min f(x)  s.t.  g_l <= g(x) <= g_u,  x_l <= x <= x_u` with sparse exact
/// derivatives in triplet form. Every evaluation returns `false` (or `None`) when a function
/// value is not finite, which the backends treat as an evaluation error.
pub trait Nlp: Sync {
    /// Number of variables.
    fn num_variables(&self) -> usize;
    /// Number of constraints.
    fn num_constraints(&self) -> usize;
    /// Variable bounds.
    fn variable_bounds(&self, lower: &mut [f64], upper: &mut [f64]);
    /// Constraint bounds.
    fn constraint_bounds(&self, lower: &mut [f64], upper: &mut [f64]);
    /// Objective value.
    fn objective(&self, x: &[f64]) -> Option<f64>;
    /// Objective gradient.
    fn gradient(&self, x: &[f64], grad: &mut [f64]) -> bool;
    /// Constraint values.
    fn constraints(&self, x: &[f64], g: &mut [f64]) -> bool;
    /// Row and column of every structurally non-zero Jacobian entry (no duplicates).
    fn jacobian_structure(&self) -> (&[usize], &[usize]);
    /// Jacobian values in the order of [`Nlp::jacobian_structure`].
    fn jacobian_values(&self, x: &[f64], vals: &mut [f64]) -> bool;
    /// Lower-triangle (row >= column) structure of the Hessian of the Lagrangian.
    fn hessian_structure(&self) -> (&[usize], &[usize]);
    /// Values of the Hessian of `obj_factor f(x) + Σ lambda_i g_i(x)`.
    fn hessian_values(&self, x: &[f64], obj_factor: f64, lambda: &[f64], vals: &mut [f64]) -> bool;
}

/// Multipliers of an NLP solution, for warm starts (sign convention `L = f + λᵀg`).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Multipliers {
    /// Constraint multipliers.
    pub constraints: Vec<f64>,
    /// Lower-bound multipliers (non-negative).
    pub lower_bounds: Vec<f64>,
    /// Upper-bound multipliers (non-negative).
    pub upper_bounds: Vec<f64>,
}

/// Where a solve starts.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct NlpStart {
    /// Primal point.
    pub x: Vec<f64>,
    /// Multipliers for a warm start (primal-dual), if any.
    pub multipliers: Option<Multipliers>,
}

/// How the backend stopped, before the violation-based classification.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum BackendStop {
    /// Converged.
    Optimal,
    /// Converged to acceptable tolerances.
    Acceptable,
    /// Infeasibility detected by the solver.
    Infeasible,
    /// Iteration limit.
    MaxIterations,
    /// Wall-time limit.
    TimeLimit,
    /// A function could not be evaluated.
    EvaluationError,
    /// Numerical trouble.
    NumericalError,
    /// Callback asked to stop.
    Stopped,
}

/// The raw result of a backend.
#[derive(Debug, Clone, PartialEq)]
pub struct NlpOutcome {
    /// Final primal point (the last iterate when not converged).
    pub x: Vec<f64>,
    /// Objective at `x`.
    pub objective: f64,
    /// Final multipliers.
    pub multipliers: Multipliers,
    /// Stop class.
    pub stop: BackendStop,
    /// The backend's own status text.
    pub backend_status: String,
    /// Iterations.
    pub iterations: usize,
    /// Wall time of the whole backend call, seconds.
    pub wall_seconds: f64,
}

/// One iteration as reported to a progress callback.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Iteration {
    /// Iteration number.
    pub iteration: usize,
    /// Objective value.
    pub objective: f64,
    /// Primal infeasibility (max constraint violation).
    pub primal_infeasibility: f64,
    /// Dual infeasibility.
    pub dual_infeasibility: f64,
    /// Barrier parameter.
    pub barrier: f64,
    /// True while in the restoration phase.
    pub restoration: bool,
}

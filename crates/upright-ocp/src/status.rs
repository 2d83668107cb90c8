//! One status taxonomy for every backend.

use serde::{Deserialize, Serialize};

/// How a solve ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SolveStatus {
    /// Converged to the requested tolerances.
    Optimal,
    /// Converged to the solver's relaxed ("acceptable") tolerances.
    Acceptable,
    /// The solver proved (locally) that the constraints cannot be met.
    Infeasible,
    /// The solver stopped without converging while the constraints were still clearly
    /// violated: most likely infeasible (ripopt does not prove infeasibility).
    InfeasibleSuspected,
    /// Iteration limit reached, constraints nearly met.
    MaxIterations,
    /// Wall-time limit reached, constraints nearly met.
    TimeLimit,
    /// A problem function failed (NaN or infinity) where the solver needed it.
    EvaluationError,
    /// The solver failed numerically (singular systems, restoration failure, tiny steps).
    NumericalError,
    /// Stopped on request (callback).
    Stopped,
}

impl SolveStatus {
    /// True for [`SolveStatus::Optimal`] and [`SolveStatus::Acceptable`].
    pub fn converged(&self) -> bool {
        matches!(self, SolveStatus::Optimal | SolveStatus::Acceptable)
    }

    /// The name written in outputs.
    pub fn name(&self) -> &'static str {
        match self {
            SolveStatus::Optimal => "optimal",
            SolveStatus::Acceptable => "acceptable",
            SolveStatus::Infeasible => "infeasible",
            SolveStatus::InfeasibleSuspected => "infeasible-suspected",
            SolveStatus::MaxIterations => "max-iterations",
            SolveStatus::TimeLimit => "time-limit",
            SolveStatus::EvaluationError => "evaluation-error",
            SolveStatus::NumericalError => "numerical-error",
            SolveStatus::Stopped => "stopped",
        }
    }
}

impl SolveStatus {
    /// Every status, in taxonomy order.
    pub const ALL: [SolveStatus; 9] = [
        SolveStatus::Optimal,
        SolveStatus::Acceptable,
        SolveStatus::Infeasible,
        SolveStatus::InfeasibleSuspected,
        SolveStatus::MaxIterations,
        SolveStatus::TimeLimit,
        SolveStatus::EvaluationError,
        SolveStatus::NumericalError,
        SolveStatus::Stopped,
    ];

    /// The status named `name` (as [`SolveStatus::name`] writes it).
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|s| s.name() == name)
    }
}

impl std::fmt::Display for SolveStatus {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

//! The lower level of a bilevel problem as the upper level sees it: a solve for given
//! weights, its outcome and status.

use upright_ocp::SolveStatus;

/// How one lower-level solve ended.
#[derive(Debug, Clone, PartialEq)]
pub enum LowerStatus {
    /// The solve ran and ended so.
    Solved(SolveStatus),
    /// The lower level gave no solution: why (invalid weights, an error building or
    /// solving the problem, a solve that crashed), as the history writes it.
    Failed(String),
}

impl LowerStatus {
    /// Whether the solve converged (optimal or acceptable).
    pub fn converged(&self) -> bool {
        matches!(self, LowerStatus::Solved(s) if s.converged())
    }

    /// The status written as `text` in a history: a solve status by its name, anything
    /// else a failure.
    pub fn parse(text: &str) -> Self {
        match SolveStatus::from_name(text) {
            Some(s) => LowerStatus::Solved(s),
            None => LowerStatus::Failed(text.to_string()),
        }
    }
}

impl std::fmt::Display for LowerStatus {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            LowerStatus::Solved(s) => f.write_str(s.name()),
            LowerStatus::Failed(why) => f.write_str(why),
        }
    }
}

/// What one lower-level solve returned.
#[derive(Debug, Clone)]
pub struct LowerOutcome<W> {
    /// The upper-level loss, or `None` when the lower level failed.
    pub loss: Option<f64>,
    /// Lower-level status.
    pub status: LowerStatus,
    /// Lower-level iterations.
    pub iterations: usize,
    /// Warm-start data for later solves at nearby weights.
    pub warm: Option<W>,
}

/// A lower level: predicts the motion for given weights and measures its loss.
pub trait LowerLevel: Sync {
    /// Warm-start data (for example the NLP point and multipliers); saved beside the history
    /// so that a restarted run warm-starts exactly as the killed one did.
    type Warm: Clone + Send + Sync + serde::Serialize + serde::de::DeserializeOwned;
    /// Number of weights.
    fn num_weights(&self) -> usize;
    /// Solves with `weights` (on the simplex), starting from `warm` when given.
    fn solve(&self, weights: &[f64], warm: Option<&Self::Warm>) -> LowerOutcome<Self::Warm>;
    /// Whether [`LowerLevel::solve`] uses its warm start (when not, the driver keeps none).
    fn uses_warm_start(&self) -> bool {
        true
    }
}

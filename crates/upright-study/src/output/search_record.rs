//! The `search` block of `summary.json`: every start of a multi-start prediction
//! ([`crate::search`]) and which one was kept.

use serde::{Deserialize, Serialize};
use upright_ocp::SolveStatus;

/// One start of a search, as `summary.json` lists it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StartRecord {
    /// Start index (from 0).
    pub index: usize,
    /// Its first-guess strategy.
    pub strategy: String,
    /// How its solve ended.
    pub status: SolveStatus,
    /// Solver iterations (on the study's mesh).
    pub iterations: usize,
    /// Solver iterations on the coarse mesh first (`coarse_first`), if any.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub coarse_iterations: Option<usize>,
    /// Whether the start was given up at the search's `iteration_budget`.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub budget_spent: bool,
    /// Objective reached.
    pub objective: f64,
    /// Wall-clock time of its solve (s).
    pub seconds: f64,
    /// The lowest index of the starts that ended in the same optimum (itself if none
    /// before it did); `null` if it did not converge.
    pub optimum: Option<usize>,
}

/// The `search` block of `summary.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SearchSummary {
    /// Every start, in index order.
    pub starts: Vec<StartRecord>,
    /// The start whose solution was kept.
    pub best: usize,
    /// Number of distinct optima among the converged starts.
    pub optima: usize,
}

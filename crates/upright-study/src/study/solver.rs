//! Solver options of a study.

use serde::Deserialize;

/// Backend as written.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum BackendName {
    /// The embedded pure-Rust interior-point solver (default).
    Ripopt,
    /// IPOPT (cargo feature `ipopt`).
    Ipopt,
}

/// Hessian as written.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum HessianName {
    /// Exact, by automatic differentiation.
    Exact,
    /// Limited-memory BFGS.
    LimitedMemory,
}

/// The solver section; every field has a default.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SolverSpec {
    /// Backend (default ripopt).
    #[serde(default = "default_backend")]
    pub backend: BackendName,
    /// Convergence tolerance (default 1e-4).
    #[serde(default = "default_tol")]
    pub tolerance: f64,
    /// Constraint tolerance (default 1e-4).
    #[serde(default = "default_tol")]
    pub constraint_tolerance: f64,
    /// Iteration limit (default 3000).
    #[serde(default = "default_iterations")]
    pub max_iterations: usize,
    /// Wall-time limit of one solve (s; default 900).
    #[serde(default = "default_seconds")]
    pub max_seconds: f64,
    /// Hessian (default exact).
    #[serde(default = "default_hessian")]
    pub hessian: HessianName,
}

impl Default for SolverSpec {
    fn default() -> Self {
        Self {
            backend: default_backend(),
            tolerance: default_tol(),
            constraint_tolerance: default_tol(),
            max_iterations: default_iterations(),
            max_seconds: default_seconds(),
            hessian: default_hessian(),
        }
    }
}

fn default_backend() -> BackendName {
    BackendName::Ripopt
}
fn default_tol() -> f64 {
    1e-4
}
fn default_iterations() -> usize {
    3000
}
fn default_seconds() -> f64 {
    900.0
}
fn default_hessian() -> HessianName {
    HessianName::Exact
}

impl SolverSpec {
    /// The optimal-control layer's settings (validated there).
    pub fn settings(&self) -> upright_ocp::SolverSettings {
        upright_ocp::SolverSettings {
            backend: match self.backend {
                BackendName::Ripopt => upright_ocp::Backend::Ripopt,
                BackendName::Ipopt => upright_ocp::Backend::Ipopt,
            },
            tolerance: self.tolerance,
            constraint_tolerance: self.constraint_tolerance,
            max_iterations: self.max_iterations,
            max_wall_seconds: self.max_seconds,
            hessian: match self.hessian {
                HessianName::Exact => upright_ocp::HessianMode::Exact,
                HessianName::LimitedMemory => upright_ocp::HessianMode::LimitedMemory,
            },
            ..Default::default()
        }
    }
}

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
    /// Adaptive barrier update instead of the monotone one (default false).
    #[serde(default)]
    pub adaptive_barrier: bool,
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
            adaptive_barrier: false,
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
            adaptive_barrier: self.adaptive_barrier,
            ..Default::default()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn settings_carry_every_field() {
        let s: SolverSpec = toml::from_str(
            "backend = \"ipopt\"\ntolerance = 1e-6\nmax_iterations = 7\nhessian = \"limited-memory\"\nadaptive_barrier = true",
        )
        .unwrap();
        let o = s.settings();
        assert_eq!(o.backend, upright_ocp::Backend::Ipopt);
        assert_eq!(o.tolerance, 1e-6);
        assert_eq!(o.constraint_tolerance, 1e-4);
        assert_eq!(o.max_iterations, 7);
        assert_eq!(o.hessian, upright_ocp::HessianMode::LimitedMemory);
        assert!(o.adaptive_barrier);
        let e = toml::from_str::<SolverSpec>("tolerence = 1e-6")
            .unwrap_err()
            .to_string();
        assert!(e.contains("tolerence"), "{e}");
    }
}

//! Solver options of a study.

use serde::Deserialize;
use upright_ocp::{Backend, HessianMode};

/// The solver section; every field has a default.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SolverSpec {
    /// Backend (default ripopt).
    #[serde(default)]
    pub backend: Backend,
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
    #[serde(default)]
    pub hessian: HessianMode,
    /// Adaptive barrier update instead of the monotone one (default false).
    #[serde(default)]
    pub adaptive_barrier: bool,
    /// Write the KKT matrices of these iterations of the study's solve (ripopt; see
    /// `upright_ocp::kkt`). Set by `upright predict --kkt-dump`, not by study files.
    #[serde(skip)]
    pub kkt_dump: Option<upright_ocp::kkt::KktDump>,
}

impl Default for SolverSpec {
    fn default() -> Self {
        Self {
            backend: Backend::default(),
            tolerance: default_tol(),
            constraint_tolerance: default_tol(),
            max_iterations: default_iterations(),
            max_seconds: default_seconds(),
            hessian: HessianMode::default(),
            adaptive_barrier: false,
            kkt_dump: None,
        }
    }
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

impl SolverSpec {
    /// The optimal-control layer's settings (validated there).
    pub fn settings(&self) -> upright_ocp::SolverSettings {
        upright_ocp::SolverSettings {
            backend: self.backend,
            tolerance: self.tolerance,
            constraint_tolerance: self.constraint_tolerance,
            max_iterations: self.max_iterations,
            max_wall_seconds: self.max_seconds,
            hessian: self.hessian,
            adaptive_barrier: self.adaptive_barrier,
            kkt_dump: self.kkt_dump.clone(),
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

//! Settings of the transcription and of the NLP solve, each validated with a clear message.

use crate::error::OcpError;
use serde::{Deserialize, Serialize};

/// The collocation scheme.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Scheme {
    /// Explicit Euler: `x_{i+1} = x_i + h f_i`; left-rectangle quadrature.
    Euler,
    /// Trapezoidal: `x_{i+1} = x_i + h/2 (f_i + f_{i+1})`; trapezoidal quadrature.
    Trapezoidal,
    /// Hermite-Simpson in separated form (mesh points and midpoints), as Moco transcribes it;
    /// Simpson quadrature.
    #[default]
    HermiteSimpson,
}

impl Scheme {
    /// Every scheme.
    pub const ALL: [Scheme; 3] = [Scheme::Euler, Scheme::Trapezoidal, Scheme::HermiteSimpson];

    /// The name used on the command line and in files.
    pub fn name(&self) -> &'static str {
        match self {
            Scheme::Euler => "euler",
            Scheme::Trapezoidal => "trapezoidal",
            Scheme::HermiteSimpson => "hermite-simpson",
        }
    }

    /// Parses a name as written by [`Scheme::name`].
    pub fn from_name(s: &str) -> Option<Self> {
        match s {
            "euler" => Some(Scheme::Euler),
            "trapezoidal" => Some(Scheme::Trapezoidal),
            "hermite-simpson" => Some(Scheme::HermiteSimpson),
            _ => None,
        }
    }
}

/// How controls at Hermite-Simpson midpoints relate to the mesh-point controls.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum MidpointControls {
    /// Tied to the mean of the two ends (Moco's default).
    #[default]
    Interpolated,
    /// Free variables.
    Free,
}

/// The mesh: where the interval boundaries lie, as fractions of the duration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Mesh {
    /// `n` intervals of equal length.
    Uniform(usize),
    /// Interval boundaries as increasing fractions from 0 to 1 (first 0, last 1).
    Fractions(Vec<f64>),
}

impl Mesh {
    /// The boundaries as fractions in `[0, 1]`, checked.
    pub fn fractions(&self) -> Result<Vec<f64>, OcpError> {
        match self {
            Mesh::Uniform(0) => Err(OcpError::InvalidMesh(
                "zero mesh intervals; at least one is needed".into(),
            )),
            Mesh::Uniform(n) => Ok((0..=*n).map(|i| i as f64 / *n as f64).collect()),
            Mesh::Fractions(f) => {
                if f.len() < 2 {
                    return Err(OcpError::InvalidMesh(format!(
                        "{} fraction(s) given; at least two (0 and 1) are needed",
                        f.len()
                    )));
                }
                if f[0] != 0.0 || f[f.len() - 1] != 1.0 {
                    return Err(OcpError::InvalidMesh(format!(
                        "fractions must start at 0 and end at 1, got {} .. {}",
                        f[0],
                        f[f.len() - 1]
                    )));
                }
                for (i, w) in f.windows(2).enumerate() {
                    if w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater) {
                        return Err(OcpError::InvalidMesh(format!(
                            "fractions must increase strictly: entry {} is {} and entry {} is {}",
                            i,
                            w[0],
                            i + 1,
                            w[1]
                        )));
                    }
                }
                Ok(f.clone())
            }
        }
    }
}

/// Settings of a transcription (fixed at set-up).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TranscriptionSettings {
    /// Collocation scheme.
    pub scheme: Scheme,
    /// Mesh.
    pub mesh: Mesh,
    /// Midpoint controls (Hermite-Simpson only).
    pub midpoint_controls: MidpointControls,
    /// Also enforce path constraints at Hermite-Simpson midpoints (Moco: off by default).
    pub path_constraints_at_midpoints: bool,
    /// Whether grid points are evaluated in parallel on rayon's thread pool.
    pub parallel: Parallelism,
    /// Put only the structurally nonzero entries of each point's Jacobian and Hessian
    /// into the NLP's sparsity patterns, as found at set-up by probing the functions at
    /// random points within the bounds (NaN counts as nonzero). Off by default: then
    /// every point's blocks are dense. Only for functions whose derivative structure
    /// does not depend on the point (no branches that switch terms on and off).
    #[serde(default)]
    pub sparse_local_patterns: bool,
    /// How each point's Jacobian and Hessian of the Lagrangian are computed (both ways
    /// exact).
    #[serde(default)]
    pub derivatives: Derivatives,
}

/// How the per-point derivatives (Jacobians of the outputs, Hessians of the Lagrangian)
/// are computed. Both are exact (to rounding); they differ in cost.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Derivatives {
    /// Forward-mode dual numbers: Jacobians in chunks of `DualSVec64`, Hessians in
    /// `HyperDualSVec64`, one pass per block of the Hessian that can be nonzero.
    Duals,
    /// One recording of the point's functions on a tape: Jacobians from one forward
    /// sweep in every direction, Hessians from forward-over-reverse sweeps in the
    /// directions of a vertex cover of the Hessian's pattern (default: the same
    /// derivatives as [`Derivatives::Duals`] to rounding, the Hessian 16 times cheaper on
    /// the sit-to-stand problem; see BENCHMARKS.md).
    #[default]
    Tape,
}

/// Whether grid points are evaluated in parallel.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Parallelism {
    /// Measured at the start of each solve: in parallel when one evaluation of every
    /// point's values takes longer than [`PARALLEL_MIN_SECONDS`] (for cheap functions the
    /// threads cost more than they save: measured on eq. 5.4, see BENCHMARKS.md).
    #[default]
    Auto,
    /// Always in parallel (chunks of at least [`PARALLEL_CHUNK`] points).
    Always,
    /// Always on the calling thread.
    Never,
}

/// Fewest grid points handed to one thread when evaluating in parallel.
pub const PARALLEL_CHUNK: usize = 32;

/// With [`Parallelism::Auto`], the time of one serial evaluation of all point values above
/// which evaluation goes parallel (s).
pub const PARALLEL_MIN_SECONDS: f64 = 2e-4;

impl TranscriptionSettings {
    /// The given scheme on `n` uniform intervals, other settings default.
    pub fn new(scheme: Scheme, n: usize) -> Self {
        Self {
            scheme,
            mesh: Mesh::Uniform(n),
            midpoint_controls: MidpointControls::Interpolated,
            path_constraints_at_midpoints: false,
            parallel: Parallelism::Auto,
            sparse_local_patterns: false,
            derivatives: Derivatives::default(),
        }
    }
}

/// Which NLP solver runs the transcribed problem.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Backend {
    /// The pure-Rust interior-point solver `ripopt` (default, always available).
    #[default]
    Ripopt,
    /// IPOPT through its C interface (cargo feature `ipopt`).
    Ipopt,
}

impl Backend {
    /// Every backend (IPOPT needs the `ipopt` feature to run).
    pub const ALL: [Backend; 2] = [Backend::Ripopt, Backend::Ipopt];

    /// The name used on the command line.
    pub fn name(&self) -> &'static str {
        match self {
            Backend::Ripopt => "ripopt",
            Backend::Ipopt => "ipopt",
        }
    }

    /// Parses a name.
    pub fn from_name(s: &str) -> Option<Self> {
        match s {
            "ripopt" => Some(Backend::Ripopt),
            "ipopt" => Some(Backend::Ipopt),
            _ => None,
        }
    }
}

/// How the Hessian of the Lagrangian is obtained.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum HessianMode {
    /// Exact, from second-order dual numbers.
    #[default]
    Exact,
    /// Limited-memory BFGS approximation by the solver.
    LimitedMemory,
}

impl HessianMode {
    /// Every mode.
    pub const ALL: [HessianMode; 2] = [HessianMode::Exact, HessianMode::LimitedMemory];

    /// The name used on the command line and in files.
    pub fn name(&self) -> &'static str {
        match self {
            HessianMode::Exact => "exact",
            HessianMode::LimitedMemory => "limited-memory",
        }
    }
}

/// Settings of one NLP solve (may change between solves of one transcription).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SolverSettings {
    /// Backend.
    pub backend: Backend,
    /// Convergence tolerance (scaled KKT error).
    pub tolerance: f64,
    /// Tolerance on the constraint violation for convergence.
    pub constraint_tolerance: f64,
    /// Maximum number of iterations.
    pub max_iterations: usize,
    /// Maximum wall time of the solve, seconds.
    pub max_wall_seconds: f64,
    /// Solver print level (0 silent; 5 one line per iteration).
    pub print_level: u8,
    /// Hessian.
    pub hessian: HessianMode,
    /// Start the constraint multipliers from a least-squares estimate (IPOPT's habit) instead
    /// of zero. Off by default: on the shipped collocation problems zero multipliers took
    /// fewer iterations (see BENCHMARKS.md).
    pub least_squares_multipliers: bool,
    /// Violation above which a stop without convergence counts as "infeasible (suspected)".
    pub infeasibility_threshold: f64,
    /// Adaptive barrier-parameter update (IPOPT's `mu_strategy adaptive`) instead of the
    /// monotone one (both backends' default).
    pub adaptive_barrier: bool,
    /// Write the KKT matrices of chosen iterations (ripopt backend only; see
    /// [`crate::kkt`]).
    #[serde(default)]
    pub kkt_dump: Option<crate::kkt::KktDump>,
}

impl Default for SolverSettings {
    fn default() -> Self {
        Self {
            backend: Backend::Ripopt,
            tolerance: 1e-8,
            constraint_tolerance: 1e-8,
            max_iterations: 1000,
            max_wall_seconds: 600.0,
            print_level: 0,
            hessian: HessianMode::Exact,
            infeasibility_threshold: 1e-4,
            least_squares_multipliers: false,
            adaptive_barrier: false,
            kkt_dump: None,
        }
    }
}

impl SolverSettings {
    /// Checks every field, naming the first one out of range.
    pub fn validate(&self) -> Result<(), OcpError> {
        let pos = |name: &'static str, v: f64| {
            if v > 0.0 && v.is_finite() {
                Ok(())
            } else {
                Err(OcpError::InvalidSetting {
                    name,
                    value: v.to_string(),
                    accepted: "a finite number greater than zero",
                })
            }
        };
        pos("tolerance", self.tolerance)?;
        pos("constraint_tolerance", self.constraint_tolerance)?;
        pos("max_wall_seconds", self.max_wall_seconds)?;
        pos("infeasibility_threshold", self.infeasibility_threshold)?;
        if self
            .kkt_dump
            .as_ref()
            .is_some_and(|d| d.iterations.is_empty())
        {
            return Err(OcpError::InvalidSetting {
                name: "kkt_dump.iterations",
                value: "[]".into(),
                accepted: "at least one iteration to write",
            });
        }
        if self.max_iterations == 0 {
            return Err(OcpError::InvalidSetting {
                name: "max_iterations",
                value: "0".into(),
                accepted: "at least 1",
            });
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mesh_checks() {
        assert!(Mesh::Uniform(0).fractions().is_err());
        assert_eq!(Mesh::Uniform(2).fractions().unwrap(), vec![0.0, 0.5, 1.0]);
        assert!(Mesh::Fractions(vec![0.0, 0.6, 0.4, 1.0])
            .fractions()
            .is_err());
        assert!(Mesh::Fractions(vec![0.1, 1.0]).fractions().is_err());
        assert!(Mesh::Fractions(vec![0.0, 0.3, 1.0]).fractions().is_ok());
    }

    #[test]
    fn settings_checks() {
        let mut s = SolverSettings::default();
        assert!(s.validate().is_ok());
        s.tolerance = -1.0;
        let e = s.validate().unwrap_err().to_string();
        assert!(e.contains("tolerance"), "{e}");
    }
}

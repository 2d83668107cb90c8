//! Whether a static equilibrium is stable, from the eigenvalues of its stiffness (the
//! Hessian of the potential energy): all positive is stable, a near-zero one means not
//! unique, a negative one (wrong inertia) unstable.

use crate::linalg::{symmetric_eigen, Matrix};

/// How the equilibrium found behaves under small displacements.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Stability {
    /// Stiffness positive definite: an isolated, stable equilibrium.
    Stable,
    /// A stiffness eigenvalue is near zero: not unique along that mode.
    Singular {
        /// The coordinate with the largest share of the soft mode.
        along: String,
    },
    /// Negative stiffness eigenvalues: the equilibrium is unstable (a free fall cannot
    /// come to rest there).
    Unstable {
        /// How many eigenvalues are negative.
        negative: usize,
        /// The coordinate with the largest share of the most unstable mode.
        along: String,
    },
}

/// Eigenvalues (ascending) of the symmetric part of `k` and the classification; `names`
/// label `k`'s rows (for the coordinate with the largest share of a soft mode).
pub(crate) fn classify(k: &Matrix, names: &[String]) -> (Vec<f64>, Stability) {
    let (eigenvalues, vectors) = symmetric_eigen(k);
    let emax = eigenvalues.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    let main = |col: usize| {
        let k = (0..vectors.len())
            .max_by(|&a, &b| vectors[a][col].abs().total_cmp(&vectors[b][col].abs()))
            .unwrap_or(0);
        names.get(k).cloned().unwrap_or_default()
    };
    let negative = eigenvalues.iter().filter(|&&e| e < -1e-9 * emax).count();
    let stability = if negative > 0 {
        Stability::Unstable {
            negative,
            along: main(0),
        }
    } else if eigenvalues.first().is_some_and(|&e| e <= 1e-9 * emax) {
        Stability::Singular { along: main(0) }
    } else {
        Stability::Stable
    };
    (eigenvalues, stability)
}

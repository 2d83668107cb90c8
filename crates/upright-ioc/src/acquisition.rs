//! Acquisition functions for minimisation: expected improvement (plain and "plus"), lower
//! confidence bound.

use serde::{Deserialize, Serialize};

/// How the next point is chosen.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Acquisition {
    /// Expected improvement over the best observed value.
    ExpectedImprovement,
    /// Expected improvement with MATLAB `bayesopt`'s over-exploitation check: when the
    /// chosen point's predictive standard deviation is below `exploration_ratio` times the
    /// noise standard deviation, the noise is raised (multiplied by the iteration count)
    /// and the point chosen again.
    ExpectedImprovementPlus {
        /// The ratio `t_σ` (MATLAB's default 0.5).
        exploration_ratio: f64,
    },
    /// Lower confidence bound `μ - κ σ`.
    LowerConfidenceBound {
        /// κ.
        kappa: f64,
    },
}

impl Default for Acquisition {
    fn default() -> Self {
        Acquisition::ExpectedImprovementPlus {
            exploration_ratio: 0.5,
        }
    }
}

/// Standard normal density.
fn pdf(z: f64) -> f64 {
    (-0.5 * z * z).exp() / (2.0 * std::f64::consts::PI).sqrt()
}

/// Standard normal distribution function, from a rational Chebyshev fit of erfc
/// (fractional error below 1.2e-7 everywhere).
pub fn cdf(z: f64) -> f64 {
    let x = -z / std::f64::consts::SQRT_2;
    let a = x.abs();
    let t = 1.0 / (1.0 + 0.5 * a);
    let poly = -a * a - 1.265_512_23
        + t * (1.000_023_68
            + t * (0.374_091_96
                + t * (0.096_784_18
                    + t * (-0.186_288_06
                        + t * (0.278_868_07
                            + t * (-1.135_203_98
                                + t * (1.488_515_87 + t * (-0.822_152_23 + t * 0.170_872_77))))))));
    let erfc = t * poly.exp();
    let e = if x >= 0.0 { erfc } else { 2.0 - erfc };
    0.5 * e
}

/// Expected improvement below `best` of a normal prediction `(mean, std)`.
pub fn expected_improvement(mean: f64, std: f64, best: f64) -> f64 {
    if std <= 0.0 {
        return (best - mean).max(0.0);
    }
    let d = best - mean;
    let z = d / std;
    (d * cdf(z) + std * pdf(z)).max(0.0)
}

/// The value to *minimise* for a prediction (negated EI, or the LCB).
pub fn score(acq: Acquisition, mean: f64, std: f64, best: f64) -> f64 {
    match acq {
        Acquisition::ExpectedImprovement | Acquisition::ExpectedImprovementPlus { .. } => {
            -expected_improvement(mean, std, best)
        }
        Acquisition::LowerConfidenceBound { kappa } => mean - kappa * std,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cdf_known_values() {
        assert!((cdf(0.0) - 0.5).abs() < 1e-7);
        assert!((cdf(1.0) - 0.841_344_746).abs() < 1e-7);
        assert!((cdf(-2.0) - 0.022_750_132).abs() < 1e-7);
    }

    #[test]
    fn ei_grows_with_uncertainty_and_improvement() {
        assert!(expected_improvement(1.0, 1.0, 0.0) < expected_improvement(1.0, 2.0, 0.0));
        assert!(expected_improvement(1.0, 1.0, 0.0) < expected_improvement(0.5, 1.0, 0.0));
        assert_eq!(expected_improvement(1.0, 0.0, 2.0), 1.0);
    }
}

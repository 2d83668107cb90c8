//! OpenSim `LinearFunction`.

use super::Eval;
use upright_scalar::Scalar;

/// `f(x) = slope x + intercept` (OpenSim's `coefficients` are `slope intercept`).
#[derive(Clone, Debug, PartialEq)]
pub struct Linear {
    /// Slope.
    pub slope: f64,
    /// Intercept.
    pub intercept: f64,
}

impl Linear {
    /// Value and derivatives at `x`.
    pub fn eval<S: Scalar>(&self, x: S) -> Eval<S> {
        Eval {
            f: x * self.slope + self.intercept,
            d1: S::cst(self.slope),
            d2: S::zero(),
        }
    }
}

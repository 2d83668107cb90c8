//! OpenSim `Constant`.

use super::Eval;
use upright_scalar::Scalar;

/// `f(x) = value`.
#[derive(Clone, Debug, PartialEq)]
pub struct Constant {
    /// The constant value.
    pub value: f64,
}

impl Constant {
    /// Value and derivatives (zero) at `x`.
    pub fn eval<S: Scalar>(&self, _x: S) -> Eval<S> {
        Eval {
            f: S::cst(self.value),
            d1: S::zero(),
            d2: S::zero(),
        }
    }
}

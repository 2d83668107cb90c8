//! OpenSim `MultiplierFunction`.

use super::{Eval, Function};
use upright_scalar::Scalar;

/// `f(x) = scale g(x)`.
#[derive(Clone, Debug, PartialEq)]
pub struct Multiplier {
    /// The wrapped function g.
    pub inner: Box<Function>,
    /// The factor.
    pub scale: f64,
}

impl Multiplier {
    /// Value and derivatives at `x`.
    pub fn eval<S: Scalar>(&self, x: S) -> Eval<S> {
        let g = self.inner.eval(x);
        Eval {
            f: g.f * self.scale,
            d1: g.d1 * self.scale,
            d2: g.d2 * self.scale,
        }
    }
}

//! OpenSim `PiecewiseLinearFunction`.

use super::{find_interval, Eval};
use upright_scalar::Scalar;

/// Linear interpolation through the points; outside them it continues the end segments.
#[derive(Clone, Debug, PartialEq)]
pub struct PiecewiseLinear {
    x: Vec<f64>,
    y: Vec<f64>,
}

impl PiecewiseLinear {
    /// Through the points `(x[i], y[i])`; `x` strictly increasing, at least two points
    /// (checked by the reader).
    pub fn new(x: Vec<f64>, y: Vec<f64>) -> Self {
        Self { x, y }
    }

    /// Value and derivatives at `v`.
    pub fn eval<S: Scalar>(&self, v: S) -> Eval<S> {
        let k = find_interval(&self.x, v.value());
        let slope = (self.y[k + 1] - self.y[k]) / (self.x[k + 1] - self.x[k]);
        Eval {
            f: (v - self.x[k]) * slope + self.y[k],
            d1: S::cst(slope),
            d2: S::zero(),
        }
    }
}

//! Functions of one coordinate, as OpenSim's `Function` classes evaluate them.
//!
//! Each evaluates its value and first two derivatives at once, in any scalar, so joint
//! kinematics and coupled coordinates get exact velocities and accelerations.

mod constant;
mod linear;
mod multiplier;
mod piecewise_linear;
mod polynomial;
mod simm_spline;

pub use constant::Constant;
pub use linear::Linear;
pub use multiplier::Multiplier;
pub use piecewise_linear::PiecewiseLinear;
pub use polynomial::Polynomial;
pub use simm_spline::SimmSpline;

use upright_scalar::Scalar;

/// Value and first and second derivative of a function at a point.
#[derive(Clone, Copy, Debug)]
pub struct Eval<S> {
    /// f(x).
    pub f: S,
    /// f'(x).
    pub d1: S,
    /// f''(x).
    pub d2: S,
}

/// One of the supported OpenSim functions of a single argument.
#[derive(Clone, Debug, PartialEq)]
pub enum Function {
    /// `Constant`.
    Constant(Constant),
    /// `LinearFunction`.
    Linear(Linear),
    /// `SimmSpline`.
    SimmSpline(SimmSpline),
    /// `MultiplierFunction`.
    Multiplier(Multiplier),
    /// `PiecewiseLinearFunction`.
    PiecewiseLinear(PiecewiseLinear),
    /// `PolynomialFunction`.
    Polynomial(Polynomial),
}

impl Function {
    /// Value and derivatives at `x`.
    pub fn eval<S: Scalar>(&self, x: S) -> Eval<S> {
        match self {
            Function::Constant(f) => f.eval(x),
            Function::Linear(f) => f.eval(x),
            Function::SimmSpline(f) => f.eval(x),
            Function::Multiplier(f) => f.eval(x),
            Function::PiecewiseLinear(f) => f.eval(x),
            Function::Polynomial(f) => f.eval(x),
        }
    }

    /// Value only.
    pub fn value<S: Scalar>(&self, x: S) -> S {
        self.eval(x).f
    }

    /// True if the function is the identity `f(x) = x` (a plain degree of freedom).
    pub fn is_identity(&self) -> bool {
        matches!(self, Function::Linear(l) if l.slope == 1.0 && l.intercept == 0.0)
    }
}

/// Index `k` of the interval `[x[k], x[k+1]]` holding `v` (clamped to the end intervals);
/// `x` is sorted, with at least two knots.
pub(crate) fn find_interval(x: &[f64], v: f64) -> usize {
    let n = x.len();
    if n < 3 || v <= x[1] {
        return 0;
    }
    if v >= x[n - 2] {
        return n - 2;
    }
    // Largest k with x[k] <= v.
    x.partition_point(|&xk| xk <= v)
        .saturating_sub(1)
        .min(n - 2)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn intervals() {
        let x = [0.0, 1.0, 2.0, 3.0];
        assert_eq!(find_interval(&x, -1.0), 0);
        assert_eq!(find_interval(&x, 0.5), 0);
        assert_eq!(find_interval(&x, 1.5), 1);
        assert_eq!(find_interval(&x, 2.5), 2);
        assert_eq!(find_interval(&x, 9.0), 2);
    }
}

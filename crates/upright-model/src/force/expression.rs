//! `ExpressionBasedCoordinateForce`: a generalised force on a coordinate given by a
//! formula in its value `q` and speed `qdot`.

use crate::expression::{Expression, ExpressionError};
use upright_scalar::Scalar;

/// The variables of the formula, in the order [`Expression::eval`] takes them.
pub const COORDINATE_FORCE_VARIABLES: [&str; 2] = ["q", "qdot"];

/// A generalised force `F = f(q, qdot)` on one coordinate (N·m for a rotational
/// coordinate, with `q` in rad and `qdot` in rad/s; N for a translational one, m and m/s),
/// applied as OpenSim applies it: to the coordinate's own mobility, whether it is
/// independent, coupled or locked.
#[derive(Clone, Debug, PartialEq)]
pub struct ExpressionBasedCoordinateForce {
    /// Name in the file.
    pub name: String,
    /// Index of the coordinate.
    pub coordinate: usize,
    expression: Expression,
}

impl ExpressionBasedCoordinateForce {
    /// A force named `name` on coordinate `coordinate` with the formula `expression` (see
    /// [`crate::expression`] for the language) in `q` and `qdot`.
    pub fn new(
        name: impl Into<String>,
        coordinate: usize,
        expression: &str,
    ) -> Result<Self, ExpressionError> {
        Ok(Self {
            name: name.into(),
            coordinate,
            expression: Expression::parse(expression, &COORDINATE_FORCE_VARIABLES)?,
        })
    }

    /// The formula.
    pub fn expression(&self) -> &Expression {
        &self.expression
    }

    /// Generalised force at value `q` and speed `qd`.
    #[inline]
    pub fn force<S: Scalar>(&self, q: S, qd: S) -> S {
        self.expression.eval(&[q, qd])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn double_exponential_with_damping() {
        let text = "-2*exp(5*(q-1)) + 1.5*exp(-4*(q+0.5)) - 0.3*qdot";
        let f = ExpressionBasedCoordinateForce::new("knee_passive", 0, text)
            .unwrap_or_else(|e| panic!("{e}"));
        let (q, qd) = (0.4_f64, -1.2);
        let want = -2.0 * (5.0 * (q - 1.0)).exp() + 1.5 * (-4.0 * (q + 0.5)).exp() - 0.3 * qd;
        assert!((f.force(q, qd) - want).abs() < 1e-14);
        assert_eq!(f.expression().text(), text);
    }

    #[test]
    fn only_q_and_qdot() {
        let e = ExpressionBasedCoordinateForce::new("f", 0, "theta*2").unwrap_err();
        assert!(e.message.contains("the variables are q, qdot"), "{e}");
    }
}

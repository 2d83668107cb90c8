//! OpenSim `PolynomialFunction`.

use super::Eval;
use upright_scalar::Scalar;

/// `f(x) = c[0] x^n + c[1] x^(n-1) + ... + c[n]` (highest power first, as OpenSim and
/// Simbody's `Function::Polynomial` store it).
#[derive(Clone, Debug, PartialEq)]
pub struct Polynomial {
    /// Coefficients, highest power first.
    pub coefficients: Vec<f64>,
}

impl Polynomial {
    /// Value and derivatives at `x` (Horner's scheme carried for f, f', f'').
    pub fn eval<S: Scalar>(&self, x: S) -> Eval<S> {
        let (mut f, mut d1, mut d2) = (S::zero(), S::zero(), S::zero());
        for &c in &self.coefficients {
            d2 = d2 * x + d1 * 2.0;
            d1 = d1 * x + f;
            f = f * x + c;
        }
        Eval { f, d1, d2 }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cubic_and_its_derivatives() {
        // 2x^3 - x + 5
        let p = Polynomial {
            coefficients: vec![2.0, 0.0, -1.0, 5.0],
        };
        let e = p.eval(1.5_f64);
        assert!((e.f - (2.0 * 3.375 - 1.5 + 5.0)).abs() < 1e-14);
        assert!((e.d1 - (6.0 * 2.25 - 1.0)).abs() < 1e-14);
        assert!((e.d2 - 12.0 * 1.5).abs() < 1e-14);
    }
}

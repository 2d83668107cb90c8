//! OpenSim `SimmSpline`: an interpolating cubic spline.
//!
//! The end conditions are not the "natural" ones (zero curvature): as in OpenSim, the third
//! derivative at each end is matched to the one of the cubic through the four end knots
//! (divided differences). Outside the knots the spline continues linearly with the end
//! slope, and its curvature there is zero.

use super::{find_interval, Eval};
use upright_scalar::Scalar;

/// A cubic spline `y_k + b_k t + c_k t^2 + d_k t^3` on each interval, `t = x - x_k`.
#[derive(Clone, Debug, PartialEq)]
pub struct SimmSpline {
    x: Vec<f64>,
    y: Vec<f64>,
    b: Vec<f64>,
    c: Vec<f64>,
    d: Vec<f64>,
}

/// Smallest knot spacing used in the fit (guards coincident knots).
const TINY: f64 = 1.0e-5;

impl SimmSpline {
    /// Fit through `(x[i], y[i])`; `x` increasing, at least two points (the reader checks).
    pub fn new(x: Vec<f64>, y: Vec<f64>) -> Self {
        let n = x.len();
        let (mut b, mut c, mut d) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        if n == 2 {
            let s = (y[1] - y[0]) / (x[1] - x[0]).max(TINY);
            b = vec![s, s];
        } else if n > 2 {
            fit(&x, &y, &mut b, &mut c, &mut d);
        }
        Self { x, y, b, c, d }
    }

    /// The knots.
    pub fn knots(&self) -> (&[f64], &[f64]) {
        (&self.x, &self.y)
    }

    /// Value and derivatives at `v`.
    pub fn eval<S: Scalar>(&self, v: S) -> Eval<S> {
        let n = self.x.len();
        let vv = v.value();
        if vv < self.x[0] {
            let t = v - self.x[0];
            return linear(t * self.b[0] + self.y[0], self.b[0]);
        }
        if vv > self.x[n - 1] {
            let t = v - self.x[n - 1];
            return linear(t * self.b[n - 1] + self.y[n - 1], self.b[n - 1]);
        }
        let k = find_interval(&self.x, vv);
        let t = v - self.x[k];
        let (b, c, d) = (self.b[k], self.c[k], self.d[k]);
        Eval {
            f: ((t * d + c) * t + b) * t + self.y[k],
            d1: (t * (3.0 * d) + 2.0 * c) * t + b,
            d2: t * (6.0 * d) + 2.0 * c,
        }
    }
}

fn linear<S: Scalar>(f: S, slope: f64) -> Eval<S> {
    Eval {
        f,
        d1: S::cst(slope),
        d2: S::zero(),
    }
}

/// Solve the tridiagonal system for the knot curvatures and turn them into interval
/// coefficients (n ≥ 3).
fn fit(x: &[f64], y: &[f64], b: &mut [f64], c: &mut [f64], d: &mut [f64]) {
    let n = x.len();
    let (nm1, nm2) = (n - 1, n - 2);
    // d: interval widths (off-diagonal); b: diagonal; c: right-hand side.
    d[0] = (x[1] - x[0]).max(TINY);
    c[1] = (y[1] - y[0]) / d[0];
    for i in 1..nm1 {
        d[i] = (x[i + 1] - x[i]).max(TINY);
        b[i] = 2.0 * (d[i - 1] + d[i]);
        c[i + 1] = (y[i + 1] - y[i]) / d[i];
        c[i] = c[i + 1] - c[i];
    }
    b[0] = -d[0];
    b[nm1] = -d[nm2];
    c[0] = 0.0;
    c[nm1] = 0.0;
    if n > 3 {
        let w = |a: usize, z: usize| (x[a] - x[z]).max(TINY);
        let c0 = c[2] / w(3, 1) - c[1] / w(2, 0);
        let cn = c[nm2] / w(nm1, n - 3) - c[n - 3] / w(nm2, n - 4);
        c[0] = c0 * d[0] * d[0] / w(3, 0);
        c[nm1] = -cn * d[nm2] * d[nm2] / w(nm1, n - 4);
    }
    for i in 1..n {
        let t = d[i - 1] / b[i - 1];
        b[i] -= t * d[i - 1];
        c[i] -= t * c[i - 1];
    }
    c[nm1] /= b[nm1];
    for i in (0..nm1).rev() {
        c[i] = (c[i] - d[i] * c[i + 1]) / b[i];
    }
    b[nm1] = (y[nm1] - y[nm2]) / d[nm2] + d[nm2] * (c[nm2] + 2.0 * c[nm1]);
    for i in 0..nm1 {
        b[i] = (y[i + 1] - y[i]) / d[i] - d[i] * (c[i + 1] + 2.0 * c[i]);
        d[i] = (c[i + 1] - c[i]) / d[i];
        c[i] *= 3.0;
    }
    c[nm1] *= 3.0;
    d[nm1] = d[nm2];
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolates_knots_and_reproduces_a_cubic() {
        // The end conditions make the fit exact for any cubic.
        let f = |x: f64| 0.5 * x * x * x - x * x + 2.0 * x - 1.0;
        let x: Vec<f64> = (0..7).map(|i| i as f64 * 0.4 - 1.0).collect();
        let y: Vec<f64> = x.iter().map(|&v| f(v)).collect();
        let s = SimmSpline::new(x.clone(), y.clone());
        for (&xi, &yi) in x.iter().zip(&y) {
            assert!((s.eval(xi).f - yi).abs() < 1e-12);
        }
        for v in [-0.93, -0.1, 0.37, 1.21] {
            let e = s.eval(v);
            assert!((e.f - f(v)).abs() < 1e-12, "value at {v}");
            assert!((e.d1 - (1.5 * v * v - 2.0 * v + 2.0)).abs() < 1e-11);
            assert!((e.d2 - (3.0 * v - 2.0)).abs() < 1e-10);
        }
    }

    #[test]
    fn extrapolates_linearly() {
        let s = SimmSpline::new(vec![0.0, 1.0, 2.0, 3.0], vec![0.0, 1.0, 4.0, 9.0]);
        let e = s.eval(4.0_f64);
        let end = s.eval(3.0_f64);
        assert!((e.f - (end.f + end.d1)).abs() < 1e-12);
        assert_eq!(e.d2, 0.0);
    }
}

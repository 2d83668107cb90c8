//! A reference's natural cubic spline evaluated in the goal's number type: the knot
//! interval is chosen at the time's value, its cubic evaluated in the scalar, so dual
//! numbers carry the time derivative where the time is a variable.

use upright_analysis::process::spline::CubicSpline;
use upright_scalar::Scalar;

/// The value of `spline` at `t` (`derivative` false) or its first derivative.
pub fn spline_at<S: Scalar>(spline: &CubicSpline, t: S, derivative: bool) -> S {
    let s = spline.segment(t.value());
    let h = s.t1 - s.t0;
    let a = (S::cst(s.t1) - t) * (1.0 / h);
    let b = (t - S::cst(s.t0)) * (1.0 / h);
    match derivative {
        false => {
            a * s.y0 + b * s.y1 + ((a * a * a - a) * s.m0 + (b * b * b - b) * s.m1) * (h * h / 6.0)
        }
        true => {
            S::cst((s.y1 - s.y0) / h) - (a * a * 3.0 - 1.0) * (h * s.m0 / 6.0)
                + (b * b * 3.0 - 1.0) * (h * s.m1 / 6.0)
        }
    }
}

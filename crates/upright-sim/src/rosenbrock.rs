//! One step of the modified Rosenbrock triple of Shampine and Reichelt (1997, "The MATLAB
//! ODE Suite", the method of MATLAB's `ode23s`): a second-order, L-stable, linearly
//! implicit method with a third-order embedded error estimate and first-same-as-last
//! evaluation.
//!
//! Why this method. Smooth sphere contact is stiff: a light foot on six spheres has
//! normal and friction-damping eigenvalues of hundreds to thousands per second, while
//! the settling we want takes seconds to a minute, so an explicit method's step is held
//! by stability, not accuracy (2 ms for the amputee models sitting, whatever the
//! tolerance). A Rosenbrock method is unconditionally stable,
//! needs no Newton iteration (one LU of `I - h d J` per step, three solves, two new
//! evaluations of `f`), and upright has the exact Jacobian cheaply (one inverse-dynamics
//! pass in duals per chunk; see [`crate::ode`]). L-stability damps the stiff contact
//! modes instead of letting them ring, which is what a search for rest needs; the low
//! order suits the loose tolerances (10⁻³–10⁻⁴) at which only the final state matters
//! (a Rosenbrock step maps a rest state to itself exactly, so the rest posture does not
//! depend on the tolerance).
//!
//! Measured against an explicit Dormand-Prince 5(4) with the same error norm, tolerances
//! and rest test (`examples/integrators.rs`, free fall to rest, rtol 10⁻⁴, atol 10⁻⁶):
//!
//! | case | Rosenbrock | Dormand-Prince |
//! |---|---|---|
//! | healthy, sitting (1.7 s) | 382 steps, 39 ms | 164 steps, 12 ms |
//! | amputee, sitting (3.5 s) | 1212 steps, 74 ms | 1691 steps, 100 ms |
//! | amputee, sitting, rtol 10⁻³ | 526 steps, 27 ms | 1653 steps, 111 ms |
//! | healthy, standing (70 s of rocking) | 1621 steps, 73 ms | 5302 steps, 212 ms |
//!
//! The explicit method wins only where nothing is stiff (healthy sitting, a 30 ms
//! difference); with a light prosthetic foot, or over the long rocking of standing, its
//! step is held by stability (its step count does not fall when the tolerance is loosened)
//! and the Rosenbrock method is 3-4× faster.
//!
//! With `W = I - h d J`, `d = 1/(2 + √2)`, `T = ∂f/∂t`:
//! ```text
//! k1 = W⁻¹ (F0 + h d T)
//! F1 = f(t + h/2, y + h k1 / 2)
//! k2 = W⁻¹ (F1 - k1) + k1
//! y1 = y + h k2,          F2 = f(t + h, y1)
//! k3 = W⁻¹ (F2 - e32 (k2 - F1) - 2 (k1 - F0) + h d T),   e32 = 6 + √2
//! error ≈ h/6 (k1 - 2 k2 + k3)
//! ```

use crate::linalg::{Lu, Matrix};
use crate::ode::Ode;

/// Error tolerances of the integrator: a component passes when
/// `|err_i| ≤ atol + rtol · max(|y_i|, |y1_i|)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tolerance {
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance (rad, m, rad/s, m/s).
    pub atol: f64,
}

/// Result of one attempted step.
#[derive(Clone, Debug)]
pub struct Step {
    /// State at `t + h`.
    pub y: Vec<f64>,
    /// `f(t + h, y)`, the next step's `F0`.
    pub f: Vec<f64>,
    /// Scaled error norm (accept when ≤ 1).
    pub error: f64,
}

const D: f64 = 1.0 / (2.0 + std::f64::consts::SQRT_2);
const E32: f64 = 6.0 + std::f64::consts::SQRT_2;

/// The Jacobian of the step start, reused while `h` is retried after a rejection.
pub struct StartJacobian {
    j: Matrix,
    t: Vec<f64>,
}

impl StartJacobian {
    /// Evaluate at `(t, y)`.
    pub fn new(ode: &mut impl Ode, t: f64, y: &[f64]) -> Option<Self> {
        let (j, t) = ode.jacobian(t, y)?;
        Some(Self { j, t })
    }
}

/// Attempt a step of size `h` from `(t, y)` with `f0 = f(t, y)`. `None` if `W` is
/// singular or `f` cannot be evaluated on the way (the caller shrinks `h`).
pub fn step(
    ode: &mut impl Ode,
    jac: &StartJacobian,
    t: f64,
    y: &[f64],
    f0: &[f64],
    h: f64,
    tol: Tolerance,
) -> Option<Step> {
    let n = y.len();
    let hd = h * D;
    let w: Matrix = (0..n)
        .map(|i| {
            (0..n)
                .map(|k| f64::from(u8::from(i == k)) - hd * jac.j[i][k])
                .collect()
        })
        .collect();
    let lu = Lu::new(w)?;
    let rhs1: Vec<f64> = (0..n).map(|i| f0[i] + hd * jac.t[i]).collect();
    let k1 = lu.solve(&rhs1);
    let y_half: Vec<f64> = (0..n).map(|i| y[i] + 0.5 * h * k1[i]).collect();
    let f1 = ode.rhs(t + 0.5 * h, &y_half)?;
    let rhs2: Vec<f64> = (0..n).map(|i| f1[i] - k1[i]).collect();
    let k2: Vec<f64> = lu
        .solve(&rhs2)
        .into_iter()
        .zip(&k1)
        .map(|(a, b)| a + b)
        .collect();
    let y1: Vec<f64> = (0..n).map(|i| y[i] + h * k2[i]).collect();
    let f2 = ode.rhs(t + h, &y1)?;
    let rhs3: Vec<f64> = (0..n)
        .map(|i| f2[i] - E32 * (k2[i] - f1[i]) - 2.0 * (k1[i] - f0[i]) + hd * jac.t[i])
        .collect();
    let k3 = lu.solve(&rhs3);
    let mut error: f64 = 0.0;
    for i in 0..n {
        let e = h / 6.0 * (k1[i] - 2.0 * k2[i] + k3[i]);
        let sc = tol.atol + tol.rtol * y[i].abs().max(y1[i].abs());
        error = error.max((e / sc).abs());
    }
    if !error.is_finite() {
        error = f64::INFINITY;
    }
    Some(Step {
        y: y1,
        f: f2,
        error,
    })
}

/// The next step size after an error of `error` with size `h` (order-2 controller with
/// safety factor 0.8, growth limited to ×5, shrinkage to ×0.2).
pub fn next_step_size(h: f64, error: f64) -> f64 {
    let factor = if error == 0.0 {
        5.0
    } else {
        (0.8 * error.powf(-1.0 / 3.0)).clamp(0.2, 5.0)
    };
    h * factor
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Prothero-Robinson: y' = -λ (y - cos t) - sin t, solution y = cos t.
    struct Pr(f64);
    impl Ode for Pr {
        fn dim(&self) -> usize {
            1
        }
        fn rhs(&mut self, t: f64, y: &[f64]) -> Option<Vec<f64>> {
            Some(vec![-self.0 * (y[0] - t.cos()) - t.sin()])
        }
        fn jacobian(&mut self, t: f64, _y: &[f64]) -> Option<(Matrix, Vec<f64>)> {
            Some((vec![vec![-self.0]], vec![-self.0 * t.sin() - t.cos()]))
        }
    }

    fn integrate(lambda: f64, h: f64) -> f64 {
        let mut ode = Pr(lambda);
        let tol = Tolerance {
            rtol: 1.0,
            atol: 1.0,
        };
        let (mut t, mut y) = (0.0, vec![1.0]);
        let mut f = ode.rhs(t, &y).unwrap_or_default();
        while t < 1.0 - 1e-12 {
            let Some(j) = StartJacobian::new(&mut ode, t, &y) else {
                return f64::NAN;
            };
            let Some(s) = step(&mut ode, &j, t, &y, &f, h, tol) else {
                return f64::NAN;
            };
            (y, f) = (s.y, s.f);
            t += h;
        }
        (y[0] - 1.0_f64.cos()).abs()
    }

    #[test]
    fn second_order_on_a_mild_problem() {
        let (e1, e2) = (integrate(1.0, 0.02), integrate(1.0, 0.01));
        let order = (e1 / e2).log2();
        assert!((1.8..2.4).contains(&order), "order {order}: {e1} {e2}");
    }

    #[test]
    fn stable_and_accurate_when_very_stiff() {
        // λ h = 10⁴: an explicit method would blow up.
        let e = integrate(1e6, 0.01);
        assert!(e < 1e-5, "error {e}");
    }
}

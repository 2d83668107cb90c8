//! Bound-constrained nonlinear least squares: minimise ½‖r(x)‖² with lo ≤ x ≤ hi by
//! Levenberg-Marquardt steps on the variables not held at a bound (a bound holds a
//! variable when the gradient pushes it outward), each step projected onto the box.
//! Knows nothing of what the residuals mean.

/// A residual function with its Jacobian.
pub trait Residuals {
    /// Number of variables.
    fn n_vars(&self) -> usize;
    /// Number of residuals.
    fn n_residuals(&self) -> usize;
    /// Residuals at `x` into `r`; with `jac`, also their Jacobian, row-major
    /// (`n_residuals` × `n_vars`).
    fn eval(&mut self, x: &[f64], r: &mut [f64], jac: Option<&mut [f64]>);
}

/// Stopping rules.
#[derive(Clone, Copy, Debug)]
pub struct Options {
    /// Most iterations (Jacobian evaluations).
    pub max_iterations: usize,
    /// Converged when no free variable's gradient exceeds this, relative to 1 + cost.
    pub gradient_tolerance: f64,
    /// Converged when a step changes no variable by more than this (absolute, in the
    /// variables' units, plus this times the variable's size).
    pub step_tolerance: f64,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            max_iterations: 200,
            gradient_tolerance: 1e-10,
            step_tolerance: 1e-9,
        }
    }
}

/// Why a solve stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stop {
    /// The projected gradient vanished.
    Gradient,
    /// Steps stopped moving the variables.
    Step,
    /// The iteration limit came first.
    Iterations,
    /// The residuals or their Jacobian were not finite, or no damping gave a step.
    Failed,
}

/// The outcome of a solve.
#[derive(Clone, Debug)]
pub struct Outcome {
    /// The variables at the end.
    pub x: Vec<f64>,
    /// ½‖r‖² at the end.
    pub cost: f64,
    /// Jacobian evaluations.
    pub iterations: usize,
    /// Why it stopped.
    pub stop: Stop,
}

impl Outcome {
    /// Whether the solve converged (gradient or step test).
    pub fn converged(&self) -> bool {
        matches!(self.stop, Stop::Gradient | Stop::Step)
    }
}

/// Minimise ½‖r(x)‖² over `lo ≤ x ≤ hi` from `x0` (moved into the box first).
pub fn minimise(
    f: &mut impl Residuals,
    x0: &[f64],
    lo: &[f64],
    hi: &[f64],
    options: Options,
) -> Outcome {
    let (n, m) = (f.n_vars(), f.n_residuals());
    let clamp = |x: &mut [f64]| {
        for i in 0..n {
            x[i] = x[i].max(lo[i]).min(hi[i]);
        }
    };
    let mut x = x0.to_vec();
    clamp(&mut x);
    let mut r = vec![0.0; m];
    let mut jac = vec![0.0; m * n];
    f.eval(&x, &mut r, Some(&mut jac));
    let mut cost = half_square(&r);
    let (mut g, mut a) = (vec![0.0; n], vec![0.0; n * n]);
    normal_equations(&jac, &r, m, n, &mut g, &mut a);
    let mut mu = 1e-8 * (0..n).map(|i| a[i * n + i]).fold(0.0, f64::max).max(1e-12);
    let mut nu = 2.0;
    let mut iterations = 1;
    let (mut x_new, mut r_new) = (vec![0.0; n], vec![0.0; m]);
    let mut free = vec![false; n];
    let mut system = Vec::new();
    let mut rhs = Vec::new();
    loop {
        if !cost.is_finite() || g.iter().any(|v| !v.is_finite()) {
            return Outcome {
                x,
                cost,
                iterations,
                stop: Stop::Failed,
            };
        }
        // Variables a bound holds: at the bound with the gradient pointing outward.
        let mut largest: f64 = 0.0;
        for i in 0..n {
            free[i] = !((x[i] <= lo[i] && g[i] > 0.0) || (x[i] >= hi[i] && g[i] < 0.0));
            if free[i] {
                largest = largest.max(g[i].abs());
            }
        }
        if largest <= options.gradient_tolerance * (1.0 + cost) {
            return Outcome {
                x,
                cost,
                iterations,
                stop: Stop::Gradient,
            };
        }
        if iterations >= options.max_iterations {
            return Outcome {
                x,
                cost,
                iterations,
                stop: Stop::Iterations,
            };
        }
        // Damped normal equations on the free variables (Marquardt's diagonal scaling,
        // floored so that a variable the residuals do not see still gets a step).
        let idx: Vec<usize> = (0..n).filter(|&i| free[i]).collect();
        let k = idx.len();
        system.clear();
        system.resize(k * k, 0.0);
        rhs.clear();
        for (p, &i) in idx.iter().enumerate() {
            for (q, &j) in idx.iter().enumerate() {
                system[p * k + q] = a[i * n + j];
            }
            system[p * k + p] += mu * a[i * n + i].max(1e-9);
            rhs.push(-g[i]);
        }
        if !cholesky_solve(&mut system, &mut rhs, k) {
            mu *= nu;
            nu *= 2.0;
            if !mu.is_finite() {
                return Outcome {
                    x,
                    cost,
                    iterations,
                    stop: Stop::Failed,
                };
            }
            continue;
        }
        x_new.copy_from_slice(&x);
        for (p, &i) in idx.iter().enumerate() {
            x_new[i] += rhs[p];
        }
        clamp(&mut x_new);
        let moved =
            (0..n).all(|i| (x_new[i] - x[i]).abs() <= options.step_tolerance * (1.0 + x[i].abs()));
        if moved {
            return Outcome {
                x,
                cost,
                iterations,
                stop: Stop::Step,
            };
        }
        f.eval(&x_new, &mut r_new, None);
        let cost_new = half_square(&r_new);
        // Decrease the quadratic model predicts for the projected step.
        let mut predicted = 0.0;
        for i in 0..n {
            let si = x_new[i] - x[i];
            let mut asi = 0.0;
            for j in 0..n {
                asi += a[i * n + j] * (x_new[j] - x[j]);
            }
            predicted -= si * (g[i] + 0.5 * asi);
        }
        if cost_new < cost && predicted > 0.0 {
            let rho = (cost - cost_new) / predicted;
            std::mem::swap(&mut x, &mut x_new);
            f.eval(&x, &mut r, Some(&mut jac));
            cost = half_square(&r);
            normal_equations(&jac, &r, m, n, &mut g, &mut a);
            iterations += 1;
            mu *= (1.0 - (2.0 * rho - 1.0).powi(3)).max(1.0 / 3.0);
            nu = 2.0;
        } else {
            mu *= nu;
            nu *= 2.0;
            if !mu.is_finite() {
                return Outcome {
                    x,
                    cost,
                    iterations,
                    stop: Stop::Failed,
                };
            }
        }
    }
}

fn half_square(r: &[f64]) -> f64 {
    0.5 * r.iter().map(|v| v * v).sum::<f64>()
}

/// Gradient `Jᵀr` and Gauss-Newton matrix `JᵀJ`.
fn normal_equations(jac: &[f64], r: &[f64], m: usize, n: usize, g: &mut [f64], a: &mut [f64]) {
    g.iter_mut().for_each(|v| *v = 0.0);
    a.iter_mut().for_each(|v| *v = 0.0);
    for row in 0..m {
        let jr = &jac[row * n..(row + 1) * n];
        let ri = r[row];
        for i in 0..n {
            let ji = jr[i];
            if ji == 0.0 {
                continue;
            }
            g[i] += ji * ri;
            for j in i..n {
                a[i * n + j] += ji * jr[j];
            }
        }
    }
    for i in 0..n {
        for j in 0..i {
            a[i * n + j] = a[j * n + i];
        }
    }
}

/// Solves `A x = b` in place for a symmetric positive definite `A` (k × k, row-major);
/// false when `A` is not positive definite.
fn cholesky_solve(a: &mut [f64], b: &mut [f64], k: usize) -> bool {
    for j in 0..k {
        let mut d = a[j * k + j];
        for p in 0..j {
            d -= a[j * k + p] * a[j * k + p];
        }
        if d <= 0.0 || !d.is_finite() {
            return false;
        }
        let d = d.sqrt();
        a[j * k + j] = d;
        for i in j + 1..k {
            let mut s = a[i * k + j];
            for p in 0..j {
                s -= a[i * k + p] * a[j * k + p];
            }
            a[i * k + j] = s / d;
        }
    }
    for i in 0..k {
        let mut s = b[i];
        for p in 0..i {
            s -= a[i * k + p] * b[p];
        }
        b[i] = s / a[i * k + i];
    }
    for i in (0..k).rev() {
        let mut s = b[i];
        for p in i + 1..k {
            s -= a[p * k + i] * b[p];
        }
        b[i] = s / a[i * k + i];
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Rosenbrock's valley as residuals (10 (y - x²), 1 - x): minimum at (1, 1).
    struct Rosenbrock;

    impl Residuals for Rosenbrock {
        fn n_vars(&self) -> usize {
            2
        }
        fn n_residuals(&self) -> usize {
            2
        }
        fn eval(&mut self, x: &[f64], r: &mut [f64], jac: Option<&mut [f64]>) {
            r[0] = 10.0 * (x[1] - x[0] * x[0]);
            r[1] = 1.0 - x[0];
            if let Some(j) = jac {
                j.copy_from_slice(&[-20.0 * x[0], 10.0, -1.0, 0.0]);
            }
        }
    }

    #[test]
    fn finds_the_unconstrained_minimum() {
        let inf = f64::INFINITY;
        let out = minimise(
            &mut Rosenbrock,
            &[-1.2, 1.0],
            &[-inf; 2],
            &[inf; 2],
            Options::default(),
        );
        assert!(out.converged(), "{out:?}");
        assert!(
            (out.x[0] - 1.0).abs() < 1e-9 && (out.x[1] - 1.0).abs() < 1e-9,
            "{out:?}"
        );
    }

    /// Residuals that turn NaN away from the start.
    struct Poisoned;

    impl Residuals for Poisoned {
        fn n_vars(&self) -> usize {
            1
        }
        fn n_residuals(&self) -> usize {
            1
        }
        fn eval(&mut self, x: &[f64], r: &mut [f64], jac: Option<&mut [f64]>) {
            r[0] = if x[0] > 0.5 { f64::NAN } else { x[0] - 3.0 };
            if let Some(j) = jac {
                j[0] = if x[0] > 0.5 { f64::NAN } else { 1.0 };
            }
        }
    }

    #[test]
    fn non_finite_residuals_end_in_failure_not_convergence() {
        // Started where the residuals are NaN: a failure, not a converged point. (Started
        // at 0 it stops at the edge of the NaN region, x = 0.5, by the step rule: steps
        // into NaN are refused like steps that raise the cost.)
        let inf = f64::INFINITY;
        let out = minimise(&mut Poisoned, &[1.0], &[-inf], &[inf], Options::default());
        assert_eq!(out.stop, Stop::Failed);
        assert!(!out.converged());
    }

    #[test]
    fn stops_on_an_active_bound_with_the_constrained_minimum() {
        // With x <= 0.5 the minimum is on the bound, at y = x² = 0.25.
        let inf = f64::INFINITY;
        let out = minimise(
            &mut Rosenbrock,
            &[-1.2, 1.0],
            &[-inf; 2],
            &[0.5, inf],
            Options::default(),
        );
        assert!(out.converged(), "{out:?}");
        assert_eq!(out.x[0], 0.5);
        assert!((out.x[1] - 0.25).abs() < 1e-9, "{out:?}");
        assert!((out.cost - 0.125).abs() < 1e-12, "{out:?}");
    }
}

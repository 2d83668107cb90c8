//! The first-order system `y' = f(t, y)` of a [`System`], `y = (q_f, u_f)`,
//! `f = (u_f, a_f)`, and its exact Jacobian.
//!
//! Accelerations solve `R(t, q_f, u_f, a_f) = M_ff a_f + R(t, q_f, u_f, 0) = 0`. Their
//! derivatives follow from differentiating `R(t, q, u, a(t, q, u)) = 0`:
//! `∂a/∂x = -M_ff⁻¹ ∂R/∂x` at fixed `a`, so the Jacobian costs one inverse-dynamics pass
//! in duals per chunk of `2 n_f + 1` directions (`q_f`, `u_f` and time), not a
//! differentiated mass-matrix solve.

use crate::jacobian::{jacobian, Dual};
use crate::linalg::{Lu, Matrix};
use crate::system::System;
use upright_model::dynamics::InverseDynamics;
use upright_model::Scalar;

/// An ODE with a Jacobian, as the integrator sees it.
pub trait Ode {
    /// Dimension of the state.
    fn dim(&self) -> usize;
    /// `f(t, y)`; `None` if it cannot be evaluated (singular mass matrix).
    fn rhs(&mut self, t: f64, y: &[f64]) -> Option<Vec<f64>>;
    /// `(∂f/∂y, ∂f/∂t)` at `(t, y)`; `None` if it cannot be evaluated or is not finite.
    fn jacobian(&mut self, t: f64, y: &[f64]) -> Option<(Matrix, Vec<f64>)>;
}

/// The equations of motion of a [`System`] with their evaluation storage.
pub struct Dynamics<'s> {
    sys: &'s System,
    /// Storage of the last `f64` evaluation: after [`Ode::rhs`] it holds that state's
    /// contact forces and the generalised forces the locks carry.
    pub ws: InverseDynamics<f64>,
    wd: InverseDynamics<Dual>,
    /// Evaluations of `f` so far.
    pub rhs_count: usize,
    /// Jacobian evaluations so far.
    pub jacobian_count: usize,
}

impl<'s> Dynamics<'s> {
    /// The equations of motion of `sys`.
    pub fn new(sys: &'s System) -> Self {
        Self {
            sys,
            ws: InverseDynamics::workspace(),
            wd: InverseDynamics::workspace(),
            rhs_count: 0,
            jacobian_count: 0,
        }
    }

    /// The system.
    pub fn system(&self) -> &System {
        self.sys
    }

    /// Accelerations at `(t, q_f, u_f)` and the factored free mass matrix.
    fn accelerations(&mut self, t: f64, y: &[f64]) -> Option<(Vec<f64>, Lu)> {
        let nf = self.sys.nfree();
        let (qf, uf) = y.split_at(nf);
        let m = self.sys.mass_matrix(t, qf, &mut self.ws);
        let lu = Lu::new(m)?;
        let r = self.sys.residual(t, qf, uf, &vec![0.0; nf], &mut self.ws);
        let a: Vec<f64> = lu.solve(&r).into_iter().map(|x| -x).collect();
        Some((a, lu))
    }
}

impl Ode for Dynamics<'_> {
    fn dim(&self) -> usize {
        2 * self.sys.nfree()
    }

    fn rhs(&mut self, t: f64, y: &[f64]) -> Option<Vec<f64>> {
        self.rhs_count += 1;
        let nf = self.sys.nfree();
        let (a, _) = self.accelerations(t, y)?;
        let mut f = y[nf..].to_vec();
        f.extend(a);
        Some(f)
    }

    fn jacobian(&mut self, t: f64, y: &[f64]) -> Option<(Matrix, Vec<f64>)> {
        self.jacobian_count += 1;
        let nf = self.sys.nfree();
        let (a, lu) = self.accelerations(t, y)?;
        let ad: Vec<Dual> = a.iter().map(|&v| Dual::cst(v)).collect();
        let mut x = y.to_vec();
        x.push(t);
        let sys = self.sys;
        let wd = &mut self.wd;
        let (_, dr) = jacobian(&x, |x| {
            sys.residual(x[2 * nf], &x[..nf], &x[nf..2 * nf], &ad, wd)
        });
        // da/dx = -M⁻¹ dR/dx, column by column.
        let n = 2 * nf;
        let mut jac = vec![vec![0.0; n]; n];
        for (i, row) in jac.iter_mut().take(nf).enumerate() {
            row[nf + i] = 1.0;
        }
        let mut ft = vec![0.0; n];
        for j in 0..=n {
            let col: Vec<f64> = dr.iter().map(|r| r[j]).collect();
            let da = lu.solve(&col);
            for (i, v) in da.into_iter().enumerate() {
                if j < n {
                    jac[nf + i][j] = -v;
                } else {
                    ft[nf + i] = -v;
                }
            }
        }
        let finite = jac.iter().flatten().chain(&ft).all(|v| v.is_finite());
        finite.then_some((jac, ft))
    }
}

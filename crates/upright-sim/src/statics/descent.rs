//! The pieces of the modified Newton iteration: the residual and stiffness on the
//! unknowns, the descent direction and the line search on the potential energy.

use crate::jacobian::{jacobian, Dual};
use crate::linalg::{max_abs, symmetric_eigen, Matrix};
use crate::system::System;
use upright_model::dynamics::InverseDynamics;

/// Residual and stiffness on the free coordinates, with those in `fixed` held.
pub(crate) struct Problem<'a> {
    pub sys: &'a System,
    pub base: Vec<f64>,
    pub active: Vec<usize>,
    pub ws: InverseDynamics<f64>,
    pub wd: InverseDynamics<Dual>,
}

impl Problem<'_> {
    pub fn qf(&self, x: &[f64]) -> Vec<f64> {
        let mut qf = self.base.clone();
        for (k, &i) in self.active.iter().enumerate() {
            qf[i] = x[k];
        }
        qf
    }

    pub fn residual(&mut self, x: &[f64]) -> Vec<f64> {
        let qf = self.qf(x);
        let z = vec![0.0; qf.len()];
        let r = self.sys.residual(0.0, &qf, &z, &z, &mut self.ws);
        self.active.iter().map(|&i| r[i]).collect()
    }

    pub fn stiffness(&mut self, x: &[f64]) -> (Vec<f64>, Vec<Vec<f64>>) {
        let (sys, base, active, wd) = (self.sys, &self.base, &self.active, &mut self.wd);
        jacobian(x, |x| {
            let mut qf: Vec<_> = base.iter().map(|&v| Dual::from(v)).collect();
            for (k, &i) in active.iter().enumerate() {
                qf[i] = x[k];
            }
            let z = vec![Dual::from(0.0); qf.len()];
            let t = Dual::from(0.0);
            let r = sys.residual(t, &qf, &z, &z, wd);
            active.iter().map(|&i| r[i]).collect()
        })
    }
}

/// The modified Newton step `-K̃⁻¹ R`, `K̃` the stiffness with its eigenvalues replaced
/// by their absolute values (at least `1e-8` of the largest): the Newton step where `K`
/// is positive definite, a descent direction of the potential energy everywhere. Scaled
/// so no coordinate moves more than `cap`. Also says whether it is the pure Newton step
/// (`K` positive definite). `None` if `K` is zero or not finite.
pub(crate) fn descent_direction(k: &Matrix, r: &[f64], cap: f64) -> Option<(Vec<f64>, bool)> {
    let (w, v) = symmetric_eigen(k);
    let wmax = w.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    if !(wmax > 0.0 && wmax.is_finite()) {
        return None;
    }
    let n = r.len();
    let mut d = vec![0.0; n];
    for (j, &wj) in w.iter().enumerate() {
        let c: f64 = (0..n).map(|i| v[i][j] * r[i]).sum::<f64>() / wj.abs().max(1e-8 * wmax);
        for (di, row) in d.iter_mut().zip(&v) {
            *di -= c * row[j];
        }
    }
    let dmax = max_abs(&d);
    if dmax > cap {
        d.iter_mut().for_each(|x| *x *= cap / dmax);
    }
    let pure = w.iter().all(|&x| x > 1e-8 * wmax);
    Some((d, pure))
}

/// Backtracking along `d` from `x` (residual `r0`): accept the first `α` (halving from 1)
/// at which the potential energy falls by the Armijo amount, its change
/// `∫ R · d dα` taken by Simpson's rule (exact enough: `R` is smooth), or at which the
/// residual halves when the step is a pure Newton step. `None` below `α = 1e-10`.
/// Also says whether `p.ws` was left holding the accepted point's evaluation.
pub(crate) fn line_search(
    p: &mut Problem<'_>,
    x: &[f64],
    r0: &[f64],
    (d, pure): (&[f64], bool),
) -> Option<(Vec<f64>, bool)> {
    let dot = |a: &[f64]| a.iter().zip(d).map(|(a, b)| a * b).sum::<f64>();
    let slope = dot(r0);
    let r0n = max_abs(r0);
    let mut alpha = 1.0;
    while alpha >= 1e-10 {
        let at = |a: f64| -> Vec<f64> { x.iter().zip(d).map(|(x, d)| x + a * d).collect() };
        let xt = at(alpha);
        let rt = p.residual(&xt);
        let finite = rt.iter().all(|v| v.is_finite());
        if finite && pure && max_abs(&rt) <= 0.5 * r0n {
            return Some((xt, true));
        }
        let rm = p.residual(&at(0.5 * alpha));
        let dv = alpha / 6.0 * (slope + 4.0 * dot(&rm) + dot(&rt));
        if finite && slope < 0.0 && dv <= 1e-4 * alpha * slope {
            return Some((xt, false));
        }
        alpha *= 0.5;
    }
    None
}

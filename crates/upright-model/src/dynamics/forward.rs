//! Forward dynamics: accelerations from forces, by solving with the mass matrix.

use super::applied::ForceSet;
use super::inverse::inverse_dynamics;
use super::mass_matrix::mass_matrix;
use crate::model::Model;
use upright_scalar::Scalar;

/// Generalised accelerations produced by actuator `controls` and the forces in `set`, at
/// `q`, `u`: solves `M udot = -ID(q, u, 0)`. `None` if the mass matrix is singular.
pub fn forward_dynamics<S: Scalar>(
    model: &Model,
    q: &[S],
    u: &[S],
    controls: Option<&[S]>,
    set: ForceSet,
) -> Option<Vec<S>> {
    let zeros = vec![S::zero(); model.ndof()];
    let bias = inverse_dynamics(model, q, u, &zeros, controls, set).generalized_forces;
    let m = mass_matrix(model, q);
    let rhs: Vec<S> = bias.into_iter().map(|b| -b).collect();
    solve_linear(m, rhs)
}

/// Solve `A x = b` by Gaussian elimination with partial pivoting (on the real parts).
/// `None` if a pivot is zero or not finite.
pub fn solve_linear<S: Scalar>(mut a: Vec<Vec<S>>, mut b: Vec<S>) -> Option<Vec<S>> {
    let n = b.len();
    for k in 0..n {
        let p = (k..n).max_by(|&i, &j| a[i][k].value().abs().total_cmp(&a[j][k].value().abs()))?;
        let piv = a[p][k].value();
        if piv == 0.0 || !piv.is_finite() {
            return None;
        }
        a.swap(k, p);
        b.swap(k, p);
        let (top, bottom) = a.split_at_mut(k + 1);
        let pivot_row = &top[k];
        for (i, row) in bottom.iter_mut().enumerate() {
            let factor = row[k] / pivot_row[k];
            for (x, &p) in row[k..].iter_mut().zip(&pivot_row[k..]) {
                *x -= factor * p;
            }
            let bk = b[k];
            b[k + 1 + i] -= factor * bk;
        }
    }
    let mut x = vec![S::zero(); n];
    for i in (0..n).rev() {
        let mut s = b[i];
        for j in i + 1..n {
            s -= a[i][j] * x[j];
        }
        x[i] = s / a[i][i];
    }
    Some(x)
}

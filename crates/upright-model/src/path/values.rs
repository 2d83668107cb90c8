//! Every muscle's path length, lengthening speed and moment arms, by generalised
//! coordinates.
//!
//! All of it comes from [`path_length`] in dual numbers: moment arms are
//! `-dL/dq` and lengthening speeds `dL/dt = (dL/dq) u`, exact (no finite differences).
//! Coordinates that a coupler makes dependent follow their independent coordinate, so
//! derivatives are total derivatives along the coupling, as OpenSim's
//! `computeMomentArm` gives them.

use super::path_length;
use crate::dynamics::kinematics;
use crate::model::Model;
use num_dual::{Dual, Dual64};
use upright_scalar::Scalar;

/// Path length (m) of every muscle (order of [`Model::muscles`]) at the generalised
/// coordinates `q` ([`Model::ndof`] values).
///
/// # Panics
/// If `q` is shorter than [`Model::ndof`] (a caller contract, not user data).
pub fn muscle_lengths<S: Scalar>(model: &Model, q: &[S]) -> Vec<S> {
    let zeros = vec![S::zero(); q.len()];
    let kin = kinematics(model, q, &zeros, &zeros);
    model
        .muscles
        .iter()
        .map(|m| path_length(model, &m.path, &kin))
        .collect()
}

/// Lengthening speed (m/s) of every muscle's path at coordinates `q` and speeds `u`.
pub fn lengthening_speeds<S: Scalar>(model: &Model, q: &[S], u: &[S]) -> Vec<S> {
    let qd: Vec<Dual<S>> = q.iter().zip(u).map(|(&q, &u)| Dual::new(q, u)).collect();
    muscle_lengths(model, &qd)
        .into_iter()
        .map(|l| l.eps)
        .collect()
}

/// Moment arms (m, or dimensionless about a translational coordinate) of every muscle
/// about every generalised coordinate: `out[muscle][dof] = -dL/dq[dof]`.
///
/// Generic over the scalar (each direction is one pass in `Dual<S>`), so the moment arms
/// themselves can carry derivatives; [`PathValues`] is the faster `f64` evaluation.
pub fn moment_arms<S: Scalar>(model: &Model, q: &[S]) -> Vec<Vec<S>> {
    let n = q.len();
    let mut out = vec![vec![S::zero(); n]; model.muscles.len()];
    for j in 0..n {
        let qd: Vec<Dual<S>> = q
            .iter()
            .enumerate()
            .map(|(i, &v)| Dual::new(v, if i == j { S::one() } else { S::zero() }))
            .collect();
        for (row, l) in out.iter_mut().zip(muscle_lengths(model, &qd)) {
            row[j] = -l.eps;
        }
    }
    out
}

/// Every muscle's path length, lengthening speed and moment arms at one state, in `f64`.
#[derive(Clone, Debug, PartialEq)]
pub struct PathValues {
    /// Path lengths (m), order of [`Model::muscles`].
    pub lengths: Vec<f64>,
    /// Lengthening speeds (m/s).
    pub speeds: Vec<f64>,
    /// Moment arms, `[muscle][dof]` (m about rotational coordinates): `-dL/dq`.
    pub moment_arms: Vec<Vec<f64>>,
}

impl PathValues {
    /// Evaluate at generalised coordinates `q` and speeds `u` ([`Model::ndof`] each): one
    /// pass in `Dual64` per coordinate (on the squat model this beat wider vector duals).
    pub fn new(model: &Model, q: &[f64], u: &[f64]) -> Self {
        let n = q.len();
        let m = model.muscles.len();
        let mut out = PathValues {
            lengths: Vec::new(),
            speeds: vec![0.0; m],
            moment_arms: vec![vec![0.0; n]; m],
        };
        if n == 0 {
            out.lengths = muscle_lengths(model, q);
            return out;
        }
        for (j, &uj) in u.iter().enumerate().take(n) {
            let qd: Vec<Dual64> = q
                .iter()
                .enumerate()
                .map(|(i, &v)| Dual64::new(v, if i == j { 1.0 } else { 0.0 }))
                .collect();
            let ls = muscle_lengths(model, &qd);
            if j == 0 {
                out.lengths = ls.iter().map(|l| l.re).collect();
            }
            for (k, l) in ls.iter().enumerate() {
                out.moment_arms[k][j] = -l.eps;
                out.speeds[k] += l.eps * uj;
            }
        }
        out
    }
}

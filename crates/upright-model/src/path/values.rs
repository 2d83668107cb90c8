//! Every muscle's path length, lengthening speed and moment arms, by generalised
//! coordinates.
//!
//! All of it comes from [`path_length`] in dual numbers: moment arms are
//! `-dL/dq` and lengthening speeds `dL/dt = (dL/dq) u`, exact (no finite differences).
//! Coordinates that a coupler makes dependent follow their independent coordinate, so
//! derivatives are total derivatives along the coupling, as OpenSim's
//! `computeMomentArm` gives them.

use super::path_length;
use crate::dynamics::{kinematics, kinematics_full, FullState};
use crate::model::Model;
use num_dual::Dual;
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
/// themselves can carry derivatives; [`PathValues`] gives them with lengths and speeds
/// from the same passes.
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

/// Moment arms (m, or dimensionless about a translational coordinate) of every muscle
/// about one coordinate of the full set (`coordinate` indexes [`Model::coordinates`]),
/// with every other coordinate held, couplers broken: `-∂L/∂q_full[coordinate]` at the
/// values `q_full` of every coordinate. About a coupled coordinate this is the part of
/// the force a coupler constraint has to carry; about an independent one it differs
/// from [`moment_arms`], which follows the coupled coordinates.
///
/// # Panics
/// If `q_full` is shorter than [`Model::coordinates`] (a caller contract).
pub fn partial_moment_arms(model: &Model, q_full: &[f64], coordinate: usize) -> Vec<f64> {
    let q: Vec<Dual<f64>> = q_full
        .iter()
        .enumerate()
        .map(|(i, &v)| Dual::new(v, if i == coordinate { 1.0 } else { 0.0 }))
        .collect();
    let zeros = vec![Dual::new(0.0, 0.0); q.len()];
    let kin = kinematics_full(
        model,
        FullState {
            q,
            qd: zeros.clone(),
            qdd: zeros,
        },
    );
    model
        .muscles
        .iter()
        .map(|m| -path_length(model, &m.path, &kin).eps)
        .collect()
}

/// Every muscle's path length, lengthening speed and moment arms at one state, in any
/// scalar (`f64` for simulation; dual numbers when the optimal-control layer needs their
/// derivatives too).
#[derive(Clone, Debug, PartialEq)]
pub struct PathValues<S = f64> {
    /// Path lengths (m), order of [`Model::muscles`].
    pub lengths: Vec<S>,
    /// Lengthening speeds (m/s).
    pub speeds: Vec<S>,
    /// Moment arms, `[muscle][dof]` (m about rotational coordinates): `-dL/dq`.
    pub moment_arms: Vec<Vec<S>>,
}

impl<S: Scalar> PathValues<S> {
    /// Evaluate at generalised coordinates `q` and speeds `u` ([`Model::ndof`] each): one
    /// pass in `Dual<S>` per coordinate (on the squat model this beat one pass in wider
    /// vector duals), which gives the lengths, moment arms and speeds together.
    pub fn new(model: &Model, q: &[S], u: &[S]) -> Self {
        let n = q.len();
        let m = model.muscles.len();
        let mut out = PathValues {
            lengths: Vec::new(),
            speeds: vec![S::zero(); m],
            moment_arms: vec![vec![S::zero(); n]; m],
        };
        if n == 0 {
            out.lengths = muscle_lengths(model, q);
            return out;
        }
        for (j, &uj) in u.iter().enumerate().take(n) {
            let qd: Vec<Dual<S>> = q
                .iter()
                .enumerate()
                .map(|(i, &v)| Dual::new(v, if i == j { S::one() } else { S::zero() }))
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

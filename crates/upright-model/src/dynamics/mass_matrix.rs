//! The mass matrix, column by column from inverse dynamics with unit accelerations.

use super::applied::ForceSet;
use super::coupled::expand;
use super::coupled::{reduce, FullState};
use super::inverse::inverse_dynamics_full;
use super::kinematics::kinematics_full;
use crate::model::Model;
use upright_scalar::Scalar;

/// Mass matrix in generalised coordinates (row-major, `ndof × ndof`): `M(q)` such that the
/// inertial generalised forces are `M udot + bias`. Coupled coordinates are included
/// through the coupling (`J^T M_full J`).
pub fn mass_matrix<S: Scalar>(model: &Model, q: &[S]) -> Vec<Vec<S>> {
    let n = model.ndof();
    let zeros = vec![S::zero(); n];
    let mut m = vec![vec![S::zero(); n]; n];
    for j in 0..n {
        let mut e = zeros.clone();
        e[j] = S::one();
        let st = expand(model, q, &zeros, &e);
        let kin = kinematics_full(model, st);
        let (full, _) = inverse_dynamics_full(model, &kin, None, ForceSet::none());
        let col = reduce(model, &kin.state.q, &full);
        for (i, v) in col.into_iter().enumerate() {
            m[i][j] = v;
        }
    }
    m
}

/// Mass matrix over every coordinate, ignoring coupler constraints (what Simbody's
/// `calcM` gives), indexed like [`Model::coordinates`]. `q_full` holds every coordinate.
pub fn mass_matrix_full<S: Scalar>(model: &Model, q_full: &[S]) -> Vec<Vec<S>> {
    let n = model.coordinates.len();
    let zeros = vec![S::zero(); n];
    let mut m = vec![vec![S::zero(); n]; n];
    for j in 0..n {
        let mut e = zeros.clone();
        e[j] = S::one();
        let st = FullState {
            q: q_full.to_vec(),
            qd: zeros.clone(),
            qdd: e,
        };
        let kin = kinematics_full(model, st);
        let (col, _) = inverse_dynamics_full(model, &kin, None, ForceSet::none());
        for (i, v) in col.into_iter().enumerate() {
            m[i][j] = v;
        }
    }
    m
}

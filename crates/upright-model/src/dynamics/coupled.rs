//! From generalised coordinates to every coordinate (coupled ones included), and back
//! for generalised forces.

use crate::model::Model;
use upright_scalar::Scalar;

/// Values, speeds and accelerations of every coordinate of a model (indexed like
/// [`Model::coordinates`]).
#[derive(Clone, Debug)]
pub struct FullState<S> {
    /// Values (rad or m).
    pub q: Vec<S>,
    /// Speeds.
    pub qd: Vec<S>,
    /// Accelerations.
    pub qdd: Vec<S>,
}

/// Every coordinate's value, speed and acceleration from the generalised ones.
///
/// # Panics
/// If a slice is shorter than [`Model::ndof`] (an internal contract, not user data).
#[track_caller]
pub fn expand<S: Scalar>(model: &Model, q: &[S], u: &[S], udot: &[S]) -> FullState<S> {
    let mut s = FullState {
        q: Vec::new(),
        qd: Vec::new(),
        qdd: Vec::new(),
    };
    expand_into(model, q, u, udot, &mut s);
    s
}

/// [`expand`] into existing storage.
#[track_caller]
pub fn expand_into<S: Scalar>(model: &Model, q: &[S], u: &[S], udot: &[S], s: &mut FullState<S>) {
    let n = model.coordinates.len();
    for v in [&mut s.q, &mut s.qd, &mut s.qdd] {
        v.clear();
        v.resize(n, S::zero());
    }
    for (i, &c) in model.dofs.iter().enumerate() {
        s.q[c] = q[i];
        s.qd[c] = u[i];
        s.qdd[c] = udot[i];
    }
    for cp in &model.couplers {
        let (x, xd, xdd) = (
            s.q[cp.independent],
            s.qd[cp.independent],
            s.qdd[cp.independent],
        );
        let e = cp.function.eval(x);
        s.q[cp.dependent] = e.f * cp.scale;
        s.qd[cp.dependent] = e.d1 * xd * cp.scale;
        s.qdd[cp.dependent] = (e.d2 * xd * xd + e.d1 * xdd) * cp.scale;
    }
}

/// Generalised forces from forces on every coordinate: a dependent coordinate's force
/// reaches its independent one times `d q_dep / d q_ind`.
#[track_caller]
pub fn reduce<S: Scalar>(model: &Model, q_full: &[S], tau_full: &[S]) -> Vec<S> {
    let mut out = Vec::new();
    reduce_into(model, q_full, tau_full, &mut out);
    out
}

/// [`reduce`] into existing storage.
#[track_caller]
pub fn reduce_into<S: Scalar>(model: &Model, q_full: &[S], tau_full: &[S], out: &mut Vec<S>) {
    out.clear();
    out.extend(model.dofs.iter().map(|&c| tau_full[c]));
    for cp in &model.couplers {
        if let Some(i) = model.dof_of[cp.independent] {
            let slope = cp.function.eval(q_full[cp.independent]).d1 * cp.scale;
            out[i] += slope * tau_full[cp.dependent];
        }
    }
}

//! Generalised forces applied directly to coordinates: actuators, springs, limits,
//! formulas.

use super::coupled::FullState;
use crate::model::Model;
use upright_scalar::Scalar;

/// Which forces an evaluation includes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ForceSet {
    /// Gravity.
    pub gravity: bool,
    /// Contact pairs.
    pub contact: bool,
    /// Passive coordinate forces (springs, limit forces, expression-based forces).
    pub passive: bool,
}

impl Default for ForceSet {
    /// Everything the model has (muscles apply no force yet).
    fn default() -> Self {
        Self {
            gravity: true,
            contact: true,
            passive: true,
        }
    }
}

impl ForceSet {
    /// Nothing but inertia.
    pub fn none() -> Self {
        Self {
            gravity: false,
            contact: false,
            passive: false,
        }
    }
}

/// Generalised force on every coordinate from passive forces (if `set.passive`) and
/// from actuators driven by `controls` (one per [`Model::actuators`] entry; `None`: all
/// zero).
pub fn coordinate_forces<S: Scalar>(
    model: &Model,
    state: &FullState<S>,
    controls: Option<&[S]>,
    set: ForceSet,
) -> Vec<S> {
    let mut tau = vec![S::zero(); model.coordinates.len()];
    subtract_coordinate_forces(model, state, controls, set, &mut tau);
    tau.iter_mut().for_each(|t| *t = -*t);
    tau
}

/// Subtract the forces of [`coordinate_forces`] from `tau` (indexed by coordinate).
pub(crate) fn subtract_coordinate_forces<S: Scalar>(
    model: &Model,
    state: &FullState<S>,
    controls: Option<&[S]>,
    set: ForceSet,
    tau: &mut [S],
) {
    if set.passive {
        for s in &model.springs {
            tau[s.coordinate] -= s.force(state.q[s.coordinate], state.qd[s.coordinate]);
        }
        for l in &model.limit_forces {
            tau[l.coordinate] -= l.force(state.q[l.coordinate], state.qd[l.coordinate]);
        }
        for e in &model.expression_forces {
            tau[e.coordinate] -= e.force(state.q[e.coordinate], state.qd[e.coordinate]);
        }
    }
    if let Some(u) = controls {
        for (a, &c) in model.actuators.iter().zip(u) {
            tau[a.coordinate] -= a.force(c);
        }
    }
}

//! The Lagrange multipliers of coupler constraints, as OpenSim Moco reports them.
//!
//! upright removes each coupled coordinate from the generalised coordinates, so the
//! coupling holds exactly and needs no force of its own. Moco keeps every coordinate and
//! enforces each `CoordinateCouplerConstraint` with a multiplier `λ`, in Simbody's
//! convention `M u̇ + Gᵀλ = f` with the constraint's error `φ = s·f(q_ind) − q_dep` and
//! `G = ∂φ/∂q`. `G` is `−1` on the dependent coordinate, so `λ` equals the generalised
//! force the dependent coordinate still needs once every applied force (muscles
//! included) is counted: its inverse-dynamics residual. The independent coordinate's
//! row then holds too, since the reduced equations carry that residual to it times
//! `s·f'(q_ind)` (checked against OpenSim 4.6: see `tools/opensim-reference/README.md`).

use crate::model::Model;

/// Each coupler's multiplier (N·m, or N for a translational dependent coordinate), order
/// of [`Model::couplers`], from `residual`: per coordinate of the full set (indexed like
/// [`Model::coordinates`]), the generalised force inverse dynamics needs there minus the
/// applied forces' (muscles', actuators') generalised force about it, with every other
/// coordinate held (the coupling broken).
///
/// # Panics
/// If `residual` is shorter than [`Model::coordinates`] (a caller contract).
#[track_caller]
pub fn coupler_multipliers(model: &Model, residual: &[f64]) -> Vec<f64> {
    model
        .couplers
        .iter()
        .map(|c| residual[c.dependent])
        .collect()
}

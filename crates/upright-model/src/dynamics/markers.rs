//! Where a model's markers are and how they move with the coordinates.

use super::jacobian::{point_jacobian_full, reduce_vectors};
use super::kinematics::Kinematics;
use crate::math::Vec3;
use crate::model::Model;
use upright_scalar::Scalar;

/// Ground positions of every marker of `model`, in [`Model::markers`] order.
pub fn marker_positions<S: Scalar>(model: &Model, kin: &Kinematics<S>) -> Vec<Vec3<S>> {
    model
        .markers
        .iter()
        .map(|m| kin.bodies[m.body].point_position(m.location))
        .collect()
}

/// Derivatives of every marker's ground position with respect to the model's generalised
/// coordinates ([`Model::dofs`] order): `out[marker][dof]`, from the joints' partial
/// velocities in `kin` (so exact, one kinematics pass). A coupled coordinate's share
/// reaches its independent one through the coupler's slope.
pub fn marker_jacobian(model: &Model, kin: &Kinematics<f64>) -> Vec<Vec<Vec3<f64>>> {
    let (mut linear, mut angular) = (Vec::new(), Vec::new());
    model
        .markers
        .iter()
        .map(|m| {
            let p = kin.bodies[m.body].point_position(m.location);
            point_jacobian_full(model, kin, m.body, p, &mut linear, &mut angular);
            reduce_vectors(model, &kin.state.q, &linear)
        })
        .collect()
}

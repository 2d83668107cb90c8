//! Markers: points fixed on bodies that a motion-capture system tracks.

use crate::dynamics::{point_jacobian_full, reduce_vectors, Kinematics};
use crate::math::Vec3;
use crate::model::Model;
use upright_scalar::Scalar;

/// A marker as a model's `MarkerSet` places it.
#[derive(Clone, Debug, PartialEq)]
pub struct Marker {
    /// Name, as the marker file's columns spell it.
    pub name: String,
    /// Body it is fixed on (index into [`Model::bodies`]).
    pub body: usize,
    /// Position in the body's frame (m); a marker on an offset frame is moved into its
    /// body's frame when read.
    pub location: Vec3<f64>,
    /// OpenSim's `fixed` flag: whether the scale tool's marker placement may move it. It
    /// does not change where the marker is.
    pub fixed: bool,
}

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

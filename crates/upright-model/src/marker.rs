//! Markers: points fixed on bodies that a motion-capture system tracks.

use crate::dynamics::Kinematics;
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
    let nc = model.coordinates.len();
    let mut full = vec![Vec3::zero(); nc];
    let mut out = Vec::with_capacity(model.markers.len());
    for m in &model.markers {
        full.iter_mut().for_each(|v| *v = Vec3::zero());
        let p = kin.bodies[m.body].point_position(m.location);
        let mut b = m.body;
        while let Some(j) = model.bodies[b].joint {
            let joint = &model.joints[j];
            let o = kin.joint_origin[j];
            for &c in &joint.coordinates {
                let (w, v) = kin.partials[c];
                full[c] = v + w.cross(p - o);
            }
            b = joint.parent;
        }
        let mut row: Vec<Vec3<f64>> = model.dofs.iter().map(|&c| full[c]).collect();
        for cp in &model.couplers {
            if let Some(i) = model.dof_of[cp.independent] {
                let slope = cp.function.eval(kin.state.q[cp.independent]).d1 * cp.scale;
                row[i] += full[cp.dependent].scale_f(slope);
            }
        }
        out.push(row);
    }
    out
}

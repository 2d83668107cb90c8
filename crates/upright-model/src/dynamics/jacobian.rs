//! Jacobians of points and bodies: how a point fixed on a body moves, and how the body
//! turns, per unit change of each coordinate, from the joints' partial velocities that
//! [`kinematics`](super::kinematics) leaves in [`Kinematics`]. Exact, one pass.

use super::kinematics::Kinematics;
use crate::math::Vec3;
use crate::model::Model;

/// Per coordinate of the model ([`Model::coordinates`], coupled ones included): the
/// ground velocity of the point of `body` now at ground position `p`, and the body's
/// angular velocity, per unit speed of that coordinate (zero for coordinates that do not
/// move the body). Written into `linear` and `angular` (resized).
pub fn point_jacobian_full(
    model: &Model,
    kin: &Kinematics<f64>,
    body: usize,
    p: Vec3<f64>,
    linear: &mut Vec<Vec3<f64>>,
    angular: &mut Vec<Vec3<f64>>,
) {
    let nc = model.coordinates.len();
    linear.clear();
    linear.resize(nc, Vec3::zero());
    angular.clear();
    angular.resize(nc, Vec3::zero());
    let mut b = body;
    while let Some(j) = model.bodies[b].joint {
        let joint = &model.joints[j];
        let o = kin.joint_origin[j];
        for &c in &joint.coordinates {
            let (w, v) = kin.partials[c];
            linear[c] = v + w.cross(p - o);
            angular[c] = w;
        }
        b = joint.parent;
    }
}

/// `full` (one vector per coordinate) reduced to the generalised coordinates
/// ([`Model::dofs`] order): a coupled coordinate's entry reaches its independent one
/// times the coupler's slope.
pub fn reduce_vectors(model: &Model, q_full: &[f64], full: &[Vec3<f64>]) -> Vec<Vec3<f64>> {
    let mut out: Vec<Vec3<f64>> = model.dofs.iter().map(|&c| full[c]).collect();
    for cp in &model.couplers {
        if let Some(i) = model.dof_of[cp.independent] {
            let slope = cp.function.eval(q_full[cp.independent]).d1 * cp.scale;
            out[i] += full[cp.dependent].scale_f(slope);
        }
    }
    out
}

//! Contact forces of every sphere / half-space pair, and their sums per body.

use super::kinematics::Kinematics;
use crate::force::SphereContactForce;
use crate::math::Vec3;
use crate::model::Model;
use upright_scalar::Scalar;

/// Contact forces at one state.
#[derive(Clone, Debug)]
pub struct ContactForces<S> {
    /// Per pair (index as [`Model::contacts`]): force on the sphere, in ground.
    pub pairs: Vec<SphereContactForce<S>>,
    /// Per body: sum of contact forces on it (N, ground); ground's entry is left zero.
    pub body_force: Vec<Vec3<S>>,
    /// Per body: sum of contact moments on it about the ground origin (N·m).
    pub body_moment: Vec<Vec3<S>>,
}

/// Evaluate every contact pair.
pub fn contact_forces<S: Scalar>(model: &Model, kin: &Kinematics<S>) -> ContactForces<S> {
    let mut out = ContactForces::empty();
    contact_forces_into(model, kin, &mut out);
    out
}

impl<S: Scalar> ContactForces<S> {
    /// No pairs, no bodies.
    pub fn empty() -> Self {
        Self {
            pairs: Vec::new(),
            body_force: Vec::new(),
            body_moment: Vec::new(),
        }
    }

    /// No pairs; zero sums on `nb` bodies.
    pub(crate) fn reset(&mut self, nb: usize) {
        self.pairs.clear();
        for v in [&mut self.body_force, &mut self.body_moment] {
            v.clear();
            v.resize(nb, Vec3::zero());
        }
    }
}

/// [`contact_forces`] into existing storage.
pub fn contact_forces_into<S: Scalar>(
    model: &Model,
    kin: &Kinematics<S>,
    out: &mut ContactForces<S>,
) {
    out.reset(model.bodies.len());
    for c in &model.contacts {
        let sphere = &model.spheres[c.sphere];
        let hs = &model.half_spaces[c.half_space];
        let ks = &kin.bodies[sphere.body];
        let kh = &kin.bodies[hs.body];
        let center = ks.point_position(sphere.center);
        let r_gh = kh.pose.r.mul_f(&hs.pose.r);
        let normal = r_gh.col(0);
        let plane_point = kh.point_position(hs.pose.p);
        let f = c.law.force(
            sphere.radius,
            center,
            normal,
            plane_point,
            |pt| {
                // Ground does not move: skip its (zero) velocity.
                if hs.body == 0 {
                    ks.velocity_at(pt)
                } else {
                    ks.velocity_at(pt) - kh.velocity_at(pt)
                }
            },
            model.friction,
        );
        let total = f.total();
        let moment = f.point.cross(total);
        out.body_force[sphere.body] += total;
        out.body_moment[sphere.body] += moment;
        if hs.body != 0 {
            out.body_force[hs.body] -= total;
            out.body_moment[hs.body] -= moment;
        }
        out.pairs.push(f);
    }
}

//! Whole-body centre of mass.

use super::kinematics::Kinematics;
use crate::math::Vec3;
use crate::model::Model;
use upright_scalar::Scalar;

/// Total mass, centre of mass and its velocity, in ground.
#[derive(Clone, Copy, Debug)]
pub struct CenterOfMass<S> {
    /// Total mass (kg).
    pub mass: f64,
    /// Position (m).
    pub position: Vec3<S>,
    /// Velocity (m/s).
    pub velocity: Vec3<S>,
}

/// Centre of mass of the whole model.
pub fn center_of_mass<S: Scalar>(model: &Model, kin: &Kinematics<S>) -> CenterOfMass<S> {
    let mut mass = 0.0;
    let (mut p, mut v) = (Vec3::zero(), Vec3::zero());
    for (b, k) in model.bodies.iter().zip(&kin.bodies) {
        if b.mass == 0.0 {
            continue;
        }
        let c = k.point_position(b.com);
        p += c.scale_f(b.mass);
        v += k.velocity_at(c).scale_f(b.mass);
        mass += b.mass;
    }
    let inv = if mass > 0.0 { 1.0 / mass } else { 0.0 };
    CenterOfMass {
        mass,
        position: p.scale_f(inv),
        velocity: v.scale_f(inv),
    }
}

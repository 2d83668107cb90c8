//! The residual external wrench on the whole body: gravity plus every contact force, as
//! a force and a moment about the whole-body centre of mass. Zero at a true equilibrium
//! of a model whose root is free; with a planar root the out-of-plane parts (force along
//! z, moments about x and y) are carried by the joint and are not residuals.

use upright_model::dynamics::{center_of_mass, InverseDynamics};
use upright_model::math::Vec3;
use upright_model::Model;

/// Net external force and moment on the whole body.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct NetWrench {
    /// Gravity plus contact forces (N, ground).
    pub force: [f64; 3],
    /// Moment of the contact forces about the centre of mass (gravity has none there;
    /// N·m, ground).
    pub moment: [f64; 3],
    /// Body weight `m |g|` (N).
    pub body_weight: f64,
    /// Whole-body centre of mass (m, ground).
    pub center_of_mass: [f64; 3],
}

/// The wrench at the state last evaluated into `ws` (kinematics and contact forces).
pub fn net_wrench(model: &Model, ws: &InverseDynamics<f64>) -> NetWrench {
    let com = center_of_mass(model, &ws.kinematics);
    let c = com.position;
    let mut force = model.gravity.scale_f(com.mass);
    let mut moment = Vec3::zero();
    for p in &ws.contact.pairs {
        let f = p.total();
        force += f;
        moment += (p.point - c).cross(f);
    }
    NetWrench {
        force: force.to_array(),
        moment: moment.to_array(),
        body_weight: com.mass * model.gravity.norm(),
        center_of_mass: c.to_array(),
    }
}

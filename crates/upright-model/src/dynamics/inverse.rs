//! Inverse dynamics by recursive Newton-Euler.
//!
//! Forward pass: [`kinematics`](super::kinematics) gives every body's acceleration.
//! Backward pass: each body's inertial wrench minus gravity and contact forces, summed
//! over its subtree about the ground origin, is projected on the partial velocities of
//! the joint above it. Generalised forces applied to coordinates (springs, limits,
//! expression-based forces, actuators) are then subtracted, so the result is what an actuator on each coordinate
//! must add to produce the accelerations (OpenSim's `InverseDynamicsSolver`).

use super::applied::{subtract_coordinate_forces, ForceSet};
use super::contact::{contact_forces_into, ContactForces};
use super::coupled::{expand_into, reduce_into, FullState};
use super::kinematics::{kinematics_into, Kinematics};
use crate::math::Vec3;
use crate::model::Model;
use upright_scalar::Scalar;

/// Result of inverse dynamics.
#[derive(Clone, Debug)]
pub struct InverseDynamics<S> {
    /// Generalised forces (N or N·m), one per generalised coordinate.
    pub generalized_forces: Vec<S>,
    /// Generalised force on every coordinate, coupled ones included, before carrying
    /// dependent coordinates' forces to their independent ones.
    pub full: Vec<S>,
    /// Contact forces (no pairs if contact was excluded).
    pub contact: ContactForces<S>,
    /// The kinematics computed on the way.
    pub kinematics: Kinematics<S>,
}

impl<S: Scalar> InverseDynamics<S> {
    /// Storage for repeated evaluations with [`inverse_dynamics_into`]; grows to the model on
    /// first use and is then reused without allocating.
    pub fn workspace() -> Self {
        Self {
            generalized_forces: Vec::new(),
            full: Vec::new(),
            contact: ContactForces::empty(),
            kinematics: Kinematics {
                bodies: Vec::new(),
                state: FullState {
                    q: Vec::new(),
                    qd: Vec::new(),
                    qdd: Vec::new(),
                },
                joint_origin: Vec::new(),
                partials: Vec::new(),
            },
        }
    }
}

/// Inverse dynamics at generalised coordinates `q`, speeds `u` and accelerations `udot`,
/// with actuator `controls` (one per actuator; `None` for zero) and the forces in `set`.
pub fn inverse_dynamics<S: Scalar>(
    model: &Model,
    q: &[S],
    u: &[S],
    udot: &[S],
    controls: Option<&[S]>,
    set: ForceSet,
) -> InverseDynamics<S> {
    let mut ws = InverseDynamics::workspace();
    inverse_dynamics_into(model, q, u, udot, controls, set, &mut ws);
    ws
}

/// [`inverse_dynamics`] into a reused result (see [`InverseDynamics::workspace`]);
/// returns the generalised forces.
pub fn inverse_dynamics_into<'w, S: Scalar>(
    model: &Model,
    q: &[S],
    u: &[S],
    udot: &[S],
    controls: Option<&[S]>,
    set: ForceSet,
    ws: &'w mut InverseDynamics<S>,
) -> &'w [S] {
    expand_into(model, q, u, udot, &mut ws.kinematics.state);
    kinematics_into(model, &mut ws.kinematics);
    rnea(
        model,
        &ws.kinematics,
        controls,
        set,
        &mut ws.contact,
        &mut ws.full,
    );
    reduce_into(
        model,
        &ws.kinematics.state.q,
        &ws.full,
        &mut ws.generalized_forces,
    );
    &ws.generalized_forces
}

/// Generalised force on every coordinate (ignoring coupler constraints), from given
/// kinematics; also returns the contact forces.
pub fn inverse_dynamics_full<S: Scalar>(
    model: &Model,
    kin: &Kinematics<S>,
    controls: Option<&[S]>,
    set: ForceSet,
) -> (Vec<S>, ContactForces<S>) {
    let mut contact = ContactForces::empty();
    let mut tau = Vec::new();
    rnea(model, kin, controls, set, &mut contact, &mut tau);
    (tau, contact)
}

/// The backward pass, into `contact` and `tau` (every coordinate).
fn rnea<S: Scalar>(
    model: &Model,
    kin: &Kinematics<S>,
    controls: Option<&[S]>,
    set: ForceSet,
    contact: &mut ContactForces<S>,
    tau: &mut Vec<S>,
) {
    let nb = model.bodies.len();
    if set.contact {
        contact_forces_into(model, kin, contact);
    } else {
        contact.reset(nb);
    }
    let g = if set.gravity {
        Vec3::cst(model.gravity)
    } else {
        Vec3::zero()
    };
    tau.clear();
    tau.resize(model.coordinates.len(), S::zero());
    // Wrench needed on each body and its subtree, accumulated from the leaves: force,
    // and moment about the ground origin (children come after their parents).
    let mut f = contact.body_force.iter().map(|&x| -x).collect::<Vec<_>>();
    let mut n = contact.body_moment.iter().map(|&x| -x).collect::<Vec<_>>();
    for b in 1..nb {
        let body = &model.bodies[b];
        let k = &kin.bodies[b];
        let r = &k.pose.r;
        let r_c = r.mul_vec_f(body.com);
        let p_c = k.pose.p + r_c;
        let a_c = k.a + k.dw.cross(r_c) + k.w.cross(k.w.cross(r_c));
        let force = (a_c - g).scale_f(body.mass);
        // Euler's equation in body axes, then rotated to ground.
        let w_b = r.tr_mul_vec(k.w);
        let dw_b = r.tr_mul_vec(k.dw);
        let n_b = body.inertia.apply(dw_b) + w_b.cross(body.inertia.apply(w_b));
        f[b] += force;
        n[b] += p_c.cross(force) + r.mul_vec(n_b);
    }
    for b in (1..nb).rev() {
        let Some(j) = model.bodies[b].joint else {
            continue;
        };
        let joint = &model.joints[j];
        let p_m = kin.joint_origin[j];
        let n_m = n[b] - p_m.cross(f[b]);
        for &c in &joint.coordinates {
            let (wk, vk) = kin.partials[c];
            tau[c] = wk.dot(n_m) + vk.dot(f[b]);
        }
        let (fb, nbm) = (f[b], n[b]);
        f[joint.parent] += fb;
        n[joint.parent] += nbm;
    }
    subtract_coordinate_forces(model, &kin.state, controls, set, tau);
}

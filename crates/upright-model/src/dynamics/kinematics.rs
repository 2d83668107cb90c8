//! Forward kinematics: pose, velocity and acceleration of every body.

use super::coupled::{expand, FullState};
use crate::joint::{JointState, Local, Partial};
use crate::math::{Transform, Vec3};
use crate::model::Model;
use upright_scalar::Scalar;

/// Motion of one body, in ground.
#[derive(Clone, Copy, Debug)]
pub struct BodyKinematics<S> {
    /// Pose `X_GB`.
    pub pose: Transform<S>,
    /// Angular velocity (rad/s).
    pub w: Vec3<S>,
    /// Velocity of the body origin (m/s).
    pub v: Vec3<S>,
    /// Angular acceleration (rad/s²).
    pub dw: Vec3<S>,
    /// Acceleration of the body origin (m/s²).
    pub a: Vec3<S>,
}

impl<S: Scalar> BodyKinematics<S> {
    fn ground() -> Self {
        Self {
            pose: Transform::identity(),
            w: Vec3::zero(),
            v: Vec3::zero(),
            dw: Vec3::zero(),
            a: Vec3::zero(),
        }
    }

    /// Ground position of a point fixed on the body (given in body coordinates, m).
    pub fn point_position(&self, local: Vec3<f64>) -> Vec3<S> {
        self.pose.apply_f(local)
    }

    /// Ground pose of a frame fixed on the body (`x_bf`: its pose in the body).
    pub fn frame_pose(&self, x_bf: &Transform<f64>) -> Transform<S> {
        self.pose.compose_f(x_bf)
    }

    /// Ground velocity of the body's material point now at ground position `p`.
    pub fn velocity_at(&self, p: Vec3<S>) -> Vec3<S> {
        self.v + self.w.cross(p - self.pose.p)
    }

    /// Ground acceleration of the body's material point now at ground position `p`.
    pub fn acceleration_at(&self, p: Vec3<S>) -> Vec3<S> {
        let r = p - self.pose.p;
        self.a + self.dw.cross(r) + self.w.cross(self.w.cross(r))
    }
}

/// Kinematics of every body, and what inverse dynamics needs of every joint.
#[derive(Clone, Debug)]
pub struct Kinematics<S> {
    /// Per body (index as [`Model::bodies`]; 0 is ground).
    pub bodies: Vec<BodyKinematics<S>>,
    /// Every coordinate's value, speed and acceleration.
    pub state: FullState<S>,
    /// Per joint: origin of its M frame in ground.
    pub(crate) joint_origin: Vec<Vec3<S>>,
    /// Per coordinate: partial angular and linear (at its joint's M origin) velocities,
    /// in ground.
    pub(crate) partials: Vec<Partial<S>>,
}

/// Kinematics from generalised coordinates, speeds and accelerations (`udot` may be
/// zeros when accelerations are not wanted).
pub fn kinematics<S: Scalar>(model: &Model, q: &[S], u: &[S], udot: &[S]) -> Kinematics<S> {
    kinematics_full(model, expand(model, q, u, udot))
}

/// `Some(v)` unless `v` is exactly zero.
fn nonzero(v: Vec3<f64>) -> Option<Vec3<f64>> {
    (v != Vec3::new(0.0, 0.0, 0.0)).then_some(v)
}

/// Position, velocity and acceleration of the point at offset `r` (ground axes) from a
/// point with `(p, v, a)` on a body turning at `w`, `dw`; `None` is a zero offset.
#[inline]
fn shift<S: Scalar>(
    (p, v, a): (Vec3<S>, Vec3<S>, Vec3<S>),
    w: Vec3<S>,
    dw: Vec3<S>,
    r: Option<Vec3<S>>,
) -> (Vec3<S>, Vec3<S>, Vec3<S>) {
    match r {
        None => (p, v, a),
        Some(r) => (p + r, v + w.cross(r), a + dw.cross(r) + w.cross(w.cross(r))),
    }
}

/// Kinematics from every coordinate's value, speed and acceleration.
pub fn kinematics_full<S: Scalar>(model: &Model, state: FullState<S>) -> Kinematics<S> {
    let mut kin = Kinematics {
        bodies: Vec::new(),
        state,
        joint_origin: Vec::new(),
        partials: Vec::new(),
    };
    kinematics_into(model, &mut kin);
    kin
}

/// Recompute `kin` from its own [`Kinematics::state`], reusing its storage.
pub fn kinematics_into<S: Scalar>(model: &Model, kin: &mut Kinematics<S>) {
    let Kinematics {
        bodies,
        state,
        joint_origin,
        partials,
    } = kin;
    // Reserved up front: with dual numbers an element is kilobytes, and growing a
    // fresh workspace would copy them over again.
    bodies.clear();
    bodies.reserve(model.joints.len() + 1);
    bodies.push(BodyKinematics::ground());
    joint_origin.clear();
    joint_origin.reserve(model.joints.len());
    partials.clear();
    partials.resize(model.coordinates.len(), (Vec3::zero(), Vec3::zero()));
    for joint in &model.joints {
        // Borrowed, not copied (a copy is 24 scalars).
        let p = &bodies[joint.parent];
        let start = joint.coordinates.first().copied().unwrap_or(0);
        let end = start + joint.coordinates.len();
        let jm = joint.motion(
            JointState {
                q: &state.q[start..end],
                qd: &state.qd[start..end],
                qdd: &state.qdd[start..end],
            },
            &mut partials[start..end],
        );
        // Joint frame F, fixed on the parent.
        let r_gf = p.pose.r.mul_f(&joint.x_pf.r);
        let r_pf = nonzero(joint.x_pf.p).map(|o| p.pose.r.mul_vec_f(o));
        let (p_f, v_f, a_f) = shift((p.pose.p, p.v, p.a), p.w, p.dw, r_pf);
        // Frame M, moved by the joint: first carried by F as if fixed on it...
        let r_fm = match jm.p {
            Local::Zero => None,
            lp => Some(lp.rotate(&r_gf)),
        };
        let (p_m, mut v_m, mut a_m) = shift((p_f, v_f, a_f), p.w, p.dw, r_fm);
        // ...then moving relative to F.
        let w_rel = jm.w.rotate(&r_gf);
        let w_m = p.w + w_rel;
        let dw_m = p.dw + jm.dw.rotate(&r_gf) + p.w.cross(w_rel);
        if !matches!(jm.v, Local::Zero) {
            let v_rel = jm.v.rotate(&r_gf);
            v_m += v_rel;
            a_m += p.w.cross(v_rel).scale_f(2.0);
        }
        if !matches!(jm.dv, Local::Zero) {
            a_m += jm.dv.rotate(&r_gf);
        }
        let r_gm = jm.r.premul(&r_gf);
        // Child body, fixed on M.
        let x_mb = joint.x_bm.inverse();
        let r_gb = r_gm.mul_f(&x_mb.r);
        let r_mb = nonzero(x_mb.p).map(|o| r_gm.mul_vec_f(o));
        let (p_b, v_b, a_b) = shift((p_m, v_m, a_m), w_m, dw_m, r_mb);
        bodies.push(BodyKinematics {
            pose: Transform { r: r_gb, p: p_b },
            w: w_m,
            v: v_b,
            dw: dw_m,
            a: a_b,
        });
        for p in &mut partials[start..end] {
            *p = (r_gf.mul_vec(p.0), r_gf.mul_vec(p.1));
        }
        joint_origin.push(p_m);
    }
}

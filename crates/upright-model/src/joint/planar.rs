//! `PlanarJoint`: rotation about z and translation in the x-y plane of F.

use super::{JointMotion, JointState, Local, LocalRotation, Partial};
use crate::math::Vec3;
use upright_scalar::Scalar;

/// Coordinates `(angle, x, y)`; the translation is expressed in F.
pub(super) fn motion<S: Scalar>(
    s: JointState<'_, S>,
    partials: &mut [Partial<S>],
) -> JointMotion<S> {
    let z = S::zero();
    let mut m = JointMotion::rest();
    m.r = LocalRotation::about_z(s.q[0]);
    m.p = Local::Xy(s.q[1], s.q[2]);
    m.w = Local::Z(s.qd[0]);
    m.v = Local::Xy(s.qd[1], s.qd[2]);
    m.dw = Local::Z(s.qdd[0]);
    m.dv = Local::Xy(s.qdd[1], s.qdd[2]);
    let one = S::one();
    partials[0] = (Vec3::new(z, z, one), Vec3::zero());
    partials[1] = (Vec3::zero(), Vec3::new(one, z, z));
    partials[2] = (Vec3::zero(), Vec3::new(z, one, z));
    m
}

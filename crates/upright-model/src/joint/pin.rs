//! `PinJoint`: rotation about the common z axis.

use super::{JointMotion, JointState, Local, LocalRotation, Partial};
use crate::math::Vec3;
use upright_scalar::Scalar;

/// Rotation `q[0]` about z.
pub(super) fn motion<S: Scalar>(
    s: JointState<'_, S>,
    partials: &mut [Partial<S>],
) -> JointMotion<S> {
    let o = S::zero();
    let mut m = JointMotion::rest();
    m.r = LocalRotation::about_z(s.q[0]);
    m.w = Local::Z(s.qd[0]);
    m.dw = Local::Z(s.qdd[0]);
    partials[0] = (Vec3::new(o, o, S::one()), Vec3::zero());
    m
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pin_rotates_about_z() {
        let q = [0.5];
        let qd = [2.0];
        let qdd = [3.0];
        let mut p = [(Vec3::<f64>::zero(), Vec3::zero())];
        let m = motion(
            JointState {
                q: &q,
                qd: &qd,
                qdd: &qdd,
            },
            &mut p,
        );
        assert_eq!(p[0].0.z, 1.0);
        let y = m.x_fm().r.mul_vec(Vec3::new(0.0, 1.0, 0.0));
        assert!((y.x + 0.5_f64.sin()).abs() < 1e-15);
        assert_eq!(m.w.to_vec().z, 2.0);
        assert_eq!(m.dw.to_vec().z, 3.0);
    }
}

//! `WeldJoint`: M fixed to F.

use super::JointMotion;
use upright_scalar::Scalar;

/// No motion.
pub(super) fn motion<S: Scalar>() -> JointMotion<S> {
    JointMotion::rest()
}

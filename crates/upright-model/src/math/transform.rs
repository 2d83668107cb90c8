//! Rigid transforms.

use super::{Mat3, Vec3};
use upright_scalar::Scalar;

/// A rigid transform `X_AB`: the pose of frame B in frame A (rotation `R_AB`, and `p`, the
/// position of B's origin in A, expressed in A).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transform<S> {
    /// Rotation `R_AB`.
    pub r: Mat3<S>,
    /// Origin of B in A (m).
    pub p: Vec3<S>,
}

impl<S: Scalar> Transform<S> {
    /// The identity transform.
    pub fn identity() -> Self {
        Self {
            r: Mat3::identity(),
            p: Vec3::zero(),
        }
    }

    /// A constant transform.
    pub fn cst(x: &Transform<f64>) -> Self {
        Self {
            r: Mat3::cst(x.r),
            p: Vec3::cst(x.p),
        }
    }

    /// Composition `X_AC = X_AB * X_BC`.
    pub fn compose(&self, o: &Self) -> Self {
        Self {
            r: self.r.mul(&o.r),
            p: self.p + self.r.mul_vec(o.p),
        }
    }

    /// Composition with a constant transform.
    pub fn compose_f(&self, o: &Transform<f64>) -> Self {
        Self {
            r: self.r.mul_f(&o.r),
            p: self.p + self.r.mul_vec_f(o.p),
        }
    }

    /// A point given in B, expressed in A.
    #[inline]
    pub fn apply(&self, pt: Vec3<S>) -> Vec3<S> {
        self.p + self.r.mul_vec(pt)
    }

    /// A constant point given in B, expressed in A.
    #[inline]
    pub fn apply_f(&self, pt: Vec3<f64>) -> Vec3<S> {
        self.p + self.r.mul_vec_f(pt)
    }

    /// The inverse `X_BA`.
    pub fn inverse(&self) -> Self {
        let rt = self.r.transpose();
        Self {
            p: -rt.mul_vec(self.p),
            r: rt,
        }
    }
}

impl Transform<f64> {
    /// From an OpenSim `translation` and body-fixed XYZ `orientation` (rad).
    pub fn from_translation_orientation(t: Vec3<f64>, o: [f64; 3]) -> Self {
        Self {
            r: Mat3::from_body_xyz(o),
            p: t,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inverse_undoes_transform() {
        let x =
            Transform::from_translation_orientation(Vec3::new(0.1, -0.2, 0.3), [0.4, 0.5, -0.6]);
        let p = Vec3::new(1.0, 2.0, 3.0);
        let q = x.inverse().apply(x.apply(p));
        assert!((q - p).norm() < 1e-14);
        assert!((x.apply(p) - p).norm() > 0.1);
    }
}

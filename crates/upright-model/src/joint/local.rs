//! Joint-frame vectors and rotations that remember their sparsity, so that expressing
//! them in ground costs only the products that can be non-zero (most joints move about or
//! along axes of F; in dual numbers every skipped product counts).

use crate::math::{Mat3, Vec3};
use upright_scalar::Scalar;

/// A vector expressed in a joint's F frame.
#[derive(Clone, Copy, Debug)]
pub enum Local<S> {
    /// Zero.
    Zero,
    /// Along z: `(0, 0, s)`.
    Z(S),
    /// In the x-y plane: `(x, y, 0)`.
    Xy(S, S),
    /// Any vector.
    Full(Vec3<S>),
}

impl<S: Scalar> Local<S> {
    /// Components in F.
    pub fn to_vec(&self) -> Vec3<S> {
        let z = S::zero();
        match *self {
            Local::Zero => Vec3::zero(),
            Local::Z(s) => Vec3::new(z, z, s),
            Local::Xy(x, y) => Vec3::new(x, y, z),
            Local::Full(v) => v,
        }
    }

    /// Components in the frame `r` maps F into (`r` is `R_GF`).
    #[inline]
    pub fn rotate(&self, r: &Mat3<S>) -> Vec3<S> {
        match *self {
            Local::Zero => Vec3::zero(),
            Local::Z(s) => r.col(2).scale(s),
            Local::Xy(x, y) => r.col(0).scale(x) + r.col(1).scale(y),
            Local::Full(v) => r.mul_vec(v),
        }
    }
}

/// A rotation `R_FM` with its structure.
#[derive(Clone, Copy, Debug)]
pub enum LocalRotation<S> {
    /// No rotation.
    Identity,
    /// About z by an angle with this cosine and sine.
    Z {
        /// cos(angle).
        cos: S,
        /// sin(angle).
        sin: S,
    },
    /// Any rotation.
    Full(Mat3<S>),
}

impl<S: Scalar> LocalRotation<S> {
    /// About z by `angle` (rad).
    pub fn about_z(angle: S) -> Self {
        let (sin, cos) = angle.sin_cos();
        LocalRotation::Z { cos, sin }
    }

    /// The matrix.
    pub fn to_mat(&self) -> Mat3<S> {
        match *self {
            LocalRotation::Identity => Mat3::identity(),
            LocalRotation::Z { cos, sin } => {
                let (o, z) = (S::one(), S::zero());
                Mat3 {
                    m: [[cos, -sin, z], [sin, cos, z], [z, z, o]],
                }
            }
            LocalRotation::Full(m) => m,
        }
    }

    /// `r * self`.
    #[inline]
    pub fn premul(&self, r: &Mat3<S>) -> Mat3<S> {
        match *self {
            LocalRotation::Identity => *r,
            LocalRotation::Z { cos, sin } => {
                let (c0, c1) = (r.col(0), r.col(1));
                let n0 = c0.scale(cos) + c1.scale(sin);
                let n1 = c1.scale(cos) - c0.scale(sin);
                let mut m = *r;
                for k in 0..3 {
                    m.m[k][0] = n0.to_array()[k];
                    m.m[k][1] = n1.to_array()[k];
                }
                m
            }
            LocalRotation::Full(f) => r.mul(&f),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sparse_forms_agree_with_full_products() {
        let r = Mat3::from_body_xyz([0.3, -0.7, 1.1]);
        let rot = LocalRotation::about_z(0.4);
        let a = rot.premul(&r);
        let b = r.mul(&rot.to_mat());
        for i in 0..3 {
            for j in 0..3 {
                assert!((a.m[i][j] - b.m[i][j]).abs() < 1e-15);
            }
        }
        for v in [
            Local::Z(0.7),
            Local::Xy(0.2, -0.5),
            Local::Full(Vec3::new(1.0, 2.0, 3.0)),
        ] {
            let x = v.rotate(&r);
            let y = r.mul_vec(v.to_vec());
            assert!((x - y).norm() < 1e-15);
        }
    }
}

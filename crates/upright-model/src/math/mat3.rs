//! 3×3 matrices (rotations and inertia tensors).

use super::Vec3;
use upright_scalar::Scalar;

/// A 3×3 matrix stored by rows. As a rotation `R_AB` it maps components in frame B to
/// components in frame A.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mat3<S> {
    /// Rows.
    pub m: [[S; 3]; 3],
}

impl<S: Scalar> Mat3<S> {
    /// The identity.
    pub fn identity() -> Self {
        let (o, z) = (S::one(), S::zero());
        Self {
            m: [[o, z, z], [z, o, z], [z, z, o]],
        }
    }

    /// A constant matrix.
    pub fn cst(a: Mat3<f64>) -> Self {
        let mut m = [[S::zero(); 3]; 3];
        for (r, row) in m.iter_mut().enumerate() {
            for (c, v) in row.iter_mut().enumerate() {
                *v = S::cst(a.m[r][c]);
            }
        }
        Self { m }
    }

    /// Rotation by `angle` (rad) about the unit axis `u` (right hand rule).
    pub fn about_axis(u: Vec3<f64>, angle: S) -> Self {
        let (s, c) = angle.sin_cos();
        let t = S::one() - c;
        let (x, y, z) = (u.x, u.y, u.z);
        Self {
            m: [
                [t * (x * x) + c, t * (x * y) - s * z, t * (x * z) + s * y],
                [t * (x * y) + s * z, t * (y * y) + c, t * (y * z) - s * x],
                [t * (x * z) - s * y, t * (y * z) + s * x, t * (z * z) + c],
            ],
        }
    }

    /// Rotation by `angle` (rad) about z.
    pub fn about_z(angle: S) -> Self {
        let (s, c) = angle.sin_cos();
        let (o, z) = (S::one(), S::zero());
        Self {
            m: [[c, -s, z], [s, c, z], [z, z, o]],
        }
    }

    /// Matrix times vector.
    #[inline]
    pub fn mul_vec(&self, v: Vec3<S>) -> Vec3<S> {
        let m = &self.m;
        Vec3::new(
            m[0][0] * v.x + m[0][1] * v.y + m[0][2] * v.z,
            m[1][0] * v.x + m[1][1] * v.y + m[1][2] * v.z,
            m[2][0] * v.x + m[2][1] * v.y + m[2][2] * v.z,
        )
    }

    /// Matrix times a constant vector (zero components skipped: model offsets are often
    /// axis-aligned, and each skipped product saves a dual-number multiply).
    #[inline]
    pub fn mul_vec_f(&self, v: Vec3<f64>) -> Vec3<S> {
        let mut out = Vec3::zero();
        for (k, c) in [v.x, v.y, v.z].into_iter().enumerate() {
            if c != 0.0 {
                out += self.col(k).scale_f(c);
            }
        }
        out
    }

    /// Transpose times vector (the inverse rotation applied to `v`).
    #[inline]
    pub fn tr_mul_vec(&self, v: Vec3<S>) -> Vec3<S> {
        let m = &self.m;
        Vec3::new(
            m[0][0] * v.x + m[1][0] * v.y + m[2][0] * v.z,
            m[0][1] * v.x + m[1][1] * v.y + m[2][1] * v.z,
            m[0][2] * v.x + m[1][2] * v.y + m[2][2] * v.z,
        )
    }

    /// Matrix product `self * o`.
    pub fn mul(&self, o: &Self) -> Self {
        let mut m = [[S::zero(); 3]; 3];
        for (r, row) in m.iter_mut().enumerate() {
            for (c, v) in row.iter_mut().enumerate() {
                *v = self.m[r][0] * o.m[0][c] + self.m[r][1] * o.m[1][c] + self.m[r][2] * o.m[2][c];
            }
        }
        Self { m }
    }

    /// Matrix product with a constant matrix, `self * o` (identity and zero entries of `o`
    /// cost nothing).
    pub fn mul_f(&self, o: &Mat3<f64>) -> Self {
        if o.is_identity() {
            return *self;
        }
        let mut m = [[S::zero(); 3]; 3];
        for (r, row) in m.iter_mut().enumerate() {
            for (c, v) in row.iter_mut().enumerate() {
                for k in 0..3 {
                    let b = o.m[k][c];
                    if b != 0.0 {
                        *v += self.m[r][k] * b;
                    }
                }
            }
        }
        Self { m }
    }

    /// Transpose.
    pub fn transpose(&self) -> Self {
        let m = &self.m;
        Self {
            m: [
                [m[0][0], m[1][0], m[2][0]],
                [m[0][1], m[1][1], m[2][1]],
                [m[0][2], m[1][2], m[2][2]],
            ],
        }
    }

    /// Column `c` as a vector.
    #[inline]
    pub fn col(&self, c: usize) -> Vec3<S> {
        Vec3::new(self.m[0][c], self.m[1][c], self.m[2][c])
    }
}

impl Mat3<f64> {
    /// Body-fixed X-Y-Z Euler rotation (OpenSim's `orientation` and `xyz_body_rotation`):
    /// `Rx(a) * Ry(b) * Rz(c)`, angles in radians.
    pub fn from_body_xyz(a: [f64; 3]) -> Self {
        let rx = Self::about_axis(Vec3::new(1.0, 0.0, 0.0), a[0]);
        let ry = Self::about_axis(Vec3::new(0.0, 1.0, 0.0), a[1]);
        let rz = Self::about_axis(Vec3::new(0.0, 0.0, 1.0), a[2]);
        rx.mul(&ry).mul(&rz)
    }

    /// True if exactly the identity.
    pub fn is_identity(&self) -> bool {
        *self == Self::identity()
    }

    /// This constant matrix times a vector of any scalar (zero entries skipped).
    #[inline]
    pub fn apply<S: Scalar>(&self, v: Vec3<S>) -> Vec3<S> {
        let mut out = [S::zero(); 3];
        let vs = [v.x, v.y, v.z];
        for (r, o) in out.iter_mut().enumerate() {
            for (k, &x) in vs.iter().enumerate() {
                let a = self.m[r][k];
                if a != 0.0 {
                    *o += x * a;
                }
            }
        }
        Vec3::new(out[0], out[1], out[2])
    }

    /// The symmetric inertia tensor from OpenSim's six numbers
    /// `Ixx Iyy Izz Ixy Ixz Iyz` (kg·m²).
    pub fn inertia(i: [f64; 6]) -> Self {
        Self {
            m: [[i[0], i[3], i[4]], [i[3], i[1], i[5]], [i[4], i[5], i[2]]],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quarter_turn_about_z_maps_x_to_y() {
        let r = Mat3::about_axis(Vec3::new(0.0, 0.0, 1.0), std::f64::consts::FRAC_PI_2);
        let v = r.mul_vec(Vec3::new(1.0, 0.0, 0.0));
        assert!((v.x).abs() < 1e-15 && (v.y - 1.0).abs() < 1e-15);
        let back = r.tr_mul_vec(v);
        assert!((back.x - 1.0).abs() < 1e-15);
    }

    #[test]
    fn body_xyz_is_x_then_y_then_z() {
        let r = Mat3::from_body_xyz([0.3, -0.2, 0.7]);
        let rx = Mat3::about_axis(Vec3::new(1.0, 0.0, 0.0), 0.3);
        let ry = Mat3::about_axis(Vec3::new(0.0, 1.0, 0.0), -0.2);
        let rz = Mat3::about_axis(Vec3::new(0.0, 0.0, 1.0), 0.7);
        let e = rx.mul(&ry).mul(&rz);
        for i in 0..3 {
            for j in 0..3 {
                assert!((r.m[i][j] - e.m[i][j]).abs() < 1e-15);
            }
        }
        // Not the space-fixed order.
        let s = rz.mul(&ry).mul(&rx);
        assert!((r.m[0][1] - s.m[0][1]).abs() > 1e-3);
    }
}

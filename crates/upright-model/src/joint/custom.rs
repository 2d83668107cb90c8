//! `CustomJoint`: OpenSim's `SpatialTransform`.
//!
//! Three rotations about the axes of `rotation1..3`, applied as a body-fixed sequence
//! (the second axis turns with the first rotation), then a translation along the three
//! `translation1..3` axes, which are fixed in F. Each axis carries a function of at most
//! one of the joint's coordinates.

use super::{JointMotion, JointState, Local, LocalRotation, Partial};
use crate::coordinate::MotionType;
use crate::function::Function;
use crate::math::{Mat3, Vec3};
use upright_scalar::Scalar;

/// One of the six axes of a spatial transform.
#[derive(Clone, Debug, PartialEq)]
pub struct TransformAxis {
    /// Unit axis, in F for translations, in the current rotated frame for rotations.
    pub axis: Vec3<f64>,
    /// Index of the joint coordinate (into the joint's coordinate list) the function
    /// depends on; `None` for a constant.
    pub coordinate: Option<usize>,
    /// The function of that coordinate (angle in rad, or distance in m).
    pub function: Function,
}

/// Six transform axes: three rotations, then three translations.
#[derive(Clone, Debug, PartialEq)]
pub struct SpatialTransform {
    /// `rotation1..3, translation1..3`.
    pub axes: [TransformAxis; 6],
    /// Number of joint coordinates.
    pub n_coordinates: usize,
}

impl SpatialTransform {
    /// OpenSim's motion type of joint coordinate `k`: decided by the first axis it
    /// drives, rotational or translational if through the identity function, coupled
    /// otherwise.
    pub fn motion_type(&self, k: usize) -> MotionType {
        match self.axes.iter().position(|a| a.coordinate == Some(k)) {
            Some(i) if self.axes[i].function.is_identity() => {
                if i < 3 {
                    MotionType::Rotational
                } else {
                    MotionType::Translational
                }
            }
            Some(_) => MotionType::Coupled,
            None => MotionType::Translational,
        }
    }

    /// Relative motion of M in F.
    pub fn motion<S: Scalar>(
        &self,
        s: JointState<'_, S>,
        partials: &mut [Partial<S>],
    ) -> JointMotion<S> {
        let mut m = JointMotion::rest();
        for p in partials.iter_mut().take(self.n_coordinates) {
            *p = (Vec3::zero(), Vec3::zero());
        }
        // Value, rate and second rate of each axis function, and d(value)/dq.
        let mut th = [S::zero(); 6];
        let mut thd = [S::zero(); 6];
        let mut thdd = [S::zero(); 6];
        let mut slope = [S::zero(); 6];
        for (k, ax) in self.axes.iter().enumerate() {
            match ax.coordinate {
                Some(c) => {
                    let e = ax.function.eval(s.q[c]);
                    th[k] = e.f;
                    slope[k] = e.d1;
                    thd[k] = e.d1 * s.qd[c];
                    thdd[k] = e.d2 * s.qd[c] * s.qd[c] + e.d1 * s.qdd[c];
                }
                None => th[k] = ax.function.value(S::zero()),
            }
        }
        let r01 = Mat3::about_axis(self.axes[0].axis, th[0]);
        let r12 = Mat3::about_axis(self.axes[1].axis, th[1]);
        let r23 = Mat3::about_axis(self.axes[2].axis, th[2]);
        let r02 = r01.mul(&r12);
        m.r = LocalRotation::Full(r02.mul(&r23));
        // Rotation axes expressed in F.
        let e0 = Vec3::<S>::cst(self.axes[0].axis);
        let e1 = r01.mul_vec_f(self.axes[1].axis);
        let e2 = r02.mul_vec_f(self.axes[2].axis);
        let w0 = e0.scale(thd[0]);
        let w01 = w0 + e1.scale(thd[1]);
        m.w = Local::Full(w01 + e2.scale(thd[2]));
        m.dw = Local::Full(
            e0.scale(thdd[0])
                + e1.scale(thdd[1])
                + e2.scale(thdd[2])
                + w0.cross(e1).scale(thd[1])
                + w01.cross(e2).scale(thd[2]),
        );
        let es = [e0, e1, e2];
        let (mut p, mut v, mut dv) = (Vec3::zero(), Vec3::zero(), Vec3::zero());
        for k in 0..3 {
            let a = Vec3::<S>::cst(self.axes[3 + k].axis);
            p += a.scale(th[3 + k]);
            v += a.scale(thd[3 + k]);
            dv += a.scale(thdd[3 + k]);
        }
        m.p = Local::Full(p);
        m.v = Local::Full(v);
        m.dv = Local::Full(dv);
        for (k, ax) in self.axes.iter().enumerate() {
            if let Some(c) = ax.coordinate {
                if k < 3 {
                    partials[c].0 += es[k].scale(slope[k]);
                } else {
                    partials[c].1 += Vec3::<S>::cst(ax.axis).scale(slope[k]);
                }
            }
        }
        m
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::function::{Constant, Linear};

    fn axis(v: [f64; 3], c: Option<usize>, f: Function) -> TransformAxis {
        TransformAxis {
            axis: Vec3::from_array(v),
            coordinate: c,
            function: f,
        }
    }

    /// Two rotations driven by two coordinates: the angular velocity must equal the
    /// finite-difference rate of the rotation matrix.
    #[test]
    fn angular_velocity_matches_rotation_rate() {
        let lin = || {
            Function::Linear(Linear {
                slope: 1.0,
                intercept: 0.0,
            })
        };
        let zero = || Function::Constant(Constant { value: 0.0 });
        let t = SpatialTransform {
            axes: [
                axis([0.0, 0.0, 1.0], Some(0), lin()),
                axis([1.0, 0.0, 0.0], Some(1), lin()),
                axis([0.0, 1.0, 0.0], None, zero()),
                axis(
                    [1.0, 0.0, 0.0],
                    Some(0),
                    Function::Linear(Linear {
                        slope: 0.1,
                        intercept: 0.0,
                    }),
                ),
                axis([0.0, 1.0, 0.0], None, zero()),
                axis([0.0, 0.0, 1.0], None, zero()),
            ],
            n_coordinates: 2,
        };
        let q = [0.4, -0.7];
        let qd = [1.3, 0.6];
        let qdd = [0.0, 0.0];
        let mut p = [(Vec3::<f64>::zero(), Vec3::zero()); 2];
        let m = t.motion(
            JointState {
                q: &q,
                qd: &qd,
                qdd: &qdd,
            },
            &mut p,
        );
        assert!((p[0].1.x - 0.1).abs() < 1e-15);
        let h = 1e-6;
        let qp = [q[0] + h * qd[0], q[1] + h * qd[1]];
        let qm = [q[0] - h * qd[0], q[1] - h * qd[1]];
        let rp = t
            .motion(
                JointState {
                    q: &qp,
                    qd: &qd,
                    qdd: &qdd,
                },
                &mut p,
            )
            .x_fm()
            .r;
        let rm = t
            .motion(
                JointState {
                    q: &qm,
                    qd: &qd,
                    qdd: &qdd,
                },
                &mut p,
            )
            .x_fm()
            .r;
        // Rdot R^T = [w]x
        let mut rdot = [[0.0; 3]; 3];
        for (i, row) in rdot.iter_mut().enumerate() {
            for (j, v) in row.iter_mut().enumerate() {
                *v = (rp.m[i][j] - rm.m[i][j]) / (2.0 * h);
            }
        }
        let r = m.x_fm().r;
        let (w, v) = (m.w.to_vec(), m.v.to_vec());
        let wx = |i: usize, j: usize| (0..3).map(|k| rdot[i][k] * r.m[j][k]).sum::<f64>();
        assert!((wx(2, 1) - w.x).abs() < 1e-8);
        assert!((wx(0, 2) - w.y).abs() < 1e-8);
        assert!((wx(1, 0) - w.z).abs() < 1e-8);
        assert!((v.x - 0.1 * qd[0]).abs() < 1e-15);
    }
}

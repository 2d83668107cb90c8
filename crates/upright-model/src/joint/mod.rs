//! Joints: the relative motion of a child frame M with respect to a parent frame F.

mod custom;
mod local;
mod pin;
mod planar;
mod weld;

pub use custom::{SpatialTransform, TransformAxis};
pub use local::{Local, LocalRotation};

use crate::coordinate::MotionType;
use crate::math::{Transform, Vec3};
use upright_scalar::Scalar;

/// Most coordinates a joint can have.
pub const MAX_JOINT_DOFS: usize = 6;

/// The kind of joint and its own parameters.
#[derive(Clone, Debug, PartialEq)]
pub enum JointKind {
    /// `WeldJoint`: no relative motion.
    Weld,
    /// `PinJoint`: rotation about the common z axis of F and M.
    Pin,
    /// `PlanarJoint`: rotation about z, then translation along x and y of F
    /// (coordinates: angle, x, y).
    Planar,
    /// `CustomJoint`: a `SpatialTransform` of six functions of its coordinates.
    Custom(Box<SpatialTransform>),
}

/// A joint connecting a parent body to a child body.
#[derive(Clone, Debug, PartialEq)]
pub struct Joint {
    /// Name in the file.
    pub name: String,
    /// Kind and kind-specific parameters.
    pub kind: JointKind,
    /// Index of the parent body (0 is ground).
    pub parent: usize,
    /// Index of the child body.
    pub child: usize,
    /// Pose of the joint frame F in the parent body.
    pub x_pf: Transform<f64>,
    /// Pose of the joint frame M in the child body.
    pub x_bm: Transform<f64>,
    /// Indices into the model's coordinates, in the joint's order.
    pub coordinates: Vec<usize>,
}

/// Relative motion of M in F; every vector is expressed in F.
#[derive(Clone, Copy, Debug)]
pub struct JointMotion<S> {
    /// Rotation `R_FM`.
    pub r: LocalRotation<S>,
    /// Origin of M in F (m).
    pub p: Local<S>,
    /// Angular velocity of M relative to F (rad/s).
    pub w: Local<S>,
    /// Velocity of M's origin relative to F (m/s).
    pub v: Local<S>,
    /// Angular acceleration of M relative to F (rad/s²).
    pub dw: Local<S>,
    /// Acceleration of M's origin relative to F (m/s²).
    pub dv: Local<S>,
}

/// Partial angular and linear velocity (of M's origin) with respect to one coordinate
/// speed, expressed in F (and, once kinematics has run, in ground).
pub type Partial<S> = (Vec3<S>, Vec3<S>);

impl<S: Scalar> JointMotion<S> {
    /// No motion.
    pub(crate) fn rest() -> Self {
        Self {
            r: LocalRotation::Identity,
            p: Local::Zero,
            w: Local::Zero,
            v: Local::Zero,
            dw: Local::Zero,
            dv: Local::Zero,
        }
    }

    /// The pose `X_FM` as a transform.
    pub fn x_fm(&self) -> Transform<S> {
        Transform {
            r: self.r.to_mat(),
            p: self.p.to_vec(),
        }
    }
}

/// Joint coordinate values, speeds and accelerations (one entry per joint coordinate).
#[derive(Clone, Copy, Debug)]
pub struct JointState<'a, S> {
    /// Values (rad or m).
    pub q: &'a [S],
    /// Speeds.
    pub qd: &'a [S],
    /// Accelerations.
    pub qdd: &'a [S],
}

impl Joint {
    /// Relative motion for joint coordinate values, speeds and accelerations; writes the
    /// partial velocities (in F) of each of the joint's coordinates into `partials`.
    ///
    /// # Panics
    /// If the slices are shorter than the joint's coordinate count (internal contract).
    #[track_caller]
    pub fn motion<S: Scalar>(
        &self,
        s: JointState<'_, S>,
        partials: &mut [Partial<S>],
    ) -> JointMotion<S> {
        match &self.kind {
            JointKind::Weld => weld::motion(),
            JointKind::Pin => pin::motion(s, partials),
            JointKind::Planar => planar::motion(s, partials),
            JointKind::Custom(t) => t.motion(s, partials),
        }
    }

    /// Number of coordinates this kind of joint needs (`None`: any, for custom joints).
    pub fn required_dofs(kind: &JointKind) -> Option<usize> {
        match kind {
            JointKind::Weld => Some(0),
            JointKind::Pin => Some(1),
            JointKind::Planar => Some(3),
            JointKind::Custom(_) => None,
        }
    }

    /// OpenSim's motion type of coordinate number `k` of this joint.
    pub fn motion_type(&self, k: usize) -> MotionType {
        match &self.kind {
            JointKind::Pin => MotionType::Rotational,
            JointKind::Planar if k == 0 => MotionType::Rotational,
            JointKind::Weld | JointKind::Planar => MotionType::Translational,
            JointKind::Custom(t) => t.motion_type(k),
        }
    }
}

//! Contact geometry: `ContactSphere` and `ContactHalfSpace`.

use crate::math::{Transform, Vec3};

/// A sphere fixed on a body.
#[derive(Clone, Debug, PartialEq)]
pub struct ContactSphere {
    /// Name in the file.
    pub name: String,
    /// Body it is fixed on.
    pub body: usize,
    /// Centre in the body (m), through any offset frame.
    pub center: Vec3<f64>,
    /// Radius (m).
    pub radius: f64,
}

/// A half-space fixed on a body (often ground). Its frame's x axis is the contact
/// normal: the solid lies on the side the x axis points to.
#[derive(Clone, Debug, PartialEq)]
pub struct ContactHalfSpace {
    /// Name in the file.
    pub name: String,
    /// Body it is fixed on.
    pub body: usize,
    /// Pose of the half-space frame in the body.
    pub pose: Transform<f64>,
}

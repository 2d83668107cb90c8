//! Rigid bodies.

use crate::math::{Mat3, Vec3};

/// A rigid body (`Body`); index 0 of a model's bodies is ground (massless).
#[derive(Clone, Debug, PartialEq)]
pub struct Body {
    /// Name in the file.
    pub name: String,
    /// Mass (kg).
    pub mass: f64,
    /// Centre of mass in the body frame (m).
    pub com: Vec3<f64>,
    /// Inertia about the centre of mass, in body axes (kg·m²).
    pub inertia: Mat3<f64>,
    /// Index of the joint whose child this body is (`None` for ground).
    pub joint: Option<usize>,
}

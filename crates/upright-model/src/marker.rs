//! Markers: points fixed on bodies that a motion-capture system tracks (their positions
//! and Jacobian: `dynamics::marker_positions`, `dynamics::marker_jacobian`).

use crate::math::Vec3;

/// A marker as a model's `MarkerSet` places it.
#[derive(Clone, Debug, PartialEq)]
pub struct Marker {
    /// Name, as the marker file's columns spell it.
    pub name: String,
    /// Body it is fixed on (index into `Model::bodies`).
    pub body: usize,
    /// Position in the body's frame (m); a marker on an offset frame is moved into its
    /// body's frame when read.
    pub location: Vec3<f64>,
    /// OpenSim's `fixed` flag: whether the scale tool's marker placement may move it. It
    /// does not change where the marker is.
    pub fixed: bool,
}

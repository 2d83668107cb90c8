//! Generalised coordinates.

/// A joint coordinate (`Coordinate`).
#[derive(Clone, Debug, PartialEq)]
pub struct Coordinate {
    /// Name in the file.
    pub name: String,
    /// Index of the joint owning it.
    pub joint: usize,
    /// Position in that joint's coordinate list.
    pub index_in_joint: usize,
    /// Default value (rad or m).
    pub default_value: f64,
    /// Default speed (rad/s or m/s).
    pub default_speed: f64,
    /// Range `[min, max]` (rad or m).
    pub range: [f64; 2],
    /// Whether the value should be clamped to the range (a simulation setting).
    pub clamped: bool,
    /// Whether the coordinate is locked at its value (a simulation setting; dynamics
    /// functions treat it as free, as OpenSim's inverse dynamics does).
    pub locked: bool,
    /// What the coordinate measures, as OpenSim classifies it.
    pub motion: MotionType,
}

/// OpenSim's classification of a coordinate.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub enum MotionType {
    /// An angle (rad).
    Rotational,
    /// A distance (m).
    Translational,
    /// Drives the joint through a non-identity function (OpenSim then applies no unit
    /// conversion to it, e.g. in coordinate limit forces).
    Coupled,
}

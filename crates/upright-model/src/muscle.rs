//! Muscles, parsed as data. Their force comes with the muscle models; until then they
//! apply no force.

use crate::path::GeometryPath;
use std::collections::BTreeMap;

/// The muscle model of a muscle.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub enum MuscleKind {
    /// `DeGrooteFregly2016Muscle`.
    DeGrooteFregly2016,
    /// `Millard2012EquilibriumMuscle`.
    Millard2012Equilibrium,
    /// `Thelen2003Muscle`.
    Thelen2003,
}

/// A muscle: its parameters and path. It applies no force yet.
#[derive(Clone, Debug, PartialEq)]
pub struct Muscle {
    /// Name in the file.
    pub name: String,
    /// Muscle model.
    pub kind: MuscleKind,
    /// Maximum isometric force (N).
    pub max_isometric_force: f64,
    /// Optimal fibre length (m).
    pub optimal_fiber_length: f64,
    /// Tendon slack length (m).
    pub tendon_slack_length: f64,
    /// Pennation angle at optimal fibre length (rad).
    pub pennation_angle_at_optimal: f64,
    /// Every other scalar property of the element, by tag (numbers and booleans as 1/0).
    pub parameters: BTreeMap<String, f64>,
    /// The path.
    pub path: GeometryPath,
}

//! `CoordinateCouplerConstraint`: one coordinate given as a function of another.

use crate::function::Function;

/// `q[dependent] = scale * f(q[independent])`. The dependent coordinate is removed from
/// the generalised coordinates: its value, speed and acceleration follow from the
/// independent one by the chain rule, and its generalised force is carried back by
/// `f'(q)`.
#[derive(Clone, Debug, PartialEq)]
pub struct Coupler {
    /// Name in the file.
    pub name: String,
    /// Index (into the model's coordinates) of the independent coordinate.
    pub independent: usize,
    /// Index of the dependent coordinate.
    pub dependent: usize,
    /// The coupling function.
    pub function: Function,
    /// `scale_factor` of the constraint.
    pub scale: f64,
    /// The constraint's index among the Simbody constraints of OpenSim's system (its
    /// `ConstraintIndex`, which names Moco's multiplier `lambda_cid<index>_p0`): one per
    /// coordinate (its lock) and one more per coordinate with a prescribed function, in
    /// joint order, then one per `ConstraintSet` entry in file order (enforced or not).
    pub constraint_index: usize,
}

impl Coupler {
    /// The name Moco gives this constraint's Lagrange multiplier (`lambda_cid4_p0`).
    pub fn multiplier_name(&self) -> String {
        format!("lambda_cid{}_p0", self.constraint_index)
    }

    /// The name Moco gives the velocity-correction slack of this constraint in a
    /// Hermite-Simpson transcription (Posa et al. 2016; `gamma_cid4_p0`).
    pub fn velocity_correction_name(&self) -> String {
        format!("gamma_cid{}_p0", self.constraint_index)
    }
}

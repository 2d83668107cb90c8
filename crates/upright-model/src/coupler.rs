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
}

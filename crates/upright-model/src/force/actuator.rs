//! `CoordinateActuator`: a generalised force `control × optimal_force`.

use upright_scalar::Scalar;

/// A torque or force actuator on one coordinate.
#[derive(Clone, Debug, PartialEq)]
pub struct CoordinateActuator {
    /// Name in the file.
    pub name: String,
    /// Index of the coordinate it drives.
    pub coordinate: usize,
    /// Force (N) or torque (N·m) per unit control.
    pub optimal_force: f64,
    /// Control bounds `[min, max]` (may be infinite).
    pub control_range: [f64; 2],
}

impl CoordinateActuator {
    /// Generalised force for a control value.
    #[inline]
    pub fn force<S: Scalar>(&self, control: S) -> S {
        control * self.optimal_force
    }
}

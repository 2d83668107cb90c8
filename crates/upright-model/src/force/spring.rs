//! `SpringGeneralizedForce`: a linear spring-damper on a coordinate.

use upright_scalar::Scalar;

/// `F = -stiffness (q - rest_length) - viscosity q'` on one coordinate; the prosthetic
/// ankle is one (`M = -k θ - b ω`).
#[derive(Clone, Debug, PartialEq)]
pub struct SpringGeneralizedForce {
    /// Name in the file.
    pub name: String,
    /// Index of the coordinate.
    pub coordinate: usize,
    /// Stiffness (N·m/rad or N/m).
    pub stiffness: f64,
    /// Rest value (rad or m).
    pub rest_length: f64,
    /// Viscosity (N·m·s/rad or N·s/m).
    pub viscosity: f64,
}

impl SpringGeneralizedForce {
    /// Generalised force at value `q` and speed `qd`.
    #[inline]
    pub fn force<S: Scalar>(&self, q: S, qd: S) -> S {
        -(q - self.rest_length) * self.stiffness - qd * self.viscosity
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn resists_displacement_and_motion() {
        let s = SpringGeneralizedForce {
            name: "ankle".into(),
            coordinate: 0,
            stiffness: 400.0,
            rest_length: 0.0,
            viscosity: 0.5,
        };
        assert!((s.force(0.1_f64, 2.0) - (-40.0 - 1.0)).abs() < 1e-12);
    }
}

//! Compliant tendon, implicit form (Moco's): the normalised tendon force and its
//! derivative are given; the tendon velocity follows, the fibre takes the rest of the
//! lengthening speed, and equilibrium is left as a residual.

use super::curves::{tendon_force_length_inverse, tendon_force_length_slope};
use super::{DeGrooteFregly, MuscleOutputs};
use upright_scalar::Scalar;

impl DeGrooteFregly {
    /// Outputs with a compliant tendon in implicit form, for muscle-tendon `length` (m),
    /// `lengthening_speed` (m/s), `activation`, the normalised tendon force (a state) and
    /// its derivative (a control, 1/s). `equilibrium_residual` of the result (tendon
    /// force minus fibre force along the tendon, over `max_isometric_force`) must be
    /// driven to zero.
    pub fn implicit_tendon<S: Scalar>(
        &self,
        length: S,
        lengthening_speed: S,
        activation: S,
        normalized_tendon_force: S,
        normalized_tendon_force_derivative: S,
    ) -> MuscleOutputs<S> {
        let kt = self.tendon_stiffness_constant();
        let lt = tendon_force_length_inverse(normalized_tendon_force, kt);
        let g = self.geometry(length, lt);
        let normalized_tendon_velocity =
            normalized_tendon_force_derivative / tendon_force_length_slope(lt, kt);
        let along = lengthening_speed - normalized_tendon_velocity * self.tendon_slack_length;
        let v = self.velocity_from_along(&g, along);
        let tendon_force = normalized_tendon_force * self.max_isometric_force;
        self.finish(
            &g,
            &v,
            activation,
            Some(tendon_force),
            normalized_tendon_force_derivative,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::muscle::TendonDynamicsMode;

    /// The explicit form's derivative makes the implicit residual vanish (no damping).
    #[test]
    fn explicit_derivative_solves_the_implicit_residual() {
        let m = DeGrooteFregly {
            pennation_angle_at_optimal: 0.2,
            tendon_compliance_dynamics_mode: TendonDynamicsMode::Implicit,
            ..DeGrooteFregly::default()
        };
        let (l, v, a, f) = (0.31_f64, -0.15, 0.6, 0.4);
        let e = m.explicit_tendon(l, v, a, f);
        let i = m.implicit_tendon(l, v, a, f, e.normalized_tendon_force_derivative);
        assert!(i.equilibrium_residual.abs() < 1e-12);
        assert!((i.fiber_velocity - e.fiber_velocity).abs() < 1e-12);
        assert!(e.equilibrium_residual.abs() < 1e-12);
    }
}

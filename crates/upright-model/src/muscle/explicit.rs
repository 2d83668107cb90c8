//! Compliant tendon, explicit form: the tendon force gives the fibre force, the
//! force-velocity inverse gives the fibre velocity, and the rest of the lengthening speed
//! stretches the tendon.

use super::curves::{
    force_velocity_inverse, tendon_force_length_inverse, tendon_force_length_slope,
};
use super::fiber::Velocity;
use super::{DeGrooteFregly, MuscleOutputs};
use upright_scalar::Scalar;

impl DeGrooteFregly {
    /// Outputs with a compliant tendon in explicit form, for muscle-tendon `length` (m),
    /// `lengthening_speed` (m/s), `activation` and the normalised tendon force state;
    /// `normalized_tendon_force_derivative` of the result is the state's derivative.
    ///
    /// As in opensim-core, the force-velocity multiplier is
    /// `(F̃T / cos α - f_PE) / (a f_L)`, without the damping force, and the fibre force
    /// then includes damping (so the equilibrium residual is minus the normalised damping
    /// force along the tendon).
    /// It divides by `a f_L`: zero activation gives an infinite derivative.
    pub fn explicit_tendon<S: Scalar>(
        &self,
        length: S,
        lengthening_speed: S,
        activation: S,
        normalized_tendon_force: S,
    ) -> MuscleOutputs<S> {
        let kt = self.tendon_stiffness_constant();
        let lt = tendon_force_length_inverse(normalized_tendon_force, kt);
        let g = self.geometry(length, lt);
        let normalized_fiber_force = normalized_tendon_force / g.cos_pennation;
        let multiplier =
            (normalized_fiber_force - g.passive_force) / (activation * g.active_force_length);
        let normalized_fiber_velocity = force_velocity_inverse(multiplier);
        let fiber_velocity = normalized_fiber_velocity * self.max_contraction_speed();
        let tendon_velocity = lengthening_speed - fiber_velocity / g.cos_pennation;
        let derivative =
            tendon_velocity / self.tendon_slack_length * tendon_force_length_slope(lt, kt);
        let v = Velocity {
            fiber_velocity,
            normalized_fiber_velocity,
            force_velocity: multiplier,
        };
        let tendon_force = normalized_tendon_force * self.max_isometric_force;
        self.finish(&g, &v, activation, Some(tendon_force), derivative)
    }
}

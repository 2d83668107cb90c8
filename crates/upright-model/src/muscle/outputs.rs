//! The inputs and outputs of one muscle evaluation, and the dispatch on the tendon model.

use super::{DeGrooteFregly, Tendon};
use upright_scalar::Scalar;

/// What a muscle needs to know at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MuscleState<S> {
    /// Muscle-tendon length (m), from the path.
    pub length: S,
    /// Muscle-tendon lengthening speed (m/s), from the path.
    pub lengthening_speed: S,
    /// Activation (the excitation when `ignore_activation_dynamics` is set).
    pub activation: S,
    /// Normalised tendon force (state of a compliant tendon; unused when rigid).
    pub normalized_tendon_force: S,
    /// Its time derivative (1/s): the control of the implicit mode; unused otherwise.
    pub normalized_tendon_force_derivative: S,
}

/// Everything one evaluation of a muscle gives. Forces in N, lengths in m, speeds in
/// m/s; "normalized" lengths are over the optimal fibre length (fibre) or the tendon
/// slack length (tendon), normalised fibre velocity over
/// `max_contraction_velocity × optimal_fiber_length`, normalised forces over
/// `max_isometric_force`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MuscleOutputs<S> {
    /// Tendon force (N): the force the muscle applies along its path.
    pub tendon_force: S,
    /// Tendon force over `max_isometric_force`.
    pub normalized_tendon_force: S,
    /// d(normalised tendon force)/dt (1/s): computed in explicit mode, the given
    /// control in implicit mode, zero for a rigid tendon.
    pub normalized_tendon_force_derivative: S,
    /// Fibre-tendon equilibrium residual, normalised as opensim-core 4.6 gives it:
    /// (tendon force - fibre force along the tendon) / `max_isometric_force`. The
    /// implicit mode's path constraint; zero for a rigid tendon, and in explicit mode
    /// the damping force along the tendon (normalised).
    pub equilibrium_residual: S,
    /// Tendon length (m).
    pub tendon_length: S,
    /// Tendon length over slack length.
    pub normalized_tendon_length: S,
    /// Fibre length (m).
    pub fiber_length: S,
    /// Fibre length over optimal fibre length.
    pub normalized_fiber_length: S,
    /// Fibre lengthening velocity (m/s).
    pub fiber_velocity: S,
    /// Normalised fibre velocity (-1 at maximum shortening speed).
    pub normalized_fiber_velocity: S,
    /// Pennation angle (rad).
    pub pennation_angle: S,
    /// Cosine of the pennation angle.
    pub cos_pennation_angle: S,
    /// Active force-length multiplier.
    pub active_force_length_multiplier: S,
    /// Passive force-length multiplier (zero with `ignore_passive_fiber_force`).
    pub passive_force_multiplier: S,
    /// Force-velocity multiplier.
    pub force_velocity_multiplier: S,
    /// Active fibre force (N), along the fibre.
    pub active_fiber_force: S,
    /// Passive fibre force (N), along the fibre: elastic plus damping.
    pub passive_fiber_force: S,
    /// Elastic part of the passive fibre force (N).
    pub passive_fiber_elastic_force: S,
    /// Damping part of the passive fibre force (N).
    pub passive_fiber_damping_force: S,
    /// Total fibre force (N), along the fibre.
    pub fiber_force: S,
    /// Fibre force along the tendon (N).
    pub fiber_force_along_tendon: S,
}

impl DeGrooteFregly {
    /// Evaluate the muscle with the tendon model its properties select
    /// ([`DeGrooteFregly::tendon`]): [`DeGrooteFregly::rigid_tendon`],
    /// [`DeGrooteFregly::explicit_tendon`] or [`DeGrooteFregly::implicit_tendon`].
    pub fn outputs<S: Scalar>(&self, state: &MuscleState<S>) -> MuscleOutputs<S> {
        match self.tendon() {
            Tendon::Rigid => {
                self.rigid_tendon(state.length, state.lengthening_speed, state.activation)
            }
            Tendon::Explicit => self.explicit_tendon(
                state.length,
                state.lengthening_speed,
                state.activation,
                state.normalized_tendon_force,
            ),
            Tendon::Implicit => self.implicit_tendon(
                state.length,
                state.lengthening_speed,
                state.activation,
                state.normalized_tendon_force,
                state.normalized_tendon_force_derivative,
            ),
        }
    }
}

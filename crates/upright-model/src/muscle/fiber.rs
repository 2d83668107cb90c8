//! Fibre geometry with a constant fibre width, and fibre forces from the multipliers.

use super::curves::{active_force_length, force_velocity, passive_force_length};
use super::{DeGrooteFregly, MuscleOutputs};
use upright_scalar::Scalar;

/// Fibre length and pennation for a muscle-tendon length and a tendon length.
#[derive(Clone, Copy)]
pub(super) struct Geometry<S> {
    pub normalized_tendon_length: S,
    pub tendon_length: S,
    pub fiber_length: S,
    pub normalized_fiber_length: S,
    pub cos_pennation: S,
    pub pennation_angle: S,
    pub active_force_length: S,
    pub passive_force: S,
}

/// Fibre velocity and the force-velocity multiplier.
#[derive(Clone, Copy)]
pub(super) struct Velocity<S> {
    pub fiber_velocity: S,
    pub normalized_fiber_velocity: S,
    pub force_velocity: S,
}

impl DeGrooteFregly {
    /// The fibre spans what the tendon leaves of the muscle-tendon length; with the fibre
    /// width `w` constant, `l_f = sqrt((L - l_T)² + w²)` and `sin α = w / l_f`.
    pub(super) fn geometry<S: Scalar>(
        &self,
        length: S,
        normalized_tendon_length: S,
    ) -> Geometry<S> {
        let w = self.fiber_width();
        let tendon_length = normalized_tendon_length * self.tendon_slack_length;
        let along = length - tendon_length;
        let fiber_length = (along * along + w * w).sqrt();
        let normalized_fiber_length = fiber_length / self.optimal_fiber_length;
        let passive_force = if self.ignore_passive_fiber_force {
            S::zero()
        } else {
            passive_force_length(
                normalized_fiber_length,
                self.passive_fiber_strain_at_one_norm_force,
            )
        };
        Geometry {
            normalized_tendon_length,
            tendon_length,
            fiber_length,
            normalized_fiber_length,
            cos_pennation: along / fiber_length,
            pennation_angle: (fiber_length.recip() * w).asin(),
            active_force_length: active_force_length(
                normalized_fiber_length,
                self.active_force_width_scale,
            ),
            passive_force,
        }
    }

    /// Fibre velocity from the fibre's speed along the tendon.
    pub(super) fn velocity_from_along<S: Scalar>(&self, g: &Geometry<S>, along: S) -> Velocity<S> {
        let fiber_velocity = along * g.cos_pennation;
        let normalized_fiber_velocity = fiber_velocity / self.max_contraction_speed();
        Velocity {
            fiber_velocity,
            normalized_fiber_velocity,
            force_velocity: force_velocity(normalized_fiber_velocity),
        }
    }

    /// Fibre forces; the tendon force is the fibre force along the tendon when
    /// `tendon_force` is `None` (rigid tendon).
    pub(super) fn finish<S: Scalar>(
        &self,
        g: &Geometry<S>,
        v: &Velocity<S>,
        activation: S,
        tendon_force: Option<S>,
        normalized_tendon_force_derivative: S,
    ) -> MuscleOutputs<S> {
        let fmax = self.max_isometric_force;
        let active = activation * g.active_force_length * v.force_velocity * fmax;
        let elastic = g.passive_force * fmax;
        let damping = v.normalized_fiber_velocity * (self.fiber_damping * fmax);
        let fiber_force = active + elastic + damping;
        let along = fiber_force * g.cos_pennation;
        let (tendon_force, residual) = match tendon_force {
            Some(t) => (t, (t - along) / fmax),
            None => (along, S::zero()),
        };
        MuscleOutputs {
            tendon_force,
            normalized_tendon_force: tendon_force / fmax,
            normalized_tendon_force_derivative,
            equilibrium_residual: residual,
            tendon_length: g.tendon_length,
            normalized_tendon_length: g.normalized_tendon_length,
            fiber_length: g.fiber_length,
            normalized_fiber_length: g.normalized_fiber_length,
            fiber_velocity: v.fiber_velocity,
            normalized_fiber_velocity: v.normalized_fiber_velocity,
            pennation_angle: g.pennation_angle,
            cos_pennation_angle: g.cos_pennation,
            active_force_length_multiplier: g.active_force_length,
            passive_force_multiplier: g.passive_force,
            force_velocity_multiplier: v.force_velocity,
            active_fiber_force: active,
            passive_fiber_force: elastic + damping,
            passive_fiber_elastic_force: elastic,
            passive_fiber_damping_force: damping,
            fiber_force,
            fiber_force_along_tendon: along,
        }
    }
}

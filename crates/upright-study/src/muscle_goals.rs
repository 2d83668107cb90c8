//! The terms a muscle-driven objective may hold: the control effort (MocoControlGoal) and
//! the seed's eq.-5.6 goals. Each is one integrand; its factor (weight × scale) is the
//! task's. The integrands themselves are evaluated by [`crate::muscle_driven`], which has
//! the muscles' states and outputs at hand.

use crate::torque_driven::Effort;

/// One objective term of a muscle-driven problem.
#[derive(Debug, Clone, PartialEq)]
pub enum MuscleGoal {
    /// `Σ_c w_c |c|^p` over excitations then coordinate-actuator controls.
    ControlEffort(Effort),
    /// `Σ_m a_m²`.
    SquaredActivations,
    /// `Σ_m (F_m / F_max,m)²` (tendon forces).
    SquaredTendonForces,
    /// `(x_CoM − x_target)²`, ground x.
    ComBaseOfSupport {
        /// Centre of the base of support along ground x (m).
        target_x: f64,
    },
    /// `Σ_i u̇_i²` (generalised accelerations).
    SquaredAccelerations,
    /// `Σ_m (dF̃ᵀ_m/dt)²` over the compliant muscles.
    SquaredTendonForceDerivatives,
}

impl MuscleGoal {
    /// The name the integrand and the results carry.
    pub fn name(&self) -> &'static str {
        match self {
            MuscleGoal::ControlEffort(_) => "control_effort",
            MuscleGoal::SquaredActivations => "squared_activations",
            MuscleGoal::SquaredTendonForces => "squared_tendon_forces",
            MuscleGoal::ComBaseOfSupport { .. } => "com_base_of_support",
            MuscleGoal::SquaredAccelerations => "squared_accelerations",
            MuscleGoal::SquaredTendonForceDerivatives => "squared_tendon_force_derivatives",
        }
    }
}

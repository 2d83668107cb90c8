//! Goals: the terms of the objective, each a small named piece with a weight.
//!
//! A goal's contribution is `weight × scale × ∫ integrand dt`. The scale is a fixed factor
//! that brings terms of different units to comparable sizes; the goals of the seed's
//! eq. 5.6 default to the seed's factors (tendon-force derivative 0.5, centre of mass
//! 100), the others to 1. The squared accelerations are 1e-2 in eq. 5.6 and 1e-3 (as a
//! weight) in the sit-to-stand objective: their scale stays 1 unless a study sets it.

use serde::Deserialize;
use std::collections::BTreeMap;

/// One goal.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(tag = "type", rename_all = "kebab-case", deny_unknown_fields)]
pub enum Goal {
    /// ∫ Σ w_a |u_a|^p dt over the actuator controls (muscle excitations and coordinate
    /// actuators), like MocoControlGoal.
    ControlEffort {
        /// Weight of the goal.
        weight: f64,
        /// Exponent p (≥ 2; default 2).
        #[serde(default = "two")]
        exponent: f64,
        /// Per-actuator weights w_a by actuator name (default 1 each).
        #[serde(default)]
        weights: BTreeMap<String, f64>,
    },
    /// ∫ Σ α_i² dt over the generalised accelerations of every coordinate.
    SquaredAccelerations {
        /// Weight of the goal.
        weight: f64,
        /// Scale factor (default 1; eq. 5.6 uses 1e-2).
        #[serde(default = "one")]
        scale: f64,
    },
    /// ∫ Σ a_m² dt over every muscle's activation (eq. 5.6, first term).
    SquaredActivations {
        /// Weight of the goal.
        weight: f64,
        /// Scale factor (default 1, as eq. 5.6).
        #[serde(default = "one")]
        scale: f64,
    },
    /// ∫ Σ (F_m / F_max,m)² dt over every muscle's tendon force normalised by its maximum
    /// isometric force (eq. 5.6, second term).
    SquaredTendonForces {
        /// Weight of the goal.
        weight: f64,
        /// Scale factor (default 1, as eq. 5.6).
        #[serde(default = "one")]
        scale: f64,
    },
    /// ∫ ((r_CoM − r_BoS) · s)² dt: the whole-body centre of mass's distance from the
    /// centre of the base of support along the sagittal axis s (ground x), squared
    /// (eq. 5.6, third term).
    ComBaseOfSupport {
        /// Weight of the goal.
        weight: f64,
        /// Scale factor (default 1e2, as eq. 5.6).
        #[serde(default = "hundred")]
        scale: f64,
        /// The base of support along ground x, `[back, front]` (m): for a foot on the
        /// ground, heel to metatarsal heads. r_BoS is its midpoint.
        base_of_support: [f64; 2],
    },
    /// ∫ Σ (dF̃ᵀ_m/dt)² dt over every compliant muscle's normalised tendon force
    /// derivative (eq. 5.6, fifth term; needs implicit compliant tendons).
    SquaredTendonForceDerivatives {
        /// Weight of the goal.
        weight: f64,
        /// Scale factor (default 0.5, as eq. 5.6).
        #[serde(default = "half")]
        scale: f64,
    },
}

fn two() -> f64 {
    2.0
}

fn one() -> f64 {
    1.0
}

fn hundred() -> f64 {
    1e2
}

fn half() -> f64 {
    0.5
}

/// Every goal type a study file accepts.
pub const GOAL_TYPES: &str = "control-effort, squared-accelerations, squared-activations, squared-tendon-forces, com-base-of-support, squared-tendon-force-derivatives";

impl Goal {
    /// The name reported in results.
    pub fn name(&self) -> &'static str {
        match self {
            Goal::ControlEffort { .. } => "control_effort",
            Goal::SquaredAccelerations { .. } => "squared_accelerations",
            Goal::SquaredActivations { .. } => "squared_activations",
            Goal::SquaredTendonForces { .. } => "squared_tendon_forces",
            Goal::ComBaseOfSupport { .. } => "com_base_of_support",
            Goal::SquaredTendonForceDerivatives { .. } => "squared_tendon_force_derivatives",
        }
    }

    /// The type as written in a study file.
    pub fn type_name(&self) -> String {
        self.name().replace('_', "-")
    }

    /// The goal's weight.
    pub fn weight(&self) -> f64 {
        match self {
            Goal::ControlEffort { weight, .. }
            | Goal::SquaredAccelerations { weight, .. }
            | Goal::SquaredActivations { weight, .. }
            | Goal::SquaredTendonForces { weight, .. }
            | Goal::ComBaseOfSupport { weight, .. }
            | Goal::SquaredTendonForceDerivatives { weight, .. } => *weight,
        }
    }

    /// The goal's weight, to change it (sweeps, inverse optimal control).
    pub fn weight_mut(&mut self) -> &mut f64 {
        match self {
            Goal::ControlEffort { weight, .. }
            | Goal::SquaredAccelerations { weight, .. }
            | Goal::SquaredActivations { weight, .. }
            | Goal::SquaredTendonForces { weight, .. }
            | Goal::ComBaseOfSupport { weight, .. }
            | Goal::SquaredTendonForceDerivatives { weight, .. } => weight,
        }
    }

    /// The goal's scale factor (1 for the control effort).
    pub fn scale(&self) -> f64 {
        match self {
            Goal::ControlEffort { .. } => 1.0,
            Goal::SquaredAccelerations { scale, .. }
            | Goal::SquaredActivations { scale, .. }
            | Goal::SquaredTendonForces { scale, .. }
            | Goal::ComBaseOfSupport { scale, .. }
            | Goal::SquaredTendonForceDerivatives { scale, .. } => *scale,
        }
    }

    /// The factor on the goal's integral: weight × scale.
    pub fn factor(&self) -> f64 {
        self.weight() * self.scale()
    }

    /// Checks values, naming the first one out of range.
    pub fn check(&self, index: usize) -> Result<(), String> {
        let w = self.weight();
        if !(w.is_finite() && w >= 0.0) {
            return Err(format!(
                "goals[{index}] ({}): weight {w} must be finite and >= 0",
                self.name()
            ));
        }
        let s = self.scale();
        if !(s.is_finite() && s > 0.0) {
            return Err(format!(
                "goals[{index}] ({}): scale {s} must be finite and > 0",
                self.name()
            ));
        }
        match self {
            Goal::ControlEffort {
                exponent, weights, ..
            } => {
                if !(exponent.is_finite() && *exponent >= 2.0) {
                    return Err(format!(
                        "goals[{index}] (control_effort): exponent {exponent} must be a number >= 2 (2 is MocoControlGoal's default)"
                    ));
                }
                for (k, v) in weights {
                    if !(v.is_finite() && *v >= 0.0) {
                        return Err(format!("goals[{index}] (control_effort): weight of `{k}` = {v} must be finite and >= 0"));
                    }
                }
            }
            Goal::ComBaseOfSupport {
                base_of_support: [a, b],
                ..
            } if !(a.is_finite() && b.is_finite() && a <= b) => {
                return Err(format!("goals[{index}] (com_base_of_support): base_of_support = [{a}, {b}] must be two finite numbers [back, front] with back <= front (m, along ground x)"));
            }
            _ => {}
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Deserialize)]
    struct Goals {
        goals: Vec<Goal>,
    }

    #[test]
    fn seed_scale_factors_are_the_defaults() {
        let g: Goals = toml::from_str(
            r#"
            [[goals]]
            type = "squared-activations"
            weight = 0.2
            [[goals]]
            type = "squared-tendon-forces"
            weight = 0.2
            [[goals]]
            type = "com-base-of-support"
            weight = 0.2
            base_of_support = [-0.1, 0.05]
            [[goals]]
            type = "squared-accelerations"
            weight = 0.2
            scale = 1e-2
            [[goals]]
            type = "squared-tendon-force-derivatives"
            weight = 0.2
            "#,
        )
        .unwrap();
        let scales: Vec<f64> = g.goals.iter().map(Goal::scale).collect();
        assert_eq!(scales, [1.0, 1.0, 1e2, 1e-2, 0.5]);
        for (i, goal) in g.goals.iter().enumerate() {
            goal.check(i).unwrap();
            assert_eq!(goal.weight(), 0.2);
        }
    }

    #[test]
    fn bad_base_of_support_is_named() {
        let g = Goal::ComBaseOfSupport {
            weight: 1.0,
            scale: 1e2,
            base_of_support: [0.1, -0.1],
        };
        let e = g.check(3).unwrap_err();
        assert!(
            e.contains("goals[3]") && e.contains("base_of_support"),
            "{e}"
        );
    }
}

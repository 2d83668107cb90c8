//! Goals: the terms of the objective, each a small named piece with a weight.

use serde::Deserialize;
use std::collections::BTreeMap;

/// One goal.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(tag = "type", rename_all = "kebab-case", deny_unknown_fields)]
pub enum Goal {
    /// ∫ Σ w_a |u_a|^p dt over the actuator controls, like MocoControlGoal.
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
    },
}

fn two() -> f64 {
    2.0
}

impl Goal {
    /// The name reported in results.
    pub fn name(&self) -> &'static str {
        match self {
            Goal::ControlEffort { .. } => "control_effort",
            Goal::SquaredAccelerations { .. } => "squared_accelerations",
        }
    }

    /// The goal's weight.
    pub fn weight(&self) -> f64 {
        match self {
            Goal::ControlEffort { weight, .. } | Goal::SquaredAccelerations { weight } => *weight,
        }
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
        if let Goal::ControlEffort {
            exponent, weights, ..
        } = self
        {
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
        Ok(())
    }
}

//! The control effort `∫ Σ_c w_c |c|^p dt` over the formulation's effort controls (the
//! muscles' excitations, then the coordinate actuators' controls), like Moco's
//! MocoControlGoal.

use super::{Goal, GoalContext, GoalPoint};
use serde::Deserialize;
use std::collections::BTreeMap;
use upright_scalar::Scalar;

/// The study file's `control-effort` goal.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControlEffort {
    /// Weight of the goal.
    pub weight: f64,
    /// Exponent p (≥ 2; default 2).
    #[serde(default = "two")]
    pub exponent: f64,
    /// Per-control weights w_c by actuator or muscle name (default 1 each).
    #[serde(default)]
    pub weights: BTreeMap<String, f64>,
}

fn two() -> f64 {
    2.0
}

/// The effort's shape bound to a formulation: a weight per effort control, in order, and
/// the exponent (the default has no controls).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Effort {
    /// Weight per effort control.
    pub weights: Vec<f64>,
    /// Exponent p ≥ 2.
    pub exponent: f64,
}

impl Goal for ControlEffort {
    const NAME: &'static str = "control_effort";
    type Bound = Effort;

    fn weight(&self) -> f64 {
        self.weight
    }

    fn weight_mut(&mut self) -> &mut f64 {
        &mut self.weight
    }

    /// Always 1: the control effort has no scale.
    fn scale(&self) -> f64 {
        1.0
    }

    fn check(&self) -> Result<(), String> {
        let p = self.exponent;
        if !(p.is_finite() && p >= 2.0) {
            return Err(format!(
                "exponent {p} must be a number >= 2 (2 is MocoControlGoal's default)"
            ));
        }
        for (k, v) in &self.weights {
            if !(v.is_finite() && *v >= 0.0) {
                return Err(format!("weight of `{k}` = {v} must be finite and >= 0"));
            }
        }
        Ok(())
    }

    fn bind(&self, context: &GoalContext<'_>) -> Result<Effort, String> {
        let names = context.controls;
        let mut weights = vec![1.0; names.len()];
        for (name, &w) in &self.weights {
            let Some(i) = names.iter().position(|n| n == name) else {
                return Err(format!(
                    "model `{}` has no {} named `{name}`; it has: {}",
                    context.model.name,
                    context.control_kind,
                    names.join(", ")
                ));
            };
            weights[i] = w;
        }
        Ok(Effort {
            weights,
            exponent: self.exponent,
        })
    }

    fn integrand<S: Scalar>(&self, e: &Effort, p: &GoalPoint<'_, S>) -> S {
        p.effort_controls
            .iter()
            .zip(&e.weights)
            .fold(S::cst(0.0), |a, (&c, &w)| {
                let sq = c * c;
                a + if e.exponent == 2.0 {
                    sq * w
                } else {
                    sq.powf(0.5 * e.exponent) * w
                }
            })
    }
}

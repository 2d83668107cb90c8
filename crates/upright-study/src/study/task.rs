//! The task: how long the motion takes, what may differ at its end, how fast it may
//! accelerate.

use serde::Deserialize;
use std::collections::BTreeMap;
use upright_problem::Quantity;

/// Duration: a fixed number of seconds, or free within bounds.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(untagged)]
pub enum Duration {
    /// Fixed (s).
    Fixed(f64),
    /// Free within `[min, max]` (s), starting from `guess` (default: the midpoint).
    Free {
        /// Shortest (s).
        min: f64,
        /// Longest (s).
        max: f64,
        /// First guess (s).
        guess: Option<f64>,
    },
}

impl Duration {
    /// `(min, max, guess)` in seconds, or what is wrong.
    pub fn range(&self) -> Result<(f64, f64, f64), String> {
        let (lo, hi, g) = match *self {
            Duration::Fixed(d) => (d, d, d),
            Duration::Free { min, max, guess } => (min, max, guess.unwrap_or(0.5 * (min + max))),
        };
        if !(lo.is_finite() && hi.is_finite() && lo > 0.0 && hi >= lo) {
            return Err(format!(
                "`task.duration` must be a positive number of seconds or {{ min, max }} with 0 < min <= max; got min {lo}, max {hi}"
            ));
        }
        if !(lo..=hi).contains(&g) {
            return Err(format!(
                "`task.duration.guess` = {g} lies outside [{lo}, {hi}]"
            ));
        }
        Ok((lo, hi, g))
    }
}

/// The task section.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Task {
    /// Duration of the motion.
    pub duration: Duration,
    /// Coordinates whose end value is left free within their range (e.g. the pelvis's
    /// horizontal position: the standing equilibrium holds anywhere along the floor).
    #[serde(default)]
    pub free_at_end: Vec<String>,
    /// Bound on every generalised acceleration (rad/s² or m/s²; default 500).
    #[serde(default = "default_max_acceleration")]
    pub max_acceleration: f64,
    /// Spheres whose mean position the first guess keeps on the floor (the feet); default
    /// the spheres of the contact-force constraints.
    #[serde(default)]
    pub planted: Vec<String>,
    /// Start value of every coordinate, by name (muscle-driven predictions; at rest).
    #[serde(default)]
    pub initial: BTreeMap<String, Quantity>,
    /// End value of every coordinate, by name (muscle-driven predictions; at rest).
    #[serde(default, rename = "final")]
    pub end: BTreeMap<String, Quantity>,
    /// Activation and excitation of every muscle in the first guess (muscle-driven
    /// predictions; default 0.1).
    #[serde(default = "default_guess_activation")]
    pub guess_activation: f64,
}

fn default_guess_activation() -> f64 {
    0.1
}

fn default_max_acceleration() -> f64 {
    500.0
}

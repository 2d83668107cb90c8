//! The muscle settings a muscle-driven prediction used, for `summary.json`: activation
//! dynamics (time constants and the tanh smoothing `b` of De Groote et al. 2016) and the
//! tendon model, per muscle, with the values all muscles share.

use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use upright_model::muscle::{DeGrooteFregly, Tendon};

/// One muscle's activation dynamics and tendon model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MuscleSetting {
    /// `activation_time_constant` (s).
    pub activation_time_constant_s: f64,
    /// `deactivation_time_constant` (s).
    pub deactivation_time_constant_s: f64,
    /// `activation_dynamics_smoothing`: the steepness b of the tanh switching between
    /// activation and deactivation (opensim-core's default 0.1).
    pub activation_dynamics_smoothing: f64,
    /// `rigid`, or `implicit` (compliant, normalised tendon force a state).
    pub tendon: String,
}

/// Every muscle's settings, and each value when all muscles share it (`null` when they
/// differ: read `per_muscle` then).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MuscleSettings {
    /// The activation time constant all muscles share (s).
    pub activation_time_constant_s: Option<f64>,
    /// The deactivation time constant all muscles share (s).
    pub deactivation_time_constant_s: Option<f64>,
    /// The activation smoothing b all muscles share.
    pub activation_dynamics_smoothing: Option<f64>,
    /// The tendon model all muscles share.
    pub tendon: Option<String>,
    /// Each muscle's settings, by name.
    pub per_muscle: BTreeMap<String, MuscleSetting>,
}

impl MuscleSettings {
    /// The settings of `muscles` (properties as the problem used them), named by `names`
    /// (same order).
    pub fn new<'a>(names: impl IntoIterator<Item = &'a str>, muscles: &[DeGrooteFregly]) -> Self {
        let each: Vec<MuscleSetting> = muscles
            .iter()
            .map(|p| MuscleSetting {
                activation_time_constant_s: p.activation_time_constant,
                deactivation_time_constant_s: p.deactivation_time_constant,
                activation_dynamics_smoothing: p.activation_dynamics_smoothing,
                tendon: match p.tendon() {
                    Tendon::Rigid => "rigid",
                    Tendon::Implicit => "implicit",
                    Tendon::Explicit => "explicit",
                }
                .to_string(),
            })
            .collect();
        fn shared<T: PartialEq + Clone>(v: impl Iterator<Item = T>) -> Option<T> {
            let mut v = v.peekable();
            let first = v.peek()?.clone();
            v.all(|x| x == first).then_some(first)
        }
        Self {
            activation_time_constant_s: shared(each.iter().map(|s| s.activation_time_constant_s)),
            deactivation_time_constant_s: shared(
                each.iter().map(|s| s.deactivation_time_constant_s),
            ),
            activation_dynamics_smoothing: shared(
                each.iter().map(|s| s.activation_dynamics_smoothing),
            ),
            tendon: shared(each.iter().map(|s| s.tendon.clone())),
            per_muscle: names.into_iter().map(String::from).zip(each).collect(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shared_values_and_per_muscle_when_they_differ() {
        let a = DeGrooteFregly {
            ignore_tendon_compliance: true,
            ..DeGrooteFregly::default()
        };
        let mut b = a.clone();
        b.activation_dynamics_smoothing = 10.0;
        let s = MuscleSettings::new(["a", "b"], &[a.clone(), b]);
        assert_eq!(
            s.activation_time_constant_s,
            Some(a.activation_time_constant)
        );
        assert_eq!(
            s.deactivation_time_constant_s,
            Some(a.deactivation_time_constant)
        );
        assert_eq!(s.tendon.as_deref(), Some("rigid"));
        assert_eq!(s.activation_dynamics_smoothing, None);
        assert_eq!(s.per_muscle["a"].activation_dynamics_smoothing, 0.1);
        assert_eq!(s.per_muscle["b"].activation_dynamics_smoothing, 10.0);
        let json = serde_json::to_string(&s).unwrap();
        assert!(
            json.contains("\"activation_dynamics_smoothing\":null"),
            "{json}"
        );
        let back: MuscleSettings = serde_json::from_str(&json).unwrap();
        assert_eq!(back, s);
    }
}

//! The first guess of a prediction: the motion passes through optional intermediate
//! postures ("via" postures, each found by the equilibrium method like the end postures),
//! with the feet kept planted in between.

use super::posture::PostureSpec;
use serde::Deserialize;
use std::collections::BTreeMap;
use upright_problem::Quantity;

/// An intermediate posture at a fraction of the motion.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ViaPosture {
    /// Fraction of the duration (0 < at < 1).
    pub at: f64,
    /// Half-spaces, spheres or pairs in play.
    pub contacts: Vec<String>,
    /// Locked coordinates and their values.
    pub lock: BTreeMap<String, Quantity>,
    /// Start values of free coordinates.
    #[serde(default)]
    pub guess: BTreeMap<String, Quantity>,
    /// Equilibrium method (default free fall).
    #[serde(default)]
    pub method: Option<upright_sim::Method>,
}

impl ViaPosture {
    /// As a posture specification.
    pub fn posture(&self) -> PostureSpec {
        PostureSpec {
            contacts: self.contacts.clone(),
            lock: self.lock.clone(),
            guess: self.guess.clone(),
            method: self.method,
        }
    }
}

/// The `[first_guess]` section.
#[derive(Debug, Clone, PartialEq, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct FirstGuess {
    /// Intermediate postures, in time order.
    #[serde(default)]
    pub via: Vec<ViaPosture>,
    /// A trajectory file to start from instead (upright's `solution.sto` or a
    /// MocoTrajectory of the same model, interpolated onto the mesh in normalised time);
    /// relative to the study file. `upright predict --guess` overrides it.
    #[serde(default)]
    pub file: Option<std::path::PathBuf>,
}

impl FirstGuess {
    /// Checks the fractions: each in (0, 1), increasing.
    pub fn check(&self) -> Result<(), String> {
        let mut last = 0.0;
        for (i, v) in self.via.iter().enumerate() {
            if !(v.at > last && v.at < 1.0) {
                return Err(format!(
                    "first_guess.via[{i}].at = {}: fractions must increase strictly within (0, 1)",
                    v.at
                ));
            }
            last = v.at;
        }
        Ok(())
    }
}

//! End postures found by the equilibrium method.

use super::value::Quantity;
use serde::Deserialize;
use std::collections::BTreeMap;
use upright_sim::{ContactSelection, Method};

/// Which end of the motion.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    /// The start (sitting, squatting).
    Initial,
    /// The end (standing).
    Final,
}

/// The two end postures.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Postures {
    /// Start posture.
    pub initial: PostureSpec,
    /// End posture.
    #[serde(rename = "final")]
    pub end: PostureSpec,
}

impl Postures {
    /// The posture of `phase`.
    pub fn get(&self, phase: Phase) -> &PostureSpec {
        match phase {
            Phase::Initial => &self.initial,
            Phase::Final => &self.end,
        }
    }
}

/// One posture: the contacts in play, the locked coordinates, optional start values of
/// free ones, and the method.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PostureSpec {
    /// Half-spaces, spheres or pairs in play (e.g. `["seat", "ground"]`).
    pub contacts: Vec<String>,
    /// Locked coordinates and their values.
    pub lock: BTreeMap<String, Quantity>,
    /// Start values of free coordinates.
    #[serde(default)]
    pub guess: BTreeMap<String, Quantity>,
    /// `free-fall`, `static` or `both` (default `free-fall`, the seed's method).
    #[serde(default)]
    pub method: Option<Method>,
}

fn si(map: &BTreeMap<String, Quantity>, what: &str) -> Result<Vec<(String, f64)>, String> {
    map.iter()
        .map(|(k, q)| q.si(&format!("{what}.{k}")).map(|v| (k.clone(), v)))
        .collect()
}

impl PostureSpec {
    /// Locks in SI units.
    pub fn locks(&self) -> Result<Vec<(String, f64)>, String> {
        si(&self.lock, "lock")
    }

    /// Guesses in SI units.
    pub fn guesses(&self) -> Result<Vec<(String, f64)>, String> {
        si(&self.guess, "guess")
    }

    /// The contacts in play.
    pub fn contact_selection(&self) -> ContactSelection {
        ContactSelection::Only(self.contacts.clone())
    }
}

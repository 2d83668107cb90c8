//! End postures found by the equilibrium method.

use serde::Deserialize;
use std::collections::BTreeMap;
use upright_problem::Quantity;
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

/// Solves `spec` on `model` by its equilibrium method (free fall by default) and returns
/// every generalised coordinate in model order, or a message naming what failed.
pub fn solve_posture(model: &upright_model::Model, spec: &PostureSpec) -> Result<Vec<f64>, String> {
    let method = spec.method.unwrap_or(Method::FreeFall);
    let report = upright_sim::equilibrium_model(
        model.clone(),
        &spec.locks()?,
        &spec.contact_selection(),
        method,
        &upright_sim::EquilibriumOptions {
            guess: spec.guesses()?,
            ..Default::default()
        },
        None,
        &mut |_| {},
    )
    .map_err(|e| e.to_string())?;
    let run = report
        .runs
        .first()
        .ok_or_else(|| "the equilibrium method returned no posture".to_string())?;
    model
        .dof_names()
        .iter()
        .map(|n| {
            run.coordinates
                .get(*n)
                .copied()
                .ok_or_else(|| format!("the equilibrium report has no coordinate `{n}`"))
        })
        .collect()
}

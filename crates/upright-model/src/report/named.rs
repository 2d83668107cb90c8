//! Inverse dynamics on states given by coordinate name (JSON in, JSON out).

use crate::dynamics::{center_of_mass, inverse_dynamics, ForceSet};
use crate::error::{ModelError, Result};
use crate::model::Model;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// A state by coordinate name (SI units, radians). Coordinates left out take their default
/// value and zero speed and acceleration. Coupled (dependent) coordinates cannot be given:
/// they follow their independent coordinate.
#[derive(Clone, Debug, Default, Deserialize, Serialize)]
pub struct NamedState {
    /// Values.
    #[serde(default)]
    pub q: BTreeMap<String, f64>,
    /// Speeds.
    #[serde(default)]
    pub u: BTreeMap<String, f64>,
    /// Accelerations.
    #[serde(default)]
    pub udot: BTreeMap<String, f64>,
}

/// Inverse dynamics of one state, by name.
#[derive(Clone, Debug, Serialize)]
pub struct NamedInverseDynamics {
    /// Generalised force (N or N·m) actuators must add on each generalised coordinate,
    /// given gravity and every passive and contact force (muscles excluded).
    pub generalized_forces: BTreeMap<String, f64>,
    /// Contact force on each sphere, by sphere name (N, ground).
    pub contact_forces: BTreeMap<String, [f64; 3]>,
    /// Whole-body centre of mass (m, ground).
    pub com_position: [f64; 3],
    /// Its velocity (m/s, ground).
    pub com_velocity: [f64; 3],
}

fn fill(
    model: &Model,
    given: &BTreeMap<String, f64>,
    base: Vec<f64>,
    what: &'static str,
) -> Result<Vec<f64>> {
    let mut v = base;
    for (name, &x) in given {
        let Some(c) = model.coordinate_index(name) else {
            return Err(ModelError::UnknownName {
                what,
                name: name.clone(),
                hint: "no coordinate of that name".into(),
            });
        };
        let Some(i) = model.dof_index(name) else {
            let ind = model
                .couplers
                .iter()
                .find(|cp| cp.dependent == c)
                .map(|cp| model.coordinates[cp.independent].name.clone());
            return Err(ModelError::UnknownName {
                what,
                name: name.clone(),
                hint: format!(
                    "it is coupled to '{}'; give that one",
                    ind.unwrap_or_default()
                ),
            });
        };
        if !x.is_finite() {
            return Err(ModelError::UnknownName {
                what,
                name: name.clone(),
                hint: format!("value {x} is not finite"),
            });
        }
        v[i] = x;
    }
    Ok(v)
}

/// Inverse dynamics of a state given by name.
pub fn inverse_dynamics_named(model: &Model, state: &NamedState) -> Result<NamedInverseDynamics> {
    let n = model.ndof();
    let q = fill(model, &state.q, model.default_q(), "coordinate value")?;
    let u = fill(model, &state.u, vec![0.0; n], "coordinate speed")?;
    let a = fill(model, &state.udot, vec![0.0; n], "coordinate acceleration")?;
    let id = inverse_dynamics(model, &q, &u, &a, None, ForceSet::default());
    let com = center_of_mass(model, &id.kinematics);
    Ok(NamedInverseDynamics {
        generalized_forces: model
            .dof_names()
            .into_iter()
            .map(String::from)
            .zip(id.generalized_forces)
            .collect(),
        contact_forces: model
            .contacts
            .iter()
            .zip(&id.contact.pairs)
            .map(|(c, f)| (model.spheres[c.sphere].name.clone(), f.total().to_array()))
            .collect(),
        com_position: com.position.to_array(),
        com_velocity: com.velocity.to_array(),
    })
}

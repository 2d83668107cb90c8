//! Parameters a study can be swept over, and setting one by name.

use super::Study;
use serde::Deserialize;
use std::collections::BTreeMap;
use upright_problem::constraint::coordinate_bounds::CoordinateBounds;
use upright_problem::{AnyConstraint, Quantity};

/// The sweep section: parameter name → the values of the members. Every listed parameter
/// must have the same number of values; member `i` takes the `i`-th of each.
#[derive(Debug, Clone, PartialEq, Deserialize, Default)]
#[serde(transparent)]
pub struct Sweep(pub BTreeMap<String, Vec<Quantity>>);

/// The names a sweep or `--set` accepts.
pub const PARAMETERS: &str = "prosthesis.stiffness, prosthesis.damping, task.duration, \
bounds.<coordinate>.min, bounds.<coordinate>.max, goals.<goal name>.weight";

impl Sweep {
    /// The members: for each, the (name, SI value) of every swept parameter, in order.
    pub fn members(&self) -> Result<Vec<Vec<(String, f64)>>, String> {
        let mut n = None;
        for (k, v) in &self.0 {
            match n {
                None => n = Some(v.len()),
                Some(m) if m != v.len() => {
                    return Err(format!("sweep: `{k}` has {} values but another parameter has {m}; give every swept parameter the same number of values", v.len()))
                }
                _ => {}
            }
        }
        let n = n.unwrap_or(0);
        (0..n)
            .map(|i| {
                self.0
                    .iter()
                    .map(|(k, v)| v[i].si(&format!("sweep.{k}[{i}]")).map(|x| (k.clone(), x)))
                    .collect()
            })
            .collect()
    }
}

impl Study {
    /// Sets the parameter `name` (see [`PARAMETERS`]) to `value` (SI units).
    pub fn set_parameter(&mut self, name: &str, value: f64) -> Result<(), String> {
        let parts: Vec<&str> = name.split('.').collect();
        match parts.as_slice() {
            ["prosthesis", field] => {
                let p = self.prosthesis.as_mut().ok_or_else(|| {
                    format!("parameter `{name}`: the study has no [prosthesis] section")
                })?;
                match *field {
                    "stiffness" => p.stiffness = value,
                    "damping" => p.damping = value,
                    _ => {
                        return Err(format!(
                            "unknown parameter `{name}`; accepted: {PARAMETERS}"
                        ))
                    }
                }
            }
            ["task", "duration"] => {
                self.task
                    .as_mut()
                    .ok_or_else(|| format!("parameter `{name}`: the study has no [task] section"))?
                    .duration = super::task::Duration::Fixed(value)
            }
            ["bounds", coordinate, side @ ("min" | "max")] => {
                let q = Some(Quantity::Number(value));
                let found = self.constraints.iter_mut().find_map(|c| match c {
                    AnyConstraint::CoordinateBounds(CoordinateBounds {
                        coordinate: n,
                        min,
                        max,
                    }) if n == coordinate => Some((min, max)),
                    _ => None,
                });
                match found {
                    Some((min, max)) => {
                        if *side == "min" {
                            *min = q
                        } else {
                            *max = q
                        }
                    }
                    None => {
                        self.constraints
                            .push(AnyConstraint::CoordinateBounds(CoordinateBounds {
                                coordinate: coordinate.to_string(),
                                min: if *side == "min" { q.clone() } else { None },
                                max: if *side == "max" { q } else { None },
                            }))
                    }
                }
            }
            ["goals", goal, "weight"] => {
                let g = self
                    .goals
                    .iter_mut()
                    .find(|g| g.name() == *goal)
                    .ok_or_else(|| format!("parameter `{name}`: the study has no goal `{goal}`"))?;
                *g.weight_mut() = value;
            }
            _ => {
                return Err(format!(
                    "unknown parameter `{name}`; accepted: {PARAMETERS}"
                ))
            }
        }
        Ok(())
    }
}

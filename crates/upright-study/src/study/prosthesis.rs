//! A passive prosthetic joint: the spring-damper of a `SpringGeneralizedForce` in the
//! model, with stiffness and damping set by the study.

use serde::Deserialize;
use upright_model::Model;

/// The prosthesis section.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Prosthesis {
    /// Name of the model's `SpringGeneralizedForce` (default: the model's only one).
    pub force: Option<String>,
    /// Stiffness k (N·m/rad): moment -k θ.
    pub stiffness: f64,
    /// Damping b (N·m·s/rad): moment -b ω.
    pub damping: f64,
}

impl Prosthesis {
    /// Sets the spring's stiffness and damping in `model`, or says what is wrong.
    pub fn apply(&self, model: &mut Model) -> Result<(), String> {
        if !(self.stiffness.is_finite() && self.stiffness >= 0.0) {
            return Err(format!(
                "`prosthesis.stiffness` = {} must be finite and >= 0 (N·m/rad)",
                self.stiffness
            ));
        }
        if !(self.damping.is_finite() && self.damping >= 0.0) {
            return Err(format!(
                "`prosthesis.damping` = {} must be finite and >= 0 (N·m·s/rad)",
                self.damping
            ));
        }
        let names: Vec<String> = model.springs.iter().map(|s| s.name.clone()).collect();
        let index = match &self.force {
            Some(n) => model.springs.iter().position(|s| &s.name == n).ok_or_else(|| {
                format!("`prosthesis.force` = \"{n}\": model `{}` has no SpringGeneralizedForce of that name; it has: {}", model.name, names.join(", "))
            })?,
            None if model.springs.len() == 1 => 0,
            None => {
                return Err(format!(
                    "`prosthesis`: model `{}` has {} SpringGeneralizedForce elements ({}); name one with `force = \"...\"`",
                    model.name,
                    names.len(),
                    names.join(", ")
                ))
            }
        };
        model.springs[index].stiffness = self.stiffness;
        model.springs[index].viscosity = self.damping;
        Ok(())
    }
}

//! The `[muscles]` section: which muscle model a muscle-driven prediction uses and the
//! changes a study makes to the model's muscles (as Moco's examples do in code).

use serde::Deserialize;
use upright_model::muscle::{DeGrooteFregly, TendonDynamicsMode};
use upright_model::Model;

/// Tendon model for every muscle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TendonChoice {
    /// Rigid (inextensible) tendons.
    Rigid,
    /// Compliant tendons in implicit form (normalised tendon force a state, its
    /// derivative a control, fibre-tendon equilibrium a path constraint).
    Implicit,
}

/// The muscles section; `convert` is needed for models that ship Millard or Thelen
/// muscles.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MuscleSpec {
    /// Convert `Millard2012EquilibriumMuscle` and `Thelen2003Muscle` to De Groote-Fregly
    /// 2016 as Moco's `replaceMuscles` does (default false: such muscles are an error).
    #[serde(default)]
    pub convert: bool,
    /// Factor on every muscle's `max_isometric_force` (default 1).
    #[serde(default = "one")]
    pub max_isometric_force_scale: f64,
    /// `active_force_width_scale` of every muscle (default: as the model has it).
    pub active_force_width_scale: Option<f64>,
    /// Tendon model of every muscle.
    pub tendon: TendonChoice,
    /// Muscles whose passive fibre force is ignored.
    #[serde(default)]
    pub ignore_passive_fiber_force: Vec<String>,
    /// Lower excitation (and activation) bound of every muscle (default: the model's
    /// `min_control`).
    pub min_control: Option<f64>,
    /// Upper excitation (and activation) bound of every muscle (default: the model's
    /// `max_control`).
    pub max_control: Option<f64>,
    /// `activation_dynamics_smoothing` of every muscle (default: the model's; 0.1 for
    /// converted muscles, as opensim-core).
    pub activation_dynamics_smoothing: Option<f64>,
}

fn one() -> f64 {
    1.0
}

impl MuscleSpec {
    /// Every muscle's De Groote-Fregly properties with this section's changes, in model
    /// order; messages name the key and what is accepted.
    pub fn apply(&self, model: &Model) -> Result<Vec<DeGrooteFregly>, String> {
        let s = self.max_isometric_force_scale;
        if !(s.is_finite() && s > 0.0) {
            return Err(format!(
                "`muscles.max_isometric_force_scale` = {s}: accepted a finite number greater than 0"
            ));
        }
        if model.muscles.is_empty() {
            return Err(format!("[muscles]: model `{}` has no muscles", model.name));
        }
        let names: Vec<&str> = model.muscles.iter().map(|m| m.name.as_str()).collect();
        for n in &self.ignore_passive_fiber_force {
            if !names.contains(&n.as_str()) {
                return Err(format!(
                    "`muscles.ignore_passive_fiber_force`: model `{}` has no muscle `{n}`; accepted: {}",
                    model.name,
                    names.join(", ")
                ));
            }
        }
        let mut out = Vec::with_capacity(model.muscles.len());
        for m in &model.muscles {
            let mut p = m
                .de_groote_fregly(self.convert)
                .map_err(|e| format!("`muscles.convert` = false: {e}; set `convert = true` to convert it as Moco's replaceMuscles does"))?
                .clone();
            p.max_isometric_force *= s;
            if let Some(w) = self.active_force_width_scale {
                p.active_force_width_scale = w;
            }
            match self.tendon {
                TendonChoice::Rigid => p.ignore_tendon_compliance = true,
                TendonChoice::Implicit => {
                    p.ignore_tendon_compliance = false;
                    p.tendon_compliance_dynamics_mode = TendonDynamicsMode::Implicit;
                }
            }
            p.ignore_activation_dynamics = false;
            if self.ignore_passive_fiber_force.contains(&m.name) {
                p.ignore_passive_fiber_force = true;
            }
            if let Some(v) = self.min_control {
                p.min_control = v;
            }
            if let Some(v) = self.max_control {
                p.max_control = v;
            }
            if let Some(v) = self.activation_dynamics_smoothing {
                p.activation_dynamics_smoothing = v;
            }
            p.validate().map_err(|e| {
                let key = match e.property {
                    "active_force_width_scale" => "`muscles.active_force_width_scale`".to_string(),
                    "min_control" => "`muscles.min_control`".to_string(),
                    "max_control" => "`muscles.max_control`".to_string(),
                    "activation_dynamics_smoothing" => {
                        "`muscles.activation_dynamics_smoothing`".to_string()
                    }
                    "max_isometric_force" => "`muscles.max_isometric_force_scale`".to_string(),
                    other => format!("muscle property <{other}>"),
                };
                format!(
                    "{key}: muscle `{}` gets {} = {}: accepted {}",
                    m.name, e.property, e.value, e.accepted
                )
            })?;
            if !(p.min_control.is_finite() && p.max_control.is_finite()) {
                return Err(format!(
                    "muscle `{}` has excitation bounds [{}, {}]; set `muscles.min_control` and `muscles.max_control` (finite, e.g. 0 and 1)",
                    m.name, p.min_control, p.max_control
                ));
            }
            out.push(p);
        }
        Ok(out)
    }
}

//! Constraints beyond the end postures and zero end speeds: contact-force bounds on
//! named spheres, coordinate bounds overriding the model's ranges, and the end conditions
//! of a muscle-driven motion between static postures (the seed's section 5.2.5):
//! normalised tendon forces from the static-posture problem, activations at rest.

use super::value::Quantity;
use serde::Deserialize;

/// One constraint.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(tag = "type", rename_all = "kebab-case", deny_unknown_fields)]
pub enum Constraint {
    /// Vertical (ground y) force on each named sphere within `[min, max]` N over the whole
    /// motion.
    ContactForce {
        /// Sphere names.
        spheres: Vec<String>,
        /// Lower bound (N).
        min: f64,
        /// Upper bound (N).
        max: f64,
    },
    /// Path bounds on one coordinate replacing the model's range (either side may be left
    /// as the model has it).
    CoordinateBounds {
        /// Coordinate name.
        coordinate: String,
        /// Lower bound (rad or m, or `"<n>deg"`).
        min: Option<Quantity>,
        /// Upper bound (rad or m, or `"<n>deg"`).
        max: Option<Quantity>,
    },
    /// Every compliant muscle's normalised tendon force at the named end(s) equal to the
    /// static-posture problem's (the seed's eq. 5.7: least Σ a² holding the end posture
    /// still). Needs implicit compliant tendons.
    StaticTendonForces {
        /// `start`, `end` or `both`.
        at: Ends,
    },
    /// Zero activation derivative at the named end(s): every muscle's excitation equals
    /// its activation there, so the motion starts (or ends) from settled muscles.
    ActivationRest {
        /// `start`, `end` or `both`.
        at: Ends,
    },
}

/// Which end(s) of the motion a constraint applies to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Ends {
    /// The initial time.
    Start,
    /// The final time.
    End,
    /// Both.
    Both,
}

impl Ends {
    /// Whether the start is included.
    pub fn start(self) -> bool {
        matches!(self, Ends::Start | Ends::Both)
    }

    /// Whether the end is included.
    pub fn end(self) -> bool {
        matches!(self, Ends::End | Ends::Both)
    }
}

impl Constraint {
    /// Checks values, naming the first one out of range.
    pub fn check(&self, index: usize) -> Result<(), String> {
        match self {
            Constraint::ContactForce { spheres, min, max } => {
                if spheres.is_empty() {
                    return Err(format!("constraints[{index}] (contact-force): `spheres` is empty; name at least one sphere"));
                }
                if !(min.is_finite() && max.is_finite() && min <= max) {
                    return Err(format!("constraints[{index}] (contact-force): need finite min <= max, got min {min}, max {max}"));
                }
                Ok(())
            }
            Constraint::CoordinateBounds {
                coordinate,
                min,
                max,
            } => {
                let lo = min
                    .as_ref()
                    .map(|q| q.si(&format!("constraints[{index}].min")))
                    .transpose()?;
                let hi = max
                    .as_ref()
                    .map(|q| q.si(&format!("constraints[{index}].max")))
                    .transpose()?;
                if let (Some(a), Some(b)) = (lo, hi) {
                    if a > b {
                        return Err(format!("constraints[{index}] (coordinate-bounds on `{coordinate}`): min {a} > max {b}"));
                    }
                }
                Ok(())
            }
            Constraint::StaticTendonForces { .. } | Constraint::ActivationRest { .. } => Ok(()),
        }
    }

    /// The type as written in a study file.
    pub fn type_name(&self) -> &'static str {
        match self {
            Constraint::ContactForce { .. } => "contact-force",
            Constraint::CoordinateBounds { .. } => "coordinate-bounds",
            Constraint::StaticTendonForces { .. } => "static-tendon-forces",
            Constraint::ActivationRest { .. } => "activation-rest",
        }
    }
}

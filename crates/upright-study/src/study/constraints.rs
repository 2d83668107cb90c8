//! Constraints beyond the end postures and zero end speeds: contact-force bounds on
//! named spheres, coordinate bounds overriding the model's ranges.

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
        }
    }
}

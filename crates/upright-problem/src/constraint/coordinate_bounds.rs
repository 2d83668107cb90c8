//! Path bounds on one coordinate replacing the model's range (either side may be left
//! as it is).

use super::{Constraint, Requests};
use crate::Quantity;
use serde::Deserialize;
use upright_model::Model;
use upright_ocp::Bounds;

/// The study file's `coordinate-bounds` constraint.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CoordinateBounds {
    /// Coordinate name.
    pub coordinate: String,
    /// Lower bound (rad or m, or `"<n>deg"`).
    pub min: Option<Quantity>,
    /// Upper bound (rad or m, or `"<n>deg"`).
    pub max: Option<Quantity>,
}

impl Constraint for CoordinateBounds {
    const TYPE: &'static str = "coordinate-bounds";

    fn check(&self) -> Result<(), String> {
        let lo = self.min.as_ref().map(|q| q.si("min")).transpose()?;
        let hi = self.max.as_ref().map(|q| q.si("max")).transpose()?;
        if let (Some(a), Some(b)) = (lo, hi) {
            if a > b {
                return Err(format!("on `{}`: min {a} > max {b}", self.coordinate));
            }
        }
        Ok(())
    }

    /// Each side given replaces the coordinate's bound so far.
    fn apply(&self, model: &Model, requests: &mut Requests) -> Result<(), String> {
        let name = &self.coordinate;
        let d = model.dof_index(name).ok_or_else(|| {
            format!(
                "model `{}` has no coordinate `{name}`; it has: {}",
                model.name,
                model.dof_names().join(", ")
            )
        })?;
        let b = requests.coordinate_bounds[d];
        let lo = self.min.as_ref().map(|q| q.si("min")).transpose()?;
        let hi = self.max.as_ref().map(|q| q.si("max")).transpose()?;
        requests.coordinate_bounds[d] = Bounds::new(lo.unwrap_or(b.lower), hi.unwrap_or(b.upper));
        Ok(())
    }
}

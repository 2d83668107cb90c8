//! `∫ Σ_i u̇_i² dt` over the generalised accelerations of every coordinate.

use super::{sum_of_squares, weight_and_scale, Goal, GoalPoint};
use serde::Deserialize;
use upright_scalar::Scalar;

/// The study file's `squared-accelerations` goal.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SquaredAccelerations {
    /// Weight of the goal.
    pub weight: f64,
    /// Scale factor (default 1; the seed's eq. 5.6 uses 1e-2).
    #[serde(default = "super::one")]
    pub scale: f64,
}

impl Goal for SquaredAccelerations {
    const NAME: &'static str = "squared_accelerations";
    type Bound = ();

    weight_and_scale!();

    fn integrand<S: Scalar>(&self, _: &(), p: &GoalPoint<'_, S>) -> S {
        sum_of_squares(p.accelerations)
    }
}

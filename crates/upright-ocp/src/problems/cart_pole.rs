//! Cart-pole swing-up as in Kelly's trajectory-optimisation tutorial.
//!
//! Cart mass `m1`, pole mass `m2`, pole length `l`; `q = (x, θ)` with θ = 0 hanging down.
//! Move from rest at (0, 0) to rest at (1, π) in `T` = 2 s with |u| <= `u_max`, |x| <= 2,
//! minimising ∫ u² dt.

use crate::{Bounds, OcpFunctions, OcpSpec, Point, Scalar, Trajectory};
use std::f64::consts::PI;

/// Physical constants of the cart-pole.
#[derive(Debug, Clone, Copy)]
pub struct CartPole {
    /// Cart mass (kg).
    pub m1: f64,
    /// Pole mass (kg).
    pub m2: f64,
    /// Pole length (m).
    pub l: f64,
    /// Gravity (m/s²).
    pub g: f64,
}

impl Default for CartPole {
    fn default() -> Self {
        Self {
            m1: 1.0,
            m2: 0.3,
            l: 0.5,
            g: 9.81,
        }
    }
}

/// Duration of the swing-up (s).
pub const DURATION: f64 = 2.0;

/// Travel of the cart (m).
pub const DISTANCE: f64 = 1.0;

impl CartPole {
    /// Accelerations `(ẍ, θ̈)` of the cart and pole under the force `u`.
    pub fn accelerations<S: Scalar>(&self, theta: S, omega: S, u: S) -> (S, S) {
        let (s, c) = (theta.sin(), theta.cos());
        let denom = S::cst(self.m1) + (S::cst(1.0) - c * c) * self.m2;
        let xdd = (s * omega * omega * (self.l * self.m2) + u + c * s * (self.m2 * self.g)) / denom;
        let tdd = -(c * s * omega * omega * (self.l * self.m2)
            + u * c
            + s * ((self.m1 + self.m2) * self.g))
            / (denom * self.l);
        (xdd, tdd)
    }
}

impl OcpFunctions for CartPole {
    fn dynamics<S: Scalar>(&self, p: &Point<'_, S>, xdot: &mut [S]) {
        let (xdd, tdd) = self.accelerations(p.x[1], p.x[3], p.u[0]);
        xdot[0] = p.x[2];
        xdot[1] = p.x[3];
        xdot[2] = xdd;
        xdot[3] = tdd;
    }

    fn integrands<S: Scalar>(&self, p: &Point<'_, S>, out: &mut [S]) {
        out[0] = p.u[0] * p.u[0];
    }
}

/// The problem description with force bound `u_max` (N).
pub fn spec(u_max: f64) -> OcpSpec {
    OcpSpec::new(0.0, DURATION)
        .state("x", Bounds::symmetric(2.0))
        .initial(Bounds::fixed(0.0))
        .r#final(Bounds::fixed(DISTANCE))
        .state("theta", Bounds::free())
        .initial(Bounds::fixed(0.0))
        .r#final(Bounds::fixed(PI))
        .state("x_speed", Bounds::free())
        .initial(Bounds::fixed(0.0))
        .r#final(Bounds::fixed(0.0))
        .state("theta_speed", Bounds::free())
        .initial(Bounds::fixed(0.0))
        .r#final(Bounds::fixed(0.0))
        .control("force", Bounds::symmetric(u_max))
        .integral_cost("force_squared", 1.0)
}

/// The tutorial's guess: states linear from start to end, control zero.
pub fn guess() -> Trajectory {
    Trajectory::linear(
        0.0,
        DURATION,
        &[0.0, 0.0, 0.0, 0.0],
        &[DISTANCE, PI, 0.0, 0.0],
        &[0.0],
        &[],
    )
}

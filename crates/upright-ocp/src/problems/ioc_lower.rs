//! The lower level of the seed's inverse-optimal-control test problem (its eq. 5.4).
//!
//! ```text
//! min ∫_0^6 (w1 x1² + w2 x2² + w3 x3² + w4 u²) dt,  x' = (cos x3, sin x3, u),  x(0) = (3, 2, 1)
//! ```
//! with the final state free. Each of the four squares is its own named cost term, so the
//! weights can be changed between solves (as the upper level of a bilevel loop does).

use crate::{Bounds, OcpFunctions, OcpSpec, Point, Scalar, Trajectory};

/// Names of the four cost terms, in order.
pub const TERMS: [&str; 4] = ["x1_squared", "x2_squared", "x3_squared", "u_squared"];

/// The weights the seed uses to generate its ground truth.
pub const TRUE_WEIGHTS: [f64; 4] = [0.1, 0.2, 0.3, 0.4];

/// Initial state.
pub const X0: [f64; 3] = [3.0, 2.0, 1.0];

/// Final time (s).
pub const T_FINAL: f64 = 6.0;

/// The functions of the problem.
#[derive(Debug, Clone, Copy, Default)]
pub struct IocLower;

impl OcpFunctions for IocLower {
    fn dynamics<S: Scalar>(&self, p: &Point<'_, S>, xdot: &mut [S]) {
        xdot[0] = p.x[2].cos();
        xdot[1] = p.x[2].sin();
        xdot[2] = p.u[0];
    }

    fn integrands<S: Scalar>(&self, p: &Point<'_, S>, out: &mut [S]) {
        out[0] = p.x[0] * p.x[0];
        out[1] = p.x[1] * p.x[1];
        out[2] = p.x[2] * p.x[2];
        out[3] = p.u[0] * p.u[0];
    }
}

/// The problem description with weights `w`.
pub fn spec(w: [f64; 4]) -> OcpSpec {
    let mut s = OcpSpec::new(0.0, T_FINAL)
        .state("x1", Bounds::free())
        .initial(Bounds::fixed(X0[0]))
        .state("x2", Bounds::free())
        .initial(Bounds::fixed(X0[1]))
        .state("x3", Bounds::free())
        .initial(Bounds::fixed(X0[2]))
        .control("u", Bounds::free());
    for (name, wi) in TERMS.iter().zip(w) {
        s = s.integral_cost(name, wi);
    }
    s
}

/// The seed's initial guess: the states at `x(0)` everywhere, control zero.
pub fn guess() -> Trajectory {
    Trajectory::constant(0.0, T_FINAL, &X0, &[0.0], &[])
}

//! The functions of an optimal control problem, written once over the scalar type.

use upright_scalar::Scalar;

/// The values at one point of the trajectory that every path function sees.
#[derive(Debug, Clone, Copy)]
pub struct Point<'a, S> {
    /// Time (s).
    pub t: S,
    /// States, in [`crate::OcpSpec::states`] order.
    pub x: &'a [S],
    /// Controls, in [`crate::OcpSpec::controls`] order.
    pub u: &'a [S],
    /// Static parameters.
    pub p: &'a [S],
}

/// The values the endpoint functions see.
#[derive(Debug, Clone, Copy)]
pub struct Endpoints<'a, S> {
    /// Initial time.
    pub t0: S,
    /// Final time.
    pub tf: S,
    /// States at the initial time.
    pub x0: &'a [S],
    /// States at the final time.
    pub xf: &'a [S],
    /// Controls at the initial time.
    pub u0: &'a [S],
    /// Controls at the final time.
    pub uf: &'a [S],
    /// Static parameters.
    pub p: &'a [S],
}

/// The functions of a problem. Each is generic over [`Scalar`], so the same code is evaluated
/// in `f64` for values and in dual numbers for exact Jacobians and Hessians.
///
/// Every output slice arrives zeroed and has exactly the length the [`crate::OcpSpec`]
/// declares (states, path constraints, integral costs, ...). A function must not branch on
/// derivative parts; branching on values (`x.value() > 0.0`) is allowed but makes the function
/// non-smooth there.
pub trait OcpFunctions: Sync {
    /// The state derivative `x' = f(t, x, u, p)`.
    fn dynamics<S: Scalar>(&self, point: &Point<'_, S>, xdot: &mut [S]);

    /// Path constraint values `c(t, x, u, p)`, bounded by the spec.
    fn path_constraints<S: Scalar>(&self, _point: &Point<'_, S>, _out: &mut [S]) {}

    /// Integrands `L_j(t, x, u, p)` of the integral cost terms (unweighted).
    fn integrands<S: Scalar>(&self, _point: &Point<'_, S>, _out: &mut [S]) {}

    /// Endpoint cost terms `M_m` (unweighted).
    fn endpoint_costs<S: Scalar>(&self, _ends: &Endpoints<'_, S>, _out: &mut [S]) {}

    /// Endpoint constraint values `e`, bounded by the spec.
    fn endpoint_constraints<S: Scalar>(&self, _ends: &Endpoints<'_, S>, _out: &mut [S]) {}
}

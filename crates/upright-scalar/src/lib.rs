//! The one scalar trait upright's physics and problem functions are written over.
//!
//! Every function of a model or an optimal control problem is written once, generic over
//! [`Scalar`]. Simulation evaluates it in `f64`; the optimal-control layer evaluates the same
//! code in forward-mode dual numbers ([`num_dual`]), or on a recording scalar of its own that
//! implements [`DualNum`] too, to obtain exact first and second derivatives. No derivative
//! is ever written by hand.
//!
//! Must not know: anything else (no physics, no problems).
#![warn(missing_docs)]

pub use num_dual;
pub use num_dual::DualNum;

/// A real number, or a dual number carrying derivatives with respect to some inputs.
///
/// Implemented for `f64`, for every `Copy` dual type of `num-dual` over `f64`
/// (`DualSVec64<N>`, `HyperDualSVec64<M, N>`, `Dual64`, ...) and for any other
/// `DualNum<f64>` type that is `Copy + Send + Sync` (such as the optimal-control layer's
/// tape-recording scalar).
pub trait Scalar: DualNum<Primitive = f64> + Copy + Send + Sync + 'static {
    /// The real part (the value without derivatives).
    #[inline]
    fn value(&self) -> f64 {
        self.re()
    }

    /// A constant: the value `v` with zero derivatives.
    #[inline]
    fn cst(v: f64) -> Self {
        Self::from(v)
    }
}

impl<T> Scalar for T where T: DualNum<Primitive = f64> + Copy + Send + Sync + 'static {}

#[cfg(test)]
mod tests {
    use super::*;
    use num_dual::DualSVec64;

    fn cube<S: Scalar>(x: S) -> S {
        x * x * x + S::cst(2.0)
    }

    #[test]
    fn same_code_in_f64_and_duals() {
        assert_eq!(cube(3.0_f64), 29.0);
        let x = DualSVec64::<1>::from_re(3.0).derivative(0);
        let y = cube(x);
        assert_eq!(y.value(), 29.0);
        let d = y.eps.0.map(|m| m[0]).unwrap_or(0.0);
        assert_eq!(d, 27.0);
    }
}

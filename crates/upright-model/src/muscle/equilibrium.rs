//! Fibre-tendon equilibrium of a compliant tendon: the normalised tendon force at which
//! the implicit residual vanishes with the tendon force not changing, as opensim-core's
//! `computeInitialFiberEquilibrium` finds it (initial states, static postures).

use super::curves::{MAX_NORMALIZED_TENDON_FORCE, MIN_NORMALIZED_TENDON_FORCE};
use super::DeGrooteFregly;

impl DeGrooteFregly {
    /// The normalised tendon force in [0, 5] at which the tendon force equals the fibre
    /// force along the tendon, for muscle-tendon `length` (m), `lengthening_speed` (m/s)
    /// and `activation`, with a zero derivative of the tendon force (so the fibre takes
    /// all of the lengthening speed). The tendon is treated as compliant whatever
    /// `ignore_tendon_compliance` says.
    ///
    /// Found by bisection to the last bit; `None` when the residual has the same sign
    /// at both ends of [0, 5] (no equilibrium there) or is not finite.
    pub fn equilibrium_normalized_tendon_force(
        &self,
        length: f64,
        lengthening_speed: f64,
        activation: f64,
    ) -> Option<f64> {
        let r = |f: f64| {
            self.implicit_tendon(length, lengthening_speed, activation, f, 0.0)
                .equilibrium_residual
        };
        let (mut lo, mut hi) = (MIN_NORMALIZED_TENDON_FORCE, MAX_NORMALIZED_TENDON_FORCE);
        let (r_lo, r_hi) = (r(lo), r(hi));
        if !(r_lo.is_finite() && r_hi.is_finite()) || r_lo * r_hi > 0.0 {
            return None;
        }
        if r_lo == 0.0 {
            return Some(lo);
        }
        let rising = r_lo < 0.0;
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                break;
            }
            let rm = r(mid);
            if !rm.is_finite() {
                return None;
            }
            if rm == 0.0 {
                return Some(mid);
            }
            if (rm < 0.0) == rising {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        Some(0.5 * (lo + hi))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn equilibrium_zeroes_the_residual() {
        let m = DeGrooteFregly {
            pennation_angle_at_optimal: 0.2,
            ..DeGrooteFregly::default()
        };
        let (l, v, a) = (0.31, 0.05, 0.4);
        let f = m
            .equilibrium_normalized_tendon_force(l, v, a)
            .expect("bracketed");
        assert!((0.0..=5.0).contains(&f));
        let o = m.implicit_tendon(l, v, a, f, 0.0);
        assert!(
            o.equilibrium_residual.abs() < 1e-12,
            "{}",
            o.equilibrium_residual
        );
        // Too short for any fibre force: the tendon would have to push.
        assert_eq!(m.equilibrium_normalized_tendon_force(0.05, 0.0, 0.4), None);
    }
}

//! `CoordinateLimitForce`: stiff, damped springs that switch on beyond a coordinate's
//! limits, through a smooth quintic step over a transition band.

use upright_scalar::Scalar;

/// A limit force, in SI units (OpenSim writes the limits, transition and stiffness of
/// rotational coordinates per degree; the reader converts).
#[derive(Clone, Debug, PartialEq)]
pub struct CoordinateLimitForce {
    /// Name in the file.
    pub name: String,
    /// Index of the coordinate.
    pub coordinate: usize,
    /// Upper limit (rad or m).
    pub upper_limit: f64,
    /// Stiffness beyond the upper limit (N·m/rad or N/m).
    pub upper_stiffness: f64,
    /// Lower limit (rad or m).
    pub lower_limit: f64,
    /// Stiffness beyond the lower limit.
    pub lower_stiffness: f64,
    /// Damping while beyond a limit (N·m·s/rad or N·s/m).
    pub damping: f64,
    /// Width of the band over which stiffness ramps up (rad or m).
    pub transition: f64,
}

/// Smooth step from 0 (x ≤ 0) to 1 (x ≥ 1): `x³ (10 - 15x + 6x²)`.
fn step01<S: Scalar>(x: S) -> S {
    if x.value() <= 0.0 {
        S::zero()
    } else if x.value() >= 1.0 {
        S::one()
    } else {
        x * x * x * (x * (x * 6.0 - 15.0) + 10.0)
    }
}

impl CoordinateLimitForce {
    /// Generalised force at value `q` and speed `qd`.
    pub fn force<S: Scalar>(&self, q: S, qd: S) -> S {
        let up = step01((q - self.upper_limit) * (1.0 / self.transition));
        let low =
            S::one() - step01((q - (self.lower_limit - self.transition)) * (1.0 / self.transition));
        let f_up = -up * self.upper_stiffness * (q - self.upper_limit);
        let f_low = low * self.lower_stiffness * (-q + self.lower_limit);
        let f_damp = -(up + low) * qd * self.damping;
        f_up + f_low + f_damp
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lf() -> CoordinateLimitForce {
        CoordinateLimitForce {
            name: "l".into(),
            coordinate: 0,
            upper_limit: 1.0,
            upper_stiffness: 10.0,
            lower_limit: -1.0,
            lower_stiffness: 20.0,
            damping: 0.5,
            transition: 0.1,
        }
    }

    #[test]
    fn zero_inside_full_outside() {
        let l = lf();
        assert_eq!(l.force(0.0_f64, 3.0), 0.0);
        // Fully beyond the upper limit.
        assert!((l.force(1.5_f64, 2.0) - (-10.0 * 0.5 - 0.5 * 2.0)).abs() < 1e-12);
        // Fully beyond the lower limit.
        assert!((l.force(-1.5_f64, 0.0) - 20.0 * 0.5).abs() < 1e-12);
        // Half way through the transition band the step is 1/2.
        assert!((l.force(1.05_f64, 0.0) - (-0.5 * 10.0 * 0.05)).abs() < 1e-12);
    }
}

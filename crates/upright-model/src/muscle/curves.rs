//! The De Groote-Fregly 2016 curves, as opensim-core 4.6 defines them (its modified
//! constants: the active force-length curve passes through (1, 1), the force-velocity
//! curve through (-1, 0) and (0, 1), the tendon curve through (1, 0)).
//!
//! Every curve is a plain function of normalised quantities, generic over the scalar.

use upright_scalar::Scalar;

/// Shortest normalised fibre length the model is meant for.
pub const MIN_NORMALIZED_FIBER_LENGTH: f64 = 0.2;
/// Longest normalised fibre length the model is meant for.
pub const MAX_NORMALIZED_FIBER_LENGTH: f64 = 1.8;
/// Lower bound of the normalised tendon force state.
pub const MIN_NORMALIZED_TENDON_FORCE: f64 = 0.0;
/// Upper bound of the normalised tendon force state.
pub const MAX_NORMALIZED_TENDON_FORCE: f64 = 5.0;

/// Active force-length Gaussians `(b1, b2, b3, b4)`: `b1 exp(-(x - b2)² / (2 (b3 + b4 x)²))`.
const ACTIVE: [[f64; 4]; 3] = [
    [
        0.815_067_113_424_354_2,
        1.055_033_428_970_575,
        0.162_384_573_599_574,
        0.063_303_448_465_465,
    ],
    [
        0.433_004_984_392_647,
        0.716_775_413_397_760,
        -0.029_947_116_970_696,
        0.200_356_847_296_188,
    ],
    [0.1, 1.0, 0.353_553_390_593_274, 0.0],
];

/// Force-velocity constants `d1..d4`.
const D1: f64 = -0.321_134_612_798_980_8;
const D2: f64 = -8.149;
const D3: f64 = -0.374;
const D4: f64 = 0.882_532_773_324_991_2;

/// Passive force-length exponential shape factor.
const K_PE: f64 = 4.0;

/// Tendon curve constants: `c1 exp(kT (lT - c2)) - c3`.
const C1: f64 = 0.2;
const C2: f64 = 1.0;
const C3: f64 = 0.2;

/// Active force-length multiplier at normalised fibre length `l`; `width_scale` ≥ 1
/// widens the curve about its peak at 1 (`active_force_width_scale`).
pub fn active_force_length<S: Scalar>(l: S, width_scale: f64) -> S {
    let x = (l - 1.0) / width_scale + 1.0;
    let mut sum = S::zero();
    for [b1, b2, b3, b4] in ACTIVE {
        let d = x - b2;
        let w = x * b4 + b3;
        sum += (-(d * d) / (w * w * 2.0)).exp() * b1;
    }
    sum
}

/// Passive fibre force-length multiplier at normalised fibre length `l`, for the fibre
/// strain `e0` at one normalised force (`passive_fiber_strain_at_one_norm_force`). Zero at
/// the shortest normalised fibre length, one at `1 + e0`.
pub fn passive_force_length<S: Scalar>(l: S, e0: f64) -> S {
    let offset = (K_PE * (MIN_NORMALIZED_FIBER_LENGTH - 1.0) / e0).exp();
    let denom = K_PE.exp() - offset;
    (((l - 1.0) * (K_PE / e0)).exp() - offset) / denom
}

/// Force-velocity multiplier at normalised fibre velocity `v` (fibre velocity over
/// `max_contraction_velocity × optimal_fiber_length`; negative shortening).
pub fn force_velocity<S: Scalar>(v: S) -> S {
    let t = v * D2 + D3;
    (t + (t * t + 1.0).sqrt()).ln() * D1 + D4
}

/// The normalised fibre velocity at which [`force_velocity`] equals `f`.
pub fn force_velocity_inverse<S: Scalar>(f: S) -> S {
    (((f - D4) / D1).sinh() - D3) / D2
}

/// The tendon stiffness constant kT for the tendon strain at one normalised force
/// (`tendon_strain_at_one_norm_force`), so that the tendon curve passes through
/// `(1 + strain, 1)`.
pub fn tendon_stiffness_constant(strain_at_one_norm_force: f64) -> f64 {
    ((1.0 + C3) / C1).ln() / (1.0 + strain_at_one_norm_force - C2)
}

/// Normalised tendon force at normalised tendon length `l` (tendon length over slack
/// length), for the stiffness constant `kt` of [`tendon_stiffness_constant`].
pub fn tendon_force_length<S: Scalar>(l: S, kt: f64) -> S {
    ((l - C2) * kt).exp() * C1 - C3
}

/// Slope of [`tendon_force_length`] with respect to normalised tendon length.
pub fn tendon_force_length_slope<S: Scalar>(l: S, kt: f64) -> S {
    ((l - C2) * kt).exp() * (C1 * kt)
}

/// The normalised tendon length at which [`tendon_force_length`] equals `f` (> -0.2).
pub fn tendon_force_length_inverse<S: Scalar>(f: S, kt: f64) -> S {
    ((f + C3) / C1).ln() / kt + C2
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn curves_pass_through_their_key_points() {
        assert!((active_force_length(1.0_f64, 1.0) - 1.0).abs() < 1e-12);
        assert!((active_force_length(1.0_f64, 1.5) - 1.0).abs() < 1e-12);
        // Wider with a larger scale away from the peak.
        assert!(active_force_length(0.6_f64, 1.5) > active_force_length(0.6_f64, 1.0));
        assert!((force_velocity(0.0_f64) - 1.0).abs() < 1e-12);
        assert!(force_velocity(-1.0_f64).abs() < 1e-12);
        assert!(passive_force_length(MIN_NORMALIZED_FIBER_LENGTH, 0.6).abs() < 1e-15);
        assert!((passive_force_length(1.6_f64, 0.6) - 1.0).abs() < 1e-12);
        let kt = tendon_stiffness_constant(0.049);
        assert!((kt - 6.0_f64.ln() / 0.049).abs() < 1e-12);
        assert!(tendon_force_length(1.0_f64, kt).abs() < 1e-15);
        assert!((tendon_force_length(1.049_f64, kt) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn inverses_invert() {
        let kt = tendon_stiffness_constant(0.049);
        for k in 0..20 {
            let v = -1.0 + 0.1 * f64::from(k);
            let back = force_velocity_inverse(force_velocity(v));
            assert!((back - v).abs() < 1e-12, "{v} -> {back}");
            let f = 0.25 * f64::from(k);
            let back = tendon_force_length(tendon_force_length_inverse(f, kt), kt);
            assert!((back - f).abs() < 1e-12, "{f} -> {back}");
        }
    }

    #[test]
    fn tendon_slope_is_the_derivative() {
        let kt = tendon_stiffness_constant(0.049);
        let (l, h) = (1.03_f64, 1e-6);
        let fd = (tendon_force_length(l + h, kt) - tendon_force_length(l - h, kt)) / (2.0 * h);
        let slope = tendon_force_length_slope(l, kt);
        assert!((fd - slope).abs() < 1e-6 * slope, "{fd} vs {slope}");
    }
}

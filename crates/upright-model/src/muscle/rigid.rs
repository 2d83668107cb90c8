//! Rigid (inextensible) tendon: the tendon stays at its slack length.

use super::{DeGrooteFregly, MuscleOutputs};
use upright_scalar::Scalar;

impl DeGrooteFregly {
    /// Outputs with a rigid tendon, for muscle-tendon `length` (m), `lengthening_speed`
    /// (m/s) and `activation`: the fibre takes all of the length beyond the tendon slack
    /// length and all of the lengthening speed; the tendon force is the fibre force
    /// along the tendon.
    pub fn rigid_tendon<S: Scalar>(
        &self,
        length: S,
        lengthening_speed: S,
        activation: S,
    ) -> MuscleOutputs<S> {
        let g = self.geometry(length, S::one());
        let v = self.velocity_from_along(&g, lengthening_speed);
        self.finish(&g, &v, activation, None, S::zero())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn isometric_at_optimal_length_gives_activation_times_fmax() {
        let m = DeGrooteFregly {
            ignore_tendon_compliance: true,
            ignore_passive_fiber_force: true,
            ..DeGrooteFregly::default()
        };
        let o = m.rigid_tendon(m.tendon_slack_length + m.optimal_fiber_length, 0.0, 0.3);
        assert!((o.normalized_fiber_length - 1.0).abs() < 1e-12);
        assert!((o.tendon_force - 300.0).abs() < 1e-9, "{}", o.tendon_force);
        assert_eq!(o.pennation_angle, 0.0);
    }

    #[test]
    fn pennation_keeps_the_fibre_width() {
        let m = DeGrooteFregly {
            pennation_angle_at_optimal: 0.3,
            ..DeGrooteFregly::default()
        };
        let l0 = m.tendon_slack_length + m.optimal_fiber_length * 0.3_f64.cos();
        let o = m.rigid_tendon(l0, 0.0, 1.0);
        assert!((o.normalized_fiber_length - 1.0).abs() < 1e-12);
        assert!((o.pennation_angle - 0.3).abs() < 1e-12);
        let longer = m.rigid_tendon(l0 + 0.02, 0.0, 1.0);
        let w = longer.fiber_length * longer.pennation_angle.sin();
        assert!((w - m.fiber_width()).abs() < 1e-14);
        assert!(longer.pennation_angle < 0.3);
    }
}

//! First-order activation dynamics with a tanh switch between activation and
//! deactivation (De Groote et al. 2016, as opensim-core writes it).

use super::DeGrooteFregly;
use upright_scalar::Scalar;

impl DeGrooteFregly {
    /// da/dt (1/s) for excitation `e` and activation `a`:
    ///
    /// `f = ½ tanh(b (e - a))`, `z = ½ + 3/2 a`,
    /// `da/dt = ((f + ½) / (τa z) + (½ - f) z / τd) (e - a)`,
    ///
    /// with τa, τd the activation and deactivation time constants and
    /// b = `activation_dynamics_smoothing` of this muscle.
    ///
    /// opensim-core 4.6 reads the two time constants and b into function-local
    /// statics, so within one process every DGF muscle uses the values of the first
    /// muscle whose derivative was computed; upright uses each muscle's own (they agree
    /// whenever all muscles share their values, as in the shared models).
    ///
    /// When `ignore_activation_dynamics` is set, activation is the excitation and
    /// this derivative is not part of the dynamics; it is still computed here.
    pub fn activation_derivative<S: Scalar>(&self, excitation: S, activation: S) -> S {
        let diff = excitation - activation;
        let f = (diff * self.activation_dynamics_smoothing).tanh() * 0.5;
        let z = activation * 1.5 + 0.5;
        let rise = (f + 0.5) / (z * self.activation_time_constant);
        let fall = (-f + 0.5) * z / self.deactivation_time_constant;
        (rise + fall) * diff
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rises_towards_excitation_and_falls_slower() {
        let m = DeGrooteFregly {
            activation_dynamics_smoothing: 10.0,
            ..DeGrooteFregly::default()
        };
        assert_eq!(m.activation_derivative(0.4_f64, 0.4), 0.0);
        let up = m.activation_derivative(0.6_f64, 0.4);
        let down = m.activation_derivative(0.2_f64, 0.4);
        assert!(up > 0.0 && down < 0.0);
        assert!(
            up > -down,
            "activation faster than deactivation: {up} {down}"
        );
        // Steep switch: close to (e - a) / (τa z) when activating.
        let z = 0.5 + 1.5 * 0.4;
        let pure = 0.2 / (0.015 * z);
        assert!((up - pure).abs() < 0.02 * pure, "{up} vs {pure}");
    }
}

//! The properties of a `DeGrooteFregly2016Muscle`, with opensim-core 4.6's defaults and
//! the values it accepts.

use super::curves::{tendon_stiffness_constant, MAX_NORMALIZED_TENDON_FORCE};

/// How a compliant tendon's dynamics are written (`tendon_compliance_dynamics_mode`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
pub enum TendonDynamicsMode {
    /// `explicit`: normalised tendon force is a state whose derivative follows from the
    /// inverse of the force-velocity curve.
    #[default]
    Explicit,
    /// `implicit`: normalised tendon force is a state, its derivative a control, and
    /// fibre-tendon equilibrium a residual to drive to zero (Moco's implicit mode).
    Implicit,
}

impl TendonDynamicsMode {
    /// The spelling in `.osim` files.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Explicit => "explicit",
            Self::Implicit => "implicit",
        }
    }
}

/// Every property of a De Groote-Fregly 2016 muscle that changes its force or its
/// dynamics, named as in `.osim` files. SI units; angles in radians.
///
/// [`Default`] gives opensim-core's defaults. Fields may be changed freely (a study
/// scales `max_isometric_force`, widens the active curve, switches tendons); call
/// [`DeGrooteFregly::validate`] afterwards.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct DeGrooteFregly {
    /// `max_isometric_force` (N).
    pub max_isometric_force: f64,
    /// `optimal_fiber_length` (m).
    pub optimal_fiber_length: f64,
    /// `tendon_slack_length` (m).
    pub tendon_slack_length: f64,
    /// `pennation_angle_at_optimal` (rad): sets the constant fibre width
    /// `optimal_fiber_length × sin(pennation_angle_at_optimal)`.
    pub pennation_angle_at_optimal: f64,
    /// `max_contraction_velocity` (optimal fibre lengths per second).
    pub max_contraction_velocity: f64,
    /// `ignore_tendon_compliance`: a rigid tendon when true.
    pub ignore_tendon_compliance: bool,
    /// `ignore_activation_dynamics`: activation equals excitation when true.
    pub ignore_activation_dynamics: bool,
    /// `activation_time_constant` (s).
    pub activation_time_constant: f64,
    /// `deactivation_time_constant` (s).
    pub deactivation_time_constant: f64,
    /// `activation_dynamics_smoothing`: the steepness b of the tanh switching between
    /// activation and deactivation. opensim-core's default is 0.1 (the published model);
    /// OpenSim recommends 10 for activation times closer to the time constants.
    pub activation_dynamics_smoothing: f64,
    /// `default_activation`.
    pub default_activation: f64,
    /// `default_normalized_tendon_force`.
    pub default_normalized_tendon_force: f64,
    /// `active_force_width_scale` (≥ 1; 1 is the published curve).
    pub active_force_width_scale: f64,
    /// `fiber_damping`: damping force = this × normalised fibre velocity ×
    /// `max_isometric_force`.
    pub fiber_damping: f64,
    /// `passive_fiber_strain_at_one_norm_force`.
    pub passive_fiber_strain_at_one_norm_force: f64,
    /// `tendon_strain_at_one_norm_force` (sets the tendon stiffness constant kT).
    pub tendon_strain_at_one_norm_force: f64,
    /// `ignore_passive_fiber_force`: no passive elastic fibre force when true.
    pub ignore_passive_fiber_force: bool,
    /// `tendon_compliance_dynamics_mode` (used when the tendon is compliant).
    pub tendon_compliance_dynamics_mode: TendonDynamicsMode,
    /// `min_control`: lower bound of the excitation.
    pub min_control: f64,
    /// `max_control`: upper bound of the excitation.
    pub max_control: f64,
}

impl Default for DeGrooteFregly {
    fn default() -> Self {
        Self {
            max_isometric_force: 1000.0,
            optimal_fiber_length: 0.1,
            tendon_slack_length: 0.2,
            pennation_angle_at_optimal: 0.0,
            max_contraction_velocity: 10.0,
            ignore_tendon_compliance: false,
            ignore_activation_dynamics: false,
            activation_time_constant: 0.015,
            deactivation_time_constant: 0.060,
            activation_dynamics_smoothing: 0.1,
            default_activation: 0.5,
            default_normalized_tendon_force: 0.5,
            active_force_width_scale: 1.0,
            fiber_damping: 0.0,
            passive_fiber_strain_at_one_norm_force: 0.6,
            tendon_strain_at_one_norm_force: 0.049,
            ignore_passive_fiber_force: false,
            tendon_compliance_dynamics_mode: TendonDynamicsMode::Explicit,
            min_control: 0.0,
            max_control: 1.0,
        }
    }
}

/// A property value [`DeGrooteFregly::validate`] rejects.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PropertyProblem {
    /// The property, as named in `.osim` files.
    pub property: &'static str,
    /// Its value.
    pub value: String,
    /// What is accepted.
    pub accepted: &'static str,
}

impl std::fmt::Display for PropertyProblem {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "<{}> = {}: accepted {}",
            self.property, self.value, self.accepted
        )
    }
}

impl std::error::Error for PropertyProblem {}

/// What a property must satisfy.
#[derive(Clone, Copy)]
enum Rule {
    Positive,
    NonNegative,
    AtLeastOne,
    Pennation,
    TendonForce,
}

impl Rule {
    fn accepts(self, v: f64) -> bool {
        match self {
            Rule::Positive => v > 0.0 && v.is_finite(),
            Rule::NonNegative => v >= 0.0 && v.is_finite(),
            Rule::AtLeastOne => v >= 1.0 && v.is_finite(),
            // opensim-core: [0, π/2 - SignificantReal].
            Rule::Pennation => (0.0..=std::f64::consts::FRAC_PI_2 - 1e-14).contains(&v),
            Rule::TendonForce => (0.0..=MAX_NORMALIZED_TENDON_FORCE).contains(&v),
        }
    }

    fn text(self) -> &'static str {
        match self {
            Rule::Positive => "a finite number greater than 0",
            Rule::NonNegative => "a finite number of 0 or more",
            Rule::AtLeastOne => "a finite number of 1 or more",
            Rule::Pennation => "an angle in [0, pi/2) rad",
            Rule::TendonForce => "a number in [0, 5]",
        }
    }
}

impl DeGrooteFregly {
    /// Check every property against what opensim-core accepts (plus finite, positive
    /// lengths, forces and velocities, and `min_control ≤ max_control`); the first
    /// problem found.
    pub fn validate(&self) -> Result<(), PropertyProblem> {
        let checks: [(&'static str, f64, Rule); 14] = [
            (
                "max_isometric_force",
                self.max_isometric_force,
                Rule::Positive,
            ),
            (
                "optimal_fiber_length",
                self.optimal_fiber_length,
                Rule::Positive,
            ),
            (
                "tendon_slack_length",
                self.tendon_slack_length,
                Rule::NonNegative,
            ),
            (
                "pennation_angle_at_optimal",
                self.pennation_angle_at_optimal,
                Rule::Pennation,
            ),
            (
                "max_contraction_velocity",
                self.max_contraction_velocity,
                Rule::Positive,
            ),
            (
                "activation_time_constant",
                self.activation_time_constant,
                Rule::Positive,
            ),
            (
                "deactivation_time_constant",
                self.deactivation_time_constant,
                Rule::Positive,
            ),
            (
                "activation_dynamics_smoothing",
                self.activation_dynamics_smoothing,
                Rule::Positive,
            ),
            (
                "default_activation",
                self.default_activation,
                Rule::Positive,
            ),
            (
                "default_normalized_tendon_force",
                self.default_normalized_tendon_force,
                Rule::TendonForce,
            ),
            (
                "active_force_width_scale",
                self.active_force_width_scale,
                Rule::AtLeastOne,
            ),
            ("fiber_damping", self.fiber_damping, Rule::NonNegative),
            (
                "passive_fiber_strain_at_one_norm_force",
                self.passive_fiber_strain_at_one_norm_force,
                Rule::Positive,
            ),
            (
                "tendon_strain_at_one_norm_force",
                self.tendon_strain_at_one_norm_force,
                Rule::Positive,
            ),
        ];
        for (property, v, rule) in checks {
            if !rule.accepts(v) {
                return Err(PropertyProblem {
                    property,
                    value: v.to_string(),
                    accepted: rule.text(),
                });
            }
        }
        if !self.ignore_tendon_compliance && self.tendon_slack_length <= 0.0 {
            return Err(PropertyProblem {
                property: "tendon_slack_length",
                value: self.tendon_slack_length.to_string(),
                accepted: "a number greater than 0 when the tendon is compliant",
            });
        }
        if self.min_control.is_nan() || self.min_control > self.max_control {
            return Err(PropertyProblem {
                property: "min_control",
                value: self.min_control.to_string(),
                accepted: "a number no greater than max_control",
            });
        }
        if self.max_control.is_nan() {
            return Err(PropertyProblem {
                property: "max_control",
                value: self.max_control.to_string(),
                accepted: "a number no less than min_control",
            });
        }
        Ok(())
    }

    /// The tendon stiffness constant kT (≈ 36.57 for the default strain 0.049).
    pub fn tendon_stiffness_constant(&self) -> f64 {
        tendon_stiffness_constant(self.tendon_strain_at_one_norm_force)
    }

    /// The constant fibre width (m): `optimal_fiber_length × sin(pennation_angle_at_optimal)`.
    pub fn fiber_width(&self) -> f64 {
        self.optimal_fiber_length * self.pennation_angle_at_optimal.sin()
    }

    /// The maximum contraction velocity in m/s.
    pub fn max_contraction_speed(&self) -> f64 {
        self.max_contraction_velocity * self.optimal_fiber_length
    }

    /// How the tendon is modelled.
    pub fn tendon(&self) -> Tendon {
        match (
            self.ignore_tendon_compliance,
            self.tendon_compliance_dynamics_mode,
        ) {
            (true, _) => Tendon::Rigid,
            (false, TendonDynamicsMode::Explicit) => Tendon::Explicit,
            (false, TendonDynamicsMode::Implicit) => Tendon::Implicit,
        }
    }
}

/// The numeric properties, by `.osim` name, in file order.
pub(crate) const NUMBERS: [&str; 16] = [
    "max_isometric_force",
    "optimal_fiber_length",
    "tendon_slack_length",
    "pennation_angle_at_optimal",
    "max_contraction_velocity",
    "activation_time_constant",
    "deactivation_time_constant",
    "activation_dynamics_smoothing",
    "default_activation",
    "default_normalized_tendon_force",
    "active_force_width_scale",
    "fiber_damping",
    "passive_fiber_strain_at_one_norm_force",
    "tendon_strain_at_one_norm_force",
    "min_control",
    "max_control",
];

/// The boolean properties, by `.osim` name.
pub(crate) const FLAGS: [&str; 3] = [
    "ignore_tendon_compliance",
    "ignore_activation_dynamics",
    "ignore_passive_fiber_force",
];

impl DeGrooteFregly {
    /// A numeric property by its `.osim` name.
    pub(crate) fn number_mut(&mut self, name: &str) -> Option<&mut f64> {
        Some(match name {
            "max_isometric_force" => &mut self.max_isometric_force,
            "optimal_fiber_length" => &mut self.optimal_fiber_length,
            "tendon_slack_length" => &mut self.tendon_slack_length,
            "pennation_angle_at_optimal" => &mut self.pennation_angle_at_optimal,
            "max_contraction_velocity" => &mut self.max_contraction_velocity,
            "activation_time_constant" => &mut self.activation_time_constant,
            "deactivation_time_constant" => &mut self.deactivation_time_constant,
            "activation_dynamics_smoothing" => &mut self.activation_dynamics_smoothing,
            "default_activation" => &mut self.default_activation,
            "default_normalized_tendon_force" => &mut self.default_normalized_tendon_force,
            "active_force_width_scale" => &mut self.active_force_width_scale,
            "fiber_damping" => &mut self.fiber_damping,
            "passive_fiber_strain_at_one_norm_force" => {
                &mut self.passive_fiber_strain_at_one_norm_force
            }
            "tendon_strain_at_one_norm_force" => &mut self.tendon_strain_at_one_norm_force,
            "min_control" => &mut self.min_control,
            "max_control" => &mut self.max_control,
            _ => return None,
        })
    }

    /// A boolean property by its `.osim` name.
    pub(crate) fn flag_mut(&mut self, name: &str) -> Option<&mut bool> {
        Some(match name {
            "ignore_tendon_compliance" => &mut self.ignore_tendon_compliance,
            "ignore_activation_dynamics" => &mut self.ignore_activation_dynamics,
            "ignore_passive_fiber_force" => &mut self.ignore_passive_fiber_force,
            _ => return None,
        })
    }
}

/// The tendon model in use, from `ignore_tendon_compliance` and
/// `tendon_compliance_dynamics_mode`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Tendon {
    /// Rigid (inextensible) tendon: no tendon state.
    Rigid,
    /// Compliant, explicit: normalised tendon force is a state.
    Explicit,
    /// Compliant, implicit: normalised tendon force is a state and its derivative a
    /// control.
    Implicit,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid_and_bad_values_are_named() {
        assert_eq!(DeGrooteFregly::default().validate(), Ok(()));
        let m = DeGrooteFregly {
            active_force_width_scale: 0.5,
            ..DeGrooteFregly::default()
        };
        let e = m.validate().unwrap_err();
        assert_eq!(e.property, "active_force_width_scale");
        assert_eq!(e.value, "0.5");
        let m = DeGrooteFregly {
            pennation_angle_at_optimal: std::f64::consts::FRAC_PI_2,
            ..DeGrooteFregly::default()
        };
        assert_eq!(
            m.validate().unwrap_err().property,
            "pennation_angle_at_optimal"
        );
        let m = DeGrooteFregly {
            min_control: 2.0,
            ..DeGrooteFregly::default()
        };
        assert_eq!(m.validate().unwrap_err().property, "min_control");
    }

    #[test]
    fn every_listed_property_is_reachable_by_name() {
        let mut m = DeGrooteFregly::default();
        for name in NUMBERS {
            assert!(m.number_mut(name).is_some(), "{name}");
        }
        for name in FLAGS {
            assert!(m.flag_mut(name).is_some(), "{name}");
        }
        assert!(m.number_mut("optimal_force").is_none());
    }

    #[test]
    fn tendon_model_follows_the_two_properties() {
        let mut m = DeGrooteFregly::default();
        assert_eq!(m.tendon(), Tendon::Explicit);
        m.tendon_compliance_dynamics_mode = TendonDynamicsMode::Implicit;
        assert_eq!(m.tendon(), Tendon::Implicit);
        m.ignore_tendon_compliance = true;
        assert_eq!(m.tendon(), Tendon::Rigid);
    }
}

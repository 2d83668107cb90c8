//! Which properties Moco's `DeGrooteFregly2016Muscle::replaceMuscles` carries over from a
//! `Millard2012EquilibriumMuscle` or a `Thelen2003Muscle` (opensim-core 4.6), and from
//! where. Every other DGF property keeps its DGF default; in particular the tendon
//! dynamics mode is `explicit`, `active_force_width_scale` 1,
//! `activation_dynamics_smoothing` 0.1, `default_normalized_tendon_force` 0.5, and
//! `ignore_passive_fiber_force` false. `default_fiber_length` is dropped.

use super::MuscleKind;

/// Where a converted property's value is read.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Source {
    /// A property of the muscle element, with the source class's default.
    Property(&'static str, f64),
    /// A property of a curve object inside the muscle element, with its default.
    Curve(&'static str, &'static str, f64),
    /// Not read: this value.
    Fixed(f64),
}

/// Properties of the `Muscle` base class, copied under the same names (the source
/// classes share these defaults except `min_control`, 0.01 in both).
const BASE: [(&str, Source); 7] = [
    (
        "max_isometric_force",
        Source::Property("max_isometric_force", 1000.0),
    ),
    (
        "optimal_fiber_length",
        Source::Property("optimal_fiber_length", 0.1),
    ),
    (
        "tendon_slack_length",
        Source::Property("tendon_slack_length", 0.2),
    ),
    (
        "pennation_angle_at_optimal",
        Source::Property("pennation_angle_at_optimal", 0.0),
    ),
    (
        "max_contraction_velocity",
        Source::Property("max_contraction_velocity", 10.0),
    ),
    ("min_control", Source::Property("min_control", 0.01)),
    ("max_control", Source::Property("max_control", 1.0)),
];

/// Millard2012EquilibriumMuscle-specific properties.
const MILLARD: [(&str, Source); 6] = [
    (
        "default_activation",
        Source::Property("default_activation", 0.05),
    ),
    (
        "activation_time_constant",
        Source::Property("activation_time_constant", 0.01),
    ),
    (
        "deactivation_time_constant",
        Source::Property("deactivation_time_constant", 0.04),
    ),
    ("fiber_damping", Source::Property("fiber_damping", 0.1)),
    (
        "passive_fiber_strain_at_one_norm_force",
        Source::Curve("FiberForceLengthCurve", "strain_at_one_norm_force", 0.7),
    ),
    (
        "tendon_strain_at_one_norm_force",
        Source::Curve("TendonForceLengthCurve", "strain_at_one_norm_force", 0.049),
    ),
];

/// Thelen2003Muscle-specific properties (it has no damping: zero).
const THELEN: [(&str, Source); 6] = [
    (
        "default_activation",
        Source::Property("default_activation", 0.05),
    ),
    (
        "activation_time_constant",
        Source::Property("activation_time_constant", 0.015),
    ),
    (
        "deactivation_time_constant",
        Source::Property("deactivation_time_constant", 0.05),
    ),
    ("fiber_damping", Source::Fixed(0.0)),
    (
        "passive_fiber_strain_at_one_norm_force",
        Source::Property("FmaxMuscleStrain", 0.6),
    ),
    (
        "tendon_strain_at_one_norm_force",
        Source::Property("FmaxTendonStrain", 0.04),
    ),
];

/// Boolean properties copied under the same names (default false in both classes).
pub(crate) const CARRIED_FLAGS: [&str; 2] =
    ["ignore_tendon_compliance", "ignore_activation_dynamics"];

/// The numeric DGF properties a conversion sets, and where each comes from; empty for
/// a DGF muscle (nothing to convert).
pub(crate) fn carried(kind: MuscleKind) -> Vec<(&'static str, Source)> {
    let own: &[(&str, Source)] = match kind {
        MuscleKind::DeGrooteFregly2016 => return Vec::new(),
        MuscleKind::Millard2012Equilibrium => &MILLARD,
        MuscleKind::Thelen2003 => &THELEN,
    };
    BASE.iter().chain(own).copied().collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::muscle::DeGrooteFregly;

    #[test]
    fn every_carried_property_exists_once() {
        for kind in [MuscleKind::Millard2012Equilibrium, MuscleKind::Thelen2003] {
            let list = carried(kind);
            let mut m = DeGrooteFregly::default();
            for (i, (name, _)) in list.iter().enumerate() {
                assert!(m.number_mut(name).is_some(), "{name}");
                assert!(list[..i].iter().all(|(n, _)| n != name), "{name} twice");
            }
            assert_eq!(list.len(), 13);
        }
        assert!(carried(MuscleKind::DeGrooteFregly2016).is_empty());
    }
}

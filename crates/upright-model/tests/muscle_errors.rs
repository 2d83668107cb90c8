//! Muscle properties upright cannot use are errors naming the file, line, element,
//! property, value and what is accepted; never a panic.

use upright_model::muscle::{DeGrooteFregly, TendonDynamicsMode};
use upright_model::{parse_str, ModelError, ReadOptions};

/// One body on a pin joint and one muscle of class `class` with `properties` inside.
fn model(class: &str, properties: &str) -> String {
    format!(
        r#"<OpenSimDocument Version="40000">
<Model name="tiny">
<Ground name="ground" />
<BodySet><objects>
<Body name="link"><mass>2</mass><mass_center>0 -0.5 0</mass_center><inertia>0.1 0.1 0.1 0 0 0</inertia></Body>
</objects></BodySet>
<JointSet><objects>
<PinJoint name="pin">
<socket_parent_frame>/ground</socket_parent_frame><socket_child_frame>/bodyset/link</socket_child_frame>
<coordinates><Coordinate name="theta"><range>-1 1</range></Coordinate></coordinates>
</PinJoint>
</objects></JointSet>
<ForceSet><objects>
<{class} name="flexor">
<GeometryPath><PathPointSet><objects>
<PathPoint name="origin"><socket_parent_frame>/ground</socket_parent_frame><location>0.1 0 0</location></PathPoint>
<PathPoint name="insertion"><socket_parent_frame>/bodyset/link</socket_parent_frame><location>0.05 -0.3 0</location></PathPoint>
</objects></PathPointSet></GeometryPath>
{properties}
</{class}>
</objects></ForceSet>
</Model>
</OpenSimDocument>
"#
    )
}

const DGF: &str = "DeGrooteFregly2016Muscle";
const MILLARD: &str = "Millard2012EquilibriumMuscle";

fn parse(text: &str) -> Result<upright_model::Model, ModelError> {
    parse_str(text, "tiny.osim", ReadOptions::default())
}

/// The rejected value's details.
fn invalid(class: &str, properties: &str) -> upright_model::InvalidValue {
    match parse(&model(class, properties)) {
        Err(ModelError::Invalid(v)) => *v,
        other => panic!("expected an invalid value for {properties}, got {other:?}"),
    }
}

#[test]
fn all_dgf_properties_are_read() {
    let m = parse(&model(
        DGF,
        "<max_isometric_force>2700</max_isometric_force>
         <optimal_fiber_length>0.11</optimal_fiber_length>
         <tendon_slack_length>0.33</tendon_slack_length>
         <pennation_angle_at_optimal>0.2</pennation_angle_at_optimal>
         <max_contraction_velocity>12</max_contraction_velocity>
         <ignore_tendon_compliance>true</ignore_tendon_compliance>
         <ignore_activation_dynamics>true</ignore_activation_dynamics>
         <activation_time_constant>0.02</activation_time_constant>
         <deactivation_time_constant>0.07</deactivation_time_constant>
         <activation_dynamics_smoothing>10</activation_dynamics_smoothing>
         <default_activation>0.1</default_activation>
         <default_normalized_tendon_force>0.3</default_normalized_tendon_force>
         <active_force_width_scale>1.5</active_force_width_scale>
         <fiber_damping>0.01</fiber_damping>
         <passive_fiber_strain_at_one_norm_force>0.7</passive_fiber_strain_at_one_norm_force>
         <tendon_strain_at_one_norm_force>0.04</tendon_strain_at_one_norm_force>
         <ignore_passive_fiber_force>true</ignore_passive_fiber_force>
         <tendon_compliance_dynamics_mode>implicit</tendon_compliance_dynamics_mode>
         <min_control>0.01</min_control>
         <max_control>0.9</max_control>",
    ))
    .expect("valid");
    let expected = DeGrooteFregly {
        max_isometric_force: 2700.0,
        optimal_fiber_length: 0.11,
        tendon_slack_length: 0.33,
        pennation_angle_at_optimal: 0.2,
        max_contraction_velocity: 12.0,
        ignore_tendon_compliance: true,
        ignore_activation_dynamics: true,
        activation_time_constant: 0.02,
        deactivation_time_constant: 0.07,
        activation_dynamics_smoothing: 10.0,
        default_activation: 0.1,
        default_normalized_tendon_force: 0.3,
        active_force_width_scale: 1.5,
        fiber_damping: 0.01,
        passive_fiber_strain_at_one_norm_force: 0.7,
        tendon_strain_at_one_norm_force: 0.04,
        ignore_passive_fiber_force: true,
        tendon_compliance_dynamics_mode: TendonDynamicsMode::Implicit,
        min_control: 0.01,
        max_control: 0.9,
    };
    assert_eq!(
        m.muscles[0].de_groote_fregly(false).expect("DGF"),
        &expected
    );
    // Absent properties take opensim-core's defaults.
    let m = parse(&model(DGF, "")).expect("valid");
    assert_eq!(m.muscles[0].dgf, DeGrooteFregly::default());
}

#[test]
fn millard_defaults_convert_as_replace_muscles() {
    let m = parse(&model(MILLARD, "")).expect("valid");
    let d = m.muscles[0].de_groote_fregly(true).expect("converted");
    // Millard's own defaults, carried over; the rest DGF's.
    assert_eq!(d.activation_time_constant, 0.01);
    assert_eq!(d.deactivation_time_constant, 0.04);
    assert_eq!(d.fiber_damping, 0.1);
    assert_eq!(d.passive_fiber_strain_at_one_norm_force, 0.7);
    assert_eq!(d.tendon_strain_at_one_norm_force, 0.049);
    assert_eq!(d.default_activation, 0.05);
    assert_eq!(d.min_control, 0.01);
    assert_eq!(
        d.tendon_compliance_dynamics_mode,
        TendonDynamicsMode::Explicit
    );
    assert_eq!(d.active_force_width_scale, 1.0);
    let m = parse(&model(
        "Thelen2003Muscle",
        "<FmaxTendonStrain>0.033</FmaxTendonStrain>",
    ))
    .expect("valid");
    let d = m.muscles[0].de_groote_fregly(true).expect("converted");
    assert_eq!(d.tendon_strain_at_one_norm_force, 0.033);
    assert_eq!(d.passive_fiber_strain_at_one_norm_force, 0.6);
    assert_eq!(d.fiber_damping, 0.0);
    assert_eq!(d.deactivation_time_constant, 0.05);
}

#[test]
fn bad_dgf_values_name_property_value_and_what_is_accepted() {
    for (props, property, value, accepted) in [
        (
            "<active_force_width_scale>0.8</active_force_width_scale>",
            "active_force_width_scale",
            "0.8",
            "1 or more",
        ),
        (
            "<activation_time_constant>0</activation_time_constant>",
            "activation_time_constant",
            "0",
            "greater than 0",
        ),
        (
            "<pennation_angle_at_optimal>1.6</pennation_angle_at_optimal>",
            "pennation_angle_at_optimal",
            "1.6",
            "[0, pi/2)",
        ),
        (
            "<tendon_compliance_dynamics_mode>implict</tendon_compliance_dynamics_mode>",
            "tendon_compliance_dynamics_mode",
            "implict",
            "'explicit' or 'implicit'",
        ),
        (
            "<default_normalized_tendon_force>6</default_normalized_tendon_force>",
            "default_normalized_tendon_force",
            "6",
            "[0, 5]",
        ),
        (
            "<fiber_damping>-0.1</fiber_damping>",
            "fiber_damping",
            "-0.1",
            "0 or more",
        ),
        (
            "<optimal_force>2</optimal_force>",
            "optimal_force",
            "2",
            "max_isometric_force",
        ),
        (
            "<ignore_passive_fiber_force>maybe</ignore_passive_fiber_force>",
            "ignore_passive_fiber_force",
            "maybe",
            "true or false",
        ),
        (
            "<tendon_strain_at_one_norm_force>NaN</tendon_strain_at_one_norm_force>",
            "tendon_strain_at_one_norm_force",
            "NaN",
            "finite",
        ),
    ] {
        let v = invalid(DGF, props);
        assert_eq!(v.property, property, "{props}");
        assert_eq!(v.value, value, "{props}");
        assert_eq!(v.element, DGF);
        assert_eq!(v.name, "flexor");
        assert_eq!(&*v.at.file, "tiny.osim");
        // The property's own line: the template puts the properties on line 19.
        assert_eq!(v.at.line, 19, "{props}");
        let text = ModelError::Invalid(Box::new(v.clone())).to_string();
        assert!(text.contains(accepted), "{props}: {text}");
        assert!(text.starts_with("tiny.osim:"), "{text}");
    }
}

#[test]
fn bad_millard_values_name_the_millard_property() {
    let v = invalid(
        MILLARD,
        "<FiberForceLengthCurve name=\"fl\"><strain_at_one_norm_force>-1</strain_at_one_norm_force></FiberForceLengthCurve>",
    );
    assert_eq!(v.element, "FiberForceLengthCurve");
    assert_eq!(v.property, "strain_at_one_norm_force");
    assert_eq!(v.value, "-1");
    assert!(
        v.reason.contains("passive_fiber_strain_at_one_norm_force"),
        "{}",
        v.reason
    );
    let v = invalid(
        MILLARD,
        "<deactivation_time_constant>-0.04</deactivation_time_constant>",
    );
    assert_eq!(v.property, "deactivation_time_constant");
    assert_eq!(v.element, MILLARD);
}

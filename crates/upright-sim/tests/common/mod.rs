//! Shared set-up: the project's models and the seed's postures in their conventions.

#![allow(dead_code)]

use std::path::PathBuf;
use upright_model::{parse_str, Model, ReadOptions};

/// Radius of the test ball (m).
pub const RADIUS: f64 = 0.05;

/// Path of a model in the repository's `models/`.
pub fn model(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../models")
        .join(name)
}

fn rad(v: &[(&str, f64)]) -> Vec<(String, f64)> {
    v.iter()
        .map(|(n, d)| (n.to_string(), d.to_radians()))
        .collect()
}

/// The seed's sitting locks: lumbar 35°, hips 60°, knees 85° of flexion (lumbar and knee
/// flexion are negative in these models).
pub fn sitting() -> Vec<(String, f64)> {
    rad(&[
        ("lumbar", -35.0),
        ("hip_flexion_l", 60.0),
        ("hip_flexion_r", 60.0),
        ("knee_angle_l", -85.0),
        ("knee_angle_r", -85.0),
    ])
}

/// Standing locks: lumbar 10° of flexion, hips and knees 0, intact ankles at `ankle`
/// degrees (the prosthetic ankle, if any, stays free).
pub fn standing(model: &str, ankle: f64) -> Vec<(String, f64)> {
    let mut l = vec![
        ("lumbar", -10.0),
        ("hip_flexion_l", 0.0),
        ("hip_flexion_r", 0.0),
        ("knee_angle_l", 0.0),
        ("knee_angle_r", 0.0),
    ];
    if !model.contains("amputee_left") {
        l.push(("ankle_angle_l", ankle));
    }
    if !model.contains("amputee_right") {
        l.push(("ankle_angle_r", ankle));
    }
    rad(&l)
}

/// The three project models.
pub const MODELS: [&str; 3] = [
    "sts_healthy_planar.osim",
    "sts_amputee_left.osim",
    "sts_amputee_right.osim",
];

/// A ball of `mass` kg on a planar joint (tilt, x, y) above a floor whose normal points
/// down, with an actuator `lift` on `y`.
pub fn ball(mass: f64) -> Model {
    let osim = format!(
        r#"<OpenSimDocument Version="40000"><Model name="ball">
  <gravity>0 -9.80665 0</gravity>
  <Ground name="ground"/>
  <BodySet><objects><Body name="ball">
    <mass>{mass}</mass><mass_center>0 0 0</mass_center>
    <inertia>0.01 0.01 0.01 0 0 0</inertia>
  </Body></objects></BodySet>
  <JointSet><objects><PlanarJoint name="free">
    <socket_parent_frame>/ground</socket_parent_frame>
    <socket_child_frame>/bodyset/ball</socket_child_frame>
    <coordinates>
      <Coordinate name="tilt"><default_value>0</default_value></Coordinate>
      <Coordinate name="x"><default_value>0</default_value></Coordinate>
      <Coordinate name="y"><default_value>0.3</default_value></Coordinate>
    </coordinates>
  </PlanarJoint></objects></JointSet>
  <ContactGeometrySet><objects>
    <ContactSphere name="S"><socket_frame>/bodyset/ball</socket_frame>
      <location>0 0 0</location><orientation>0 0 0</orientation><radius>{RADIUS}</radius>
    </ContactSphere>
    <ContactHalfSpace name="floor"><socket_frame>/ground</socket_frame>
      <location>0 0 0</location><orientation>0 0 -1.5707963267948966</orientation>
    </ContactHalfSpace>
  </objects></ContactGeometrySet>
  <ForceSet><objects>
    <CoordinateActuator name="lift"><coordinate>y</coordinate><optimal_force>1</optimal_force>
    </CoordinateActuator>
    <SmoothSphereHalfSpaceForce name="contact_S">
      <socket_sphere>/contactgeometryset/S</socket_sphere>
      <socket_half_space>/contactgeometryset/floor</socket_half_space>
      <stiffness>1000000</stiffness><dissipation>2</dissipation>
      <static_friction>0.8</static_friction><dynamic_friction>0.8</dynamic_friction>
      <viscous_friction>0.5</viscous_friction><transition_velocity>0.2</transition_velocity>
    </SmoothSphereHalfSpaceForce>
  </objects></ForceSet>
</Model></OpenSimDocument>"#
    );
    match parse_str(&osim, "ball.osim", ReadOptions::default()) {
        Ok(m) => m,
        Err(e) => panic!("test model: {e}"),
    }
}

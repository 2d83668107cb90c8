//! Offset frames on offset frames resolve to the right pose on their body.

use upright_model::dynamics::kinematics;
use upright_model::math::{Transform, Vec3};
use upright_model::{parse_str, ReadOptions};

const MODEL: &str = r#"<OpenSimDocument Version="40000"><Model name="frames">
<Ground name="ground"/>
<components>
  <PhysicalOffsetFrame name="tip_frame">
    <socket_parent>/mount_frame</socket_parent>
    <translation>0 0.1 0</translation><orientation>0 0 0.5</orientation>
  </PhysicalOffsetFrame>
  <PhysicalOffsetFrame name="mount_frame">
    <socket_parent>/bodyset/link</socket_parent>
    <translation>0.2 0 0</translation><orientation>0.3 0 0</orientation>
  </PhysicalOffsetFrame>
  <ContactSphere name="probe">
    <socket_frame>/tip_frame</socket_frame>
    <location>0.05 0 0</location><radius>0.01</radius>
  </ContactSphere>
</components>
<BodySet><objects><Body name="link"><mass>1</mass></Body></objects></BodySet>
<JointSet><objects><PinJoint name="pin">
  <socket_parent_frame>/ground</socket_parent_frame>
  <socket_child_frame>/bodyset/link</socket_child_frame>
  <coordinates><Coordinate name="theta"/></coordinates>
</PinJoint></objects></JointSet>
</Model></OpenSimDocument>"#;

#[test]
fn chained_offset_frames_compose() {
    let m = parse_str(MODEL, "frames.osim", ReadOptions::default()).expect("loads");
    let s = &m.spheres[0];
    let mount = Transform::from_translation_orientation(Vec3::new(0.2, 0.0, 0.0), [0.3, 0.0, 0.0]);
    let tip = Transform::from_translation_orientation(Vec3::new(0.0, 0.1, 0.0), [0.0, 0.0, 0.5]);
    let expect = mount.compose(&tip).apply(Vec3::new(0.05, 0.0, 0.0));
    assert!(
        (s.center - expect).norm() < 1e-15,
        "{:?} vs {expect:?}",
        s.center
    );
    // In ground, after turning the pin by 90 degrees.
    let kin = kinematics(&m, &[std::f64::consts::FRAC_PI_2], &[0.0], &[0.0]);
    let p = kin.bodies[s.body].point_position(s.center);
    assert!((p.x + expect.y).abs() < 1e-15 && (p.y - expect.x).abs() < 1e-15);
}

#[test]
fn cyclic_offset_frames_are_an_error() {
    let text = MODEL.replace(
        "<socket_parent>/bodyset/link</socket_parent>",
        "<socket_parent>/tip_frame</socket_parent>",
    );
    let e = parse_str(&text, "frames.osim", ReadOptions::default()).expect_err("cycle");
    assert!(e.to_string().contains("cyclic"), "{e}");
}

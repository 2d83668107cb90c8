//! Bad muscle-path input (wrap objects, quadrants, wrap ranges) gives errors that name the
//! file, the element, the value and what is accepted; never a panic.

use upright_model::path::muscle_lengths;
use upright_model::{parse_str, ModelError, ReadOptions};

/// One body on a pin joint carrying a wrap cylinder (`quadrant`), and a muscle from ground
/// over it whose `PathWrap` names `target` with `range`.
fn model(quadrant: &str, target: &str, range: &str, shape: &str) -> String {
    format!(
        r#"<?xml version="1.0" encoding="UTF-8" ?>
<OpenSimDocument Version="40000">
<Model name="wrapped">
<Ground name="ground" />
<BodySet name="bodyset"><objects>
<Body name="link">
<mass>2</mass><mass_center>0 0 0</mass_center><inertia>0.1 0.1 0.1 0 0 0</inertia>
<WrapObjectSet><objects>
{shape}
<WrapCylinder name="drum">
<xyz_body_rotation>0 0 0</xyz_body_rotation><translation>0 0 0</translation>
<quadrant>{quadrant}</quadrant><radius>0.05</radius><length>0.2</length>
</WrapCylinder>
</objects></WrapObjectSet>
</Body>
</objects></BodySet>
<JointSet name="jointset"><objects>
<PinJoint name="pin">
<socket_parent_frame>/ground</socket_parent_frame><socket_child_frame>/bodyset/link</socket_child_frame>
<coordinates><Coordinate name="theta"><range>-1 1</range></Coordinate></coordinates>
</PinJoint>
</objects></JointSet>
<ForceSet name="forceset"><objects>
<Thelen2003Muscle name="rope">
<GeometryPath><PathPointSet><objects>
<PathPoint name="origin"><socket_parent_frame>/ground</socket_parent_frame><location>0.2 0.01 0</location></PathPoint>
<PathPoint name="insertion"><socket_parent_frame>/bodyset/link</socket_parent_frame><location>-0.2 0.01 0</location></PathPoint>
</objects></PathPointSet>
<PathWrapSet><objects>
<PathWrap name="over"><wrap_object>{target}</wrap_object><method>hybrid</method><range>{range}</range></PathWrap>
</objects></PathWrapSet></GeometryPath>
</Thelen2003Muscle>
</objects></ForceSet>
</Model>
</OpenSimDocument>
"#
    )
}

fn parse(text: &str) -> Result<upright_model::Model, ModelError> {
    parse_str(text, "wrapped.osim", ReadOptions::default())
}

fn message(text: &str) -> String {
    let msg = parse(text).expect_err("should fail").to_string();
    eprintln!("{msg}");
    msg
}

/// Every fragment is in the message.
fn has(msg: &str, parts: &[&str]) {
    for p in parts {
        assert!(msg.contains(p), "missing {p:?} in: {msg}");
    }
}

#[test]
fn the_template_is_valid_and_wraps() {
    let m = parse(&model("all", "drum", "-1 -1", "")).expect("valid");
    let l = muscle_lengths(&m, &[0.0])[0];
    // Straight 0.4 m; wrapped over half the drum it is longer.
    assert!(l > 0.4 + 1e-3, "{l}");
    assert_eq!(m.muscles[0].path.wraps[0].range, [0, 1]);
    // An inactive wrap object leaves the path straight.
    let text = model("all", "drum", "-1 -1", "").replace(
        "<WrapCylinder name=\"drum\">",
        "<WrapCylinder name=\"drum\"><active>false</active>",
    );
    let m = parse(&text).expect("valid");
    let straight: f64 = muscle_lengths(&m, &[0.0])[0];
    assert!((straight - 0.4).abs() < 1e-12, "{straight}");
}

#[test]
fn unknown_wrap_object() {
    let msg = message(&model("all", "barrel", "-1 -1", ""));
    has(
        &msg,
        &[
            "wrapped.osim:",
            "PathWrap",
            "over",
            "wrap_object",
            "'barrel'",
            "the model has drum",
        ],
    );
}

#[test]
fn unknown_quadrant() {
    let msg = message(&model("+w", "drum", "-1 -1", ""));
    has(
        &msg,
        &[
            "wrapped.osim:",
            "WrapCylinder",
            "drum",
            "quadrant",
            "'+w'",
            "all, x, +x, -x",
        ],
    );
}

#[test]
fn wrap_range_out_of_bounds_or_reversed() {
    for (range, why) in [
        ("1 3", "beyond the path's points"),
        ("2 1", "first after last"),
        ("1.5 2", "not whole numbers"),
        ("1", "expected 2 finite numbers"),
    ] {
        let msg = message(&model("all", "drum", range, ""));
        has(&msg, &["wrapped.osim:", "PathWrap", "over", "range", why]);
        if why != "expected 2 finite numbers" {
            has(&msg, &["from 1 to 2"]);
        }
    }
    // In bounds: accepted.
    for range in ["1 2", "0 2", "1 -1"] {
        parse(&model("all", "drum", range, "")).expect(range);
    }
}

#[test]
fn wrapping_over_an_unsupported_shape() {
    let sphere = r#"<WrapSphere name="ball"><radius>0.05</radius></WrapSphere>"#;
    let msg = message(&model("all", "ball", "-1 -1", sphere));
    has(
        &msg,
        &[
            "wrapped.osim:",
            "PathWrap",
            "over",
            "ball",
            "WrapSphere",
            "WrapCylinder only",
        ],
    );
    // The sphere itself is fine as long as no path wraps over it.
    parse(&model("all", "drum", "-1 -1", sphere)).expect("unused sphere");
}

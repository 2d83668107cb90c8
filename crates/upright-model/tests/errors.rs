//! Bad input gives errors that say where, never a panic.

use upright_model::{parse_str, ModelError, ReadOptions};

/// A small valid model: one body on a pin joint; `extra_force` is inserted in the ForceSet,
/// `body` replaces the body's mass properties, `joint_sockets` the joint's sockets.
fn model(extra_force: &str, body: &str, joint_sockets: &str) -> String {
    format!(
        r#"<?xml version="1.0" encoding="UTF-8" ?>
<OpenSimDocument Version="40000">
<Model name="tiny">
<Ground name="ground" />
<BodySet name="bodyset"><objects>
<Body name="link">
{body}
</Body>
</objects></BodySet>
<JointSet name="jointset"><objects>
<PinJoint name="pin">
{joint_sockets}
<coordinates><Coordinate name="theta"><range>-1 1</range></Coordinate></coordinates>
<frames>
<PhysicalOffsetFrame name="ground_offset"><socket_parent>/ground</socket_parent><translation>0 1 0</translation><orientation>0 0 0</orientation></PhysicalOffsetFrame>
<PhysicalOffsetFrame name="link_offset"><socket_parent>/bodyset/link</socket_parent><translation>0 0.5 0</translation><orientation>0 0 0</orientation></PhysicalOffsetFrame>
</frames>
</PinJoint>
</objects></JointSet>
<ForceSet name="forceset"><objects>
<CoordinateActuator name="act"><coordinate>theta</coordinate><optimal_force>10</optimal_force></CoordinateActuator>
{extra_force}
</objects></ForceSet>
</Model>
</OpenSimDocument>
"#
    )
}

const BODY: &str =
    "<mass>2</mass><mass_center>0 0 0</mass_center><inertia>0.1 0.1 0.1 0 0 0</inertia>";
const SOCKETS: &str = "<socket_parent_frame>ground_offset</socket_parent_frame><socket_child_frame>link_offset</socket_child_frame>";

fn parse(text: &str) -> Result<upright_model::Model, ModelError> {
    parse_str(text, "tiny.osim", ReadOptions::default())
}

#[test]
fn the_template_is_valid() {
    let m = parse(&model("", BODY, SOCKETS)).expect("valid");
    assert_eq!(m.ndof(), 1);
    assert_eq!(m.actuators[0].optimal_force, 10.0);
}

#[test]
fn malformed_xml_names_file_and_line() {
    let text = model("", BODY, SOCKETS).replace("</BodySet>", "</BodySett>");
    match parse(&text) {
        Err(ModelError::Xml { file, line, .. }) => {
            assert_eq!(file, "tiny.osim");
            assert_eq!(line, 9);
        }
        other => panic!("expected an XML error, got {other:?}"),
    }
}

#[test]
fn unsupported_element_is_named_with_its_line() {
    let text = model(
        "<PrescribedForce name=\"push\"><body>link</body></PrescribedForce>",
        BODY,
        SOCKETS,
    );
    let e = parse(&text).expect_err("unsupported");
    let msg = e.to_string();
    assert!(
        msg.contains("PrescribedForce") && msg.contains("push") && msg.contains("tiny.osim:22"),
        "{msg}"
    );
    let m = parse_str(
        &text,
        "tiny.osim",
        ReadOptions {
            skip_unsupported: true,
        },
    )
    .expect("skipped");
    assert_eq!(m.skipped.len(), 1);
    assert_eq!(m.skipped[0].element, "PrescribedForce");
    assert_eq!(m.skipped[0].line, 22);
}

#[test]
fn missing_socket_is_reported() {
    let sockets = "<socket_parent_frame>ground_offset</socket_parent_frame>";
    let e = parse(&model("", BODY, sockets)).expect_err("missing socket");
    assert!(
        matches!(&e, ModelError::Missing { property, .. } if property == "socket_child_frame"),
        "{e}"
    );
    assert!(e.to_string().contains("PinJoint") && e.to_string().contains("'pin'"));
}

#[test]
fn unknown_frame_is_reported() {
    let sockets = "<socket_parent_frame>nowhere</socket_parent_frame><socket_child_frame>link_offset</socket_child_frame>";
    let e = parse(&model("", BODY, sockets)).expect_err("unknown frame");
    assert!(
        matches!(&e, ModelError::NotFound { target, .. } if target == "nowhere"),
        "{e}"
    );
}

#[test]
fn nan_and_negative_mass_are_rejected_with_line() {
    for bad in ["NaN", "-1"] {
        let body = BODY.replace("<mass>2</mass>", &format!("<mass>{bad}</mass>"));
        let e = parse(&model("", &body, SOCKETS)).expect_err("bad mass");
        match &e {
            ModelError::Invalid(d) => {
                assert_eq!(d.property, "mass");
                assert_eq!(d.at.line, 7);
                assert_eq!(&*d.at.file, "tiny.osim");
            }
            other => panic!("{other:?}"),
        }
    }
}

#[test]
fn unknown_coordinate_in_force_is_reported() {
    let f = "<SpringGeneralizedForce name=\"s\"><coordinate>phi</coordinate><stiffness>1</stiffness></SpringGeneralizedForce>";
    let e = parse(&model(f, BODY, SOCKETS)).expect_err("unknown coordinate");
    assert!(e.to_string().contains("coordinate 'phi' not found"), "{e}");
}

#[test]
fn not_a_model() {
    let e = parse("<?xml version=\"1.0\"?><Something/>").expect_err("not a model");
    assert!(matches!(e, ModelError::NotAModel { .. }));
}

#[test]
fn unknown_function_class_is_an_error_not_a_default() {
    let text = model("", BODY, SOCKETS)
        .replace("<PinJoint name=\"pin\">", "<CustomJoint name=\"pin\">")
        .replace(
            "</frames>\n</PinJoint>",
            "</frames>\n<SpatialTransform><TransformAxis name=\"rotation1\"><coordinates>theta</coordinates><axis>0 0 1</axis><SineFunction name=\"function\"/></TransformAxis></SpatialTransform>\n</CustomJoint>",
        );
    let e = parse(&text).expect_err("unknown function");
    assert!(
        matches!(&e, ModelError::Unsupported { element, .. } if element == "SineFunction"),
        "{e}"
    );
    // Even when skipping: a joint's function cannot be skipped.
    assert!(parse_str(
        &text,
        "tiny.osim",
        ReadOptions {
            skip_unsupported: true
        }
    )
    .is_err());
}

//! OpenSim's layouts before 4.0 (document versions 20303 and 30000), read as OpenSim 4.6
//! reads them after upgrading on load.
//!
//! In those files the ground is the BodySet's body named `ground`; each joint sits inside
//! its child body (`<Body><Joint><CustomJoint>`), names its parent body (`parent_body`),
//! places itself by `location_in_parent`/`orientation_in_parent` in the parent and by
//! `location`/`orientation` in the child (OpenSim 4 turns each pair into an offset frame
//! with the same translation and body-fixed XYZ orientation), and lists its coordinates
//! in a `CoordinateSet`. Markers and path points name their body (`<body>`) instead of
//! a frame socket; bodies give their inertia as six scalars.

use super::frames::{Fixed, FrameTable};
use super::xml::{child, elements, name_of, set_objects, text_of, Ctx};
use crate::error::Result;
use crate::math::{Transform, Vec3};
use roxmltree::Node;

/// Name OpenSim's upgrade gives the ground: the BodySet body so named becomes it.
pub(crate) const GROUND: &str = "ground";

/// The joint a pre-4.0 body holds in its `<Joint>` property, if any (the ground's and a
/// free body's are empty).
pub(crate) fn nested_joint<'a, 'input>(body: Node<'a, 'input>) -> Option<Node<'a, 'input>> {
    child(body, "Joint").and_then(|j| elements(j).next())
}

/// True for a joint in the pre-4.0 layout (it names its parent body).
pub(crate) fn is_nested(joint: Node) -> bool {
    child(joint, "parent_body").is_some()
}

/// The body a nested joint moves: the `<Body>` holding its `<Joint>`.
fn owner_body<'a>(joint: Node<'a, '_>) -> Option<&'a str> {
    let wrapper = joint.parent_element()?;
    let body = wrapper.parent_element()?;
    (wrapper.tag_name().name() == "Joint" && body.tag_name().name() == "Body")
        .then(|| name_of(body))
}

/// Parent and child frames of a nested joint.
pub(crate) fn sockets(ctx: &Ctx, table: &FrameTable, n: Node) -> Result<(Fixed, Fixed)> {
    if ctx.bool_or(n, "reverse", false)? {
        return Err(ctx.invalid(
            n,
            "reverse",
            "true",
            "reversed joints are unsupported (expected false)",
        ));
    }
    let parent = text_of(n, "parent_body")
        .filter(|s| !s.is_empty())
        .ok_or_else(|| ctx.missing(n, "parent_body"))?;
    let owner = owner_body(n).ok_or_else(|| ctx.missing(n, "the body holding this joint"))?;
    let (pb, x_pb) = table.resolve(ctx, n, parent, None)?;
    let (cb, x_cb) = table.resolve(ctx, n, owner, None)?;
    let x_pf = frame(ctx, n, "location_in_parent", "orientation_in_parent")?;
    let x_cf = frame(ctx, n, "location", "orientation")?;
    Ok(((pb, x_pb.compose(&x_pf)), (cb, x_cb.compose(&x_cf))))
}

/// The offset frame OpenSim 4.6's upgrade makes of a nested joint's location and
/// orientation pair: it carries them over through text with six significant digits (the
/// 10-DOF model's hip at -0.072437806 is at -0.0724378 in the upgraded model), so they are
/// rounded the same way.
fn frame(ctx: &Ctx, n: Node, location: &str, orientation: &str) -> Result<Transform<f64>> {
    let t = ctx.fixed_or(n, location, [0.0; 3])?.map(six_significant);
    let o = ctx.fixed_or(n, orientation, [0.0; 3])?.map(six_significant);
    Ok(Transform::from_translation_orientation(
        Vec3::from_array(t),
        o,
    ))
}

/// The `<Coordinate>` elements of a nested joint's `CoordinateSet`.
pub(crate) fn coordinates<'a, 'input>(joint: Node<'a, 'input>) -> Vec<Node<'a, 'input>> {
    child(joint, "CoordinateSet")
        .map(set_objects)
        .unwrap_or_default()
}

/// A body's inertia from the six scalars `inertia_xx` .. `inertia_yz` of a pre-4.0 body.
///
/// OpenSim 4.6's upgrade starts from a unit inertia (1, 1, 1, 0, 0, 0) and takes each
/// scalar the body gives (a body without them has a unit inertia: checked with OpenSim),
/// and joins them into its `inertia` property through text with six significant digits
/// (the old file's 0.10423309 is 0.104233 in the upgraded model, as its re-save shows),
/// so the values are rounded the same way: the model is then the one OpenSim simulates
/// when it loads the old file.
pub(crate) fn inertia(ctx: &Ctx, body: Node) -> Result<[f64; 6]> {
    const TAGS: [&str; 6] = [
        "inertia_xx",
        "inertia_yy",
        "inertia_zz",
        "inertia_xy",
        "inertia_xz",
        "inertia_yz",
    ];
    const UNIT: [f64; 6] = [1.0, 1.0, 1.0, 0.0, 0.0, 0.0];
    let mut i = UNIT;
    for ((v, t), d) in i.iter_mut().zip(TAGS).zip(UNIT) {
        *v = six_significant(ctx.f64_or(body, t, d)?);
    }
    Ok(i)
}

/// `x` rounded to six significant digits, as C++'s default stream output writes it.
fn six_significant(x: f64) -> f64 {
    format!("{x:.5e}").parse().unwrap_or(x)
}

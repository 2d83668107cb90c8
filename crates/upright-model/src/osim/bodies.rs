//! `Body` and the wrap objects it carries.

use super::frames::pose;
use super::legacy;
use super::xml::{child, name_of, set_objects, text_of, Ctx};
use crate::body::Body;
use crate::error::Result;
use crate::math::Mat3;
use crate::path::{quadrant, Quadrant, WrapObject, WrapShape};
use roxmltree::Node;

/// True for the body classes the reader knows.
pub(crate) fn is_body(tag: &str) -> bool {
    tag == "Body"
}

/// Mass properties of a body (its joint is filled in by the tree builder).
pub(crate) fn parse_body(ctx: &Ctx, n: Node) -> Result<Body> {
    let mass = ctx.f64_req(n, "mass")?;
    if mass < 0.0 {
        return Err(ctx.invalid(n, "mass", &mass.to_string(), "must not be negative"));
    }
    let com = ctx.vec3_or(n, "mass_center", [0.0; 3])?;
    // A body in the layout before 4.0 (it holds its joint) gives six scalars instead.
    let (i, property) = if child(n, "inertia").is_none() && child(n, "Joint").is_some() {
        (legacy::inertia(ctx, n)?, "inertia_xx")
    } else {
        (ctx.fixed_or(n, "inertia", [0.0; 6])?, "inertia")
    };
    if i[..3].iter().any(|&v| v < 0.0) {
        let text = format!("{} {} {}", i[0], i[1], i[2]);
        return Err(ctx.invalid(n, property, &text, "principal moments must not be negative"));
    }
    Ok(Body {
        name: name_of(n).to_string(),
        mass,
        com,
        inertia: Mat3::inertia(i),
        joint: None,
    })
}

/// The wrap objects listed in a body's (or ground's) `WrapObjectSet`.
pub(crate) fn parse_wraps(ctx: &mut Ctx, n: Node, body: usize) -> Result<Vec<WrapObject>> {
    let mut out = Vec::new();
    let Some(set) = child(n, "WrapObjectSet") else {
        return Ok(out);
    };
    for w in set_objects(set) {
        let shape = match w.tag_name().name() {
            "WrapCylinder" => WrapShape::Cylinder {
                radius: ctx.positive_or(w, "radius", 1.0)?,
                length: ctx.positive_or(w, "length", 1.0)?,
            },
            "WrapSphere" => WrapShape::Sphere {
                radius: ctx.positive_or(w, "radius", 1.0)?,
            },
            "WrapEllipsoid" => WrapShape::Ellipsoid {
                dimensions: ctx.vec3_or(w, "dimensions", [1.0; 3])?,
            },
            _ => {
                ctx.unsupported(w)?;
                continue;
            }
        };
        let text = text_of(w, "quadrant").unwrap_or("all");
        let quadrant = Quadrant::parse(text).ok_or_else(|| {
            ctx.invalid(
                w,
                "quadrant",
                text,
                &format!("unknown quadrant; expected {}", quadrant::ACCEPTED),
            )
        })?;
        out.push(WrapObject {
            name: name_of(w).to_string(),
            body,
            pose: pose(ctx, w, "translation", "xyz_body_rotation")?,
            shape,
            quadrant,
            active: ctx.bool_or(w, "active", true)?,
        });
    }
    Ok(out)
}

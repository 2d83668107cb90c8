//! Contact geometry: `ContactSphere`, `ContactHalfSpace`.

use super::frames::{pose, FrameTable};
use super::xml::{name_of, Ctx};
use crate::error::Result;
use crate::force::{ContactHalfSpace, ContactSphere};
use roxmltree::Node;

/// True for the contact geometry classes the reader knows.
pub(crate) fn is_geometry(tag: &str) -> bool {
    matches!(tag, "ContactSphere" | "ContactHalfSpace")
}

/// A contact geometry element, with its body as a reader index.
pub(crate) enum Geometry {
    Sphere(ContactSphere),
    HalfSpace(ContactHalfSpace),
}

/// Parse a contact geometry element.
pub(crate) fn parse_geometry(ctx: &Ctx, table: &FrameTable, n: Node) -> Result<Geometry> {
    let frame = ctx.str_req(n, "socket_frame")?;
    let (body, x_bf) = table.resolve(ctx, n, frame, None)?;
    let local = pose(ctx, n, "location", "orientation")?;
    let x = x_bf.compose(&local);
    Ok(match n.tag_name().name() {
        "ContactSphere" => Geometry::Sphere(ContactSphere {
            name: name_of(n).to_string(),
            body,
            center: x.p,
            radius: ctx.positive_or(n, "radius", 1.0)?,
        }),
        _ => Geometry::HalfSpace(ContactHalfSpace {
            name: name_of(n).to_string(),
            body,
            pose: x,
        }),
    })
}

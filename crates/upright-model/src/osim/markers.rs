//! The `MarkerSet`: markers on bodies or offset frames (4.x `socket_parent_frame`, before
//! 4.0 `body`).

use super::lookup::Lookup;
use super::xml::{name_of, set_objects, text_of, Ctx};
use crate::error::Result;
use crate::marker::Marker;
use roxmltree::Node;

/// Parse the markers of a `MarkerSet`.
pub(crate) fn parse_markers(ctx: &mut Ctx, look: &Lookup, set: Node) -> Result<Vec<Marker>> {
    let mut out: Vec<Marker> = Vec::new();
    for m in set_objects(set) {
        if m.tag_name().name() != "Marker" {
            ctx.unsupported(m)?;
            continue;
        }
        let name = name_of(m);
        if name.is_empty() {
            return Err(ctx.missing(m, "name"));
        }
        if out.iter().any(|o| o.name == name) {
            return Err(ctx.invalid(m, "name", name, "duplicate marker name"));
        }
        let frame = text_of(m, "socket_parent_frame")
            .filter(|s| !s.is_empty())
            .or_else(|| text_of(m, "body").filter(|s| !s.is_empty()))
            .ok_or_else(|| ctx.missing(m, "socket_parent_frame"))?;
        let (body, x_bf) = look.frame(ctx, m, frame)?;
        let local = ctx.vec3_or(m, "location", [0.0; 3])?;
        out.push(Marker {
            name: name.to_string(),
            body,
            location: x_bf.apply(local),
            fixed: ctx.bool_or(m, "fixed", false)?,
        });
    }
    Ok(out)
}

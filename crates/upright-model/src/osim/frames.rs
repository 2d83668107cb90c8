//! Resolving socket paths to (body, pose in body).

use super::xml::{child, elements, name_of, text_of, Ctx};
use crate::error::Result;
use crate::math::{Transform, Vec3};
use roxmltree::Node;

/// Deepest chain of offset frames followed before giving up (guards cycles).
const MAX_DEPTH: usize = 16;

/// What socket paths can name.
pub(crate) struct FrameTable<'a, 'input> {
    /// Body names by reader index (0: ground).
    pub bodies: Vec<&'a str>,
    /// Joints by name, with their node.
    pub joints: Vec<(&'a str, Node<'a, 'input>)>,
    /// Offset frames listed among the model's components.
    pub model_frames: Vec<Node<'a, 'input>>,
}

/// A frame fixed on a body: the body's reader index and the frame's pose in it.
pub(crate) type Fixed = (usize, Transform<f64>);

impl<'a, 'input> FrameTable<'a, 'input> {
    fn body(&self, name: &str) -> Option<usize> {
        self.bodies.iter().position(|b| *b == name)
    }

    fn joint_frame(
        &self,
        joint: &str,
        frame: &str,
    ) -> Option<(Node<'a, 'input>, Node<'a, 'input>)> {
        let (_, j) = self.joints.iter().find(|(n, _)| *n == joint)?;
        let f = frames_of(*j).find(|f| name_of(*f) == frame)?;
        Some((*j, f))
    }

    /// Resolve `path`, written in element `at`; `owner` is the joint whose frames a bare
    /// name may refer to.
    pub fn resolve(
        &self,
        ctx: &Ctx,
        at: Node,
        path: &str,
        owner: Option<Node<'a, 'input>>,
    ) -> Result<Fixed> {
        self.resolve_depth(ctx, at, path, owner, 0)
    }

    fn resolve_depth(
        &self,
        ctx: &Ctx,
        at: Node,
        path: &str,
        owner: Option<Node<'a, 'input>>,
        depth: usize,
    ) -> Result<Fixed> {
        if depth > MAX_DEPTH {
            return Err(ctx.not_found(at, "frame (offset chain too deep or cyclic)", path));
        }
        let segs: Vec<&str> = path
            .split('/')
            .filter(|s| !s.is_empty() && *s != "." && *s != "..")
            .collect();
        let Some(&last) = segs.last() else {
            return Err(ctx.not_found(at, "frame", path));
        };
        let k = segs.len();
        if k >= 2 && segs[k - 2] == "bodyset" {
            return match self.body(last) {
                Some(b) => Ok((b, Transform::identity())),
                None => Err(ctx.not_found(at, "body", path)),
            };
        }
        if k >= 3 && segs[k - 3] == "jointset" {
            return match self.joint_frame(segs[k - 2], last) {
                Some((j, f)) => self.offset(ctx, f, Some(j), depth),
                None => Err(ctx.not_found(at, "frame", path)),
            };
        }
        if k == 1 && last == self.bodies[0] {
            return Ok((0, Transform::identity()));
        }
        if let Some(j) = owner {
            if let Some(f) = frames_of(j).find(|f| name_of(*f) == last) {
                return self.offset(ctx, f, Some(j), depth);
            }
        }
        if let Some(f) = self.model_frames.iter().find(|f| name_of(**f) == last) {
            return self.offset(ctx, *f, None, depth);
        }
        if let Some(b) = self.body(last) {
            return Ok((b, Transform::identity()));
        }
        Err(ctx.not_found(at, "frame", path))
    }

    /// Pose of a `PhysicalOffsetFrame` in the body it is ultimately fixed on.
    fn offset(
        &self,
        ctx: &Ctx,
        f: Node,
        owner: Option<Node<'a, 'input>>,
        depth: usize,
    ) -> Result<Fixed> {
        let parent = match text_of(f, "socket_parent") {
            Some(p) if !p.is_empty() => p,
            _ => return Err(ctx.missing(f, "socket_parent")),
        };
        let (body, x_bp) = self.resolve_depth(ctx, f, parent, owner, depth + 1)?;
        let x_pf = pose(ctx, f, "translation", "orientation")?;
        Ok((body, x_bp.compose(&x_pf)))
    }
}

/// The offset frames a joint owns (`<frames>`).
pub(crate) fn frames_of<'a, 'input>(j: Node<'a, 'input>) -> impl Iterator<Item = Node<'a, 'input>> {
    child(j, "frames").into_iter().flat_map(elements)
}

/// A pose from a translation and a body-fixed XYZ orientation property.
pub(crate) fn pose(
    ctx: &Ctx,
    n: Node,
    translation: &str,
    orientation: &str,
) -> Result<Transform<f64>> {
    let t: Vec3<f64> = ctx.vec3_or(n, translation, [0.0; 3])?;
    let o = ctx.fixed_or(n, orientation, [0.0; 3])?;
    Ok(Transform::from_translation_orientation(t, o))
}

//! The length of a `GeometryPath` at given kinematics: active points, then wraps.
//!
//! The path is built as OpenSim's `GeometryPath` builds it (opensim-core 4.6,
//! `GeometryPath::computePath` and `applyWrapObjects`): the active points in order, then
//! each `PathWrap` in turn wraps the one segment of its point range that suits it best
//! (the first segment whose straight line crosses the object, else the wrapped segment
//! that lengthens the path least), inserting its two tangent points. Segments between
//! the two tangent points of one wrap are skipped. With two or more wraps the tangent
//! points of one are end points for the others, so the wraps are recomputed in turn until
//! the length settles: OpenSim stops after 8 passes or a change under 0.5 mm; here the
//! passes run until the change is under [`SETTLED`] (at most [`MAX_PASSES`]), so the
//! result is the path consistent over all its wraps rather than an early pass.
//!
//! Every decision (which points are active, which segment wraps, on which side) is taken
//! on real parts; the geometry itself is computed in the scalar `S`, so derivatives in
//! dual numbers are exact within a decision branch.

use super::cylinder::{wrap_cylinder, CylinderWrap, Geodesic};
use super::{GeometryPath, PathPoint, PathPointKind, WrapShape};
use crate::dynamics::Kinematics;
use crate::math::Vec3;
use crate::model::Model;
use upright_scalar::Scalar;

/// Change in length (m) under which the passes over several wraps stop.
pub const SETTLED: f64 = 1e-12;
/// Most passes over several wraps.
pub const MAX_PASSES: usize = 50;
/// Margin (rad or m) OpenSim allows outside a `ConditionalPathPoint`'s range.
const CONDITIONAL_MARGIN: f64 = 1e-5;

/// What a node of the current path is.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Kind<S> {
    /// A path point (index into [`GeometryPath::points`]).
    Point(usize),
    /// First tangent point of a wrap (index into [`GeometryPath::wraps`]).
    WrapStart(usize),
    /// Second tangent point of a wrap, with the length on the surface before it.
    WrapEnd(usize, S),
}

/// A node of the current path: its ground position and what it is.
#[derive(Clone, Copy, Debug)]
struct Node<S> {
    pos: Vec3<S>,
    kind: Kind<S>,
}

impl<S> Node<S> {
    fn wrap(&self) -> Option<usize> {
        match self.kind {
            Kind::Point(_) => None,
            Kind::WrapStart(w) | Kind::WrapEnd(w, _) => Some(w),
        }
    }
}

/// Outcome of a wrap on the last segment it tried (OpenSim orders two wraps by it).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Tried {
    Nothing,
    Inside,
    Wrapped,
}

/// True if the point is part of the path at these coordinate values (`q`: every
/// coordinate, as [`Kinematics::state`]).
fn is_active<S: Scalar>(p: &PathPoint, q: &[S]) -> bool {
    match &p.kind {
        PathPointKind::Conditional { coordinate, range } => {
            let v = q[*coordinate].value();
            v >= range[0] - CONDITIONAL_MARGIN && v <= range[1] + CONDITIONAL_MARGIN
        }
        _ => true,
    }
}

/// Ground position of a path point.
fn position<S: Scalar>(p: &PathPoint, kin: &Kinematics<S>) -> Vec3<S> {
    let pose = &kin.bodies[p.body].pose;
    match &p.kind {
        PathPointKind::Moving {
            components,
            frame,
            local,
        } => {
            let mut c = [S::cst(local.x), S::cst(local.y), S::cst(local.z)];
            for (k, comp) in components.iter().enumerate() {
                if let Some((coord, f)) = comp {
                    c[k] = f.value(kin.state.q[*coord]);
                }
            }
            let in_body = frame.r.apply(Vec3::new(c[0], c[1], c[2])) + Vec3::cst(frame.p);
            pose.apply(in_body)
        }
        _ => pose.apply_f(p.location),
    }
}

fn distance<S: Scalar>(a: Vec3<S>, b: Vec3<S>) -> S {
    (b - a).norm_sqr().sqrt()
}

fn total<S: Scalar>(nodes: &[Node<S>]) -> S {
    let mut len = S::zero();
    for pair in nodes.windows(2) {
        len += match (pair[0].kind, pair[1].kind) {
            (Kind::WrapStart(a), Kind::WrapEnd(b, arc)) if a == b => arc,
            _ => distance(pair[0].pos, pair[1].pos),
        };
    }
    len
}

/// Length (m) of `path` (a path of `model`) at the kinematics `kin` (from
/// [`kinematics`](crate::dynamics::kinematics) of the same model: body poses and every
/// coordinate's value, coupled ones included).
///
/// Generic over the scalar: with dual numbers seeded on the generalised coordinates, the
/// derivative part is `dL/dq`, exact, through couplers, moving points and wraps.
///
/// Wraps over shapes other than cylinders are ignored (the reader refuses them).
///
/// # Panics
/// If the path names points, coordinates or wrap objects the model does not have, or its
/// wrap ranges run past its points: the reader guarantees all of these, so this concerns
/// only paths built or edited by hand.
pub fn path_length<S: Scalar>(model: &Model, path: &GeometryPath, kin: &Kinematics<S>) -> S {
    let q = &kin.state.q;
    let active: Vec<bool> = path.points.iter().map(|p| is_active(p, q)).collect();
    let mut nodes: Vec<Node<S>> = path
        .points
        .iter()
        .enumerate()
        .filter(|(i, _)| active[*i])
        .map(|(i, p)| Node {
            pos: position(p, kin),
            kind: Kind::Point(i),
        })
        .collect();
    if !path.wraps.is_empty() && nodes.len() > 1 {
        apply_wraps(model, path, kin, &active, &mut nodes);
    }
    total(&nodes)
}

fn apply_wraps<S: Scalar>(
    model: &Model,
    path: &GeometryPath,
    kin: &Kinematics<S>,
    active: &[bool],
    nodes: &mut Vec<Node<S>>,
) {
    let n = path.wraps.len();
    let passes = if n < 2 { 1 } else { MAX_PASSES };
    let mut order: Vec<usize> = (0..n).collect();
    let mut tried = vec![Tried::Nothing; n];
    let mut last = f64::INFINITY;
    for pass in 0..passes {
        for (slot, &w) in order.iter().enumerate() {
            nodes.retain(|nd| nd.wrap() != Some(w));
            tried[slot] = Tried::Nothing;
            if !wrap_one(model, path, kin, active, nodes, w, &mut tried[slot]) {
                return;
            }
        }
        let len = total(nodes).value();
        if (len - last).abs() < SETTLED {
            break;
        }
        last = len;
        if pass == 0 && n > 1 && tried[0] == Tried::Nothing && tried[1] == Tried::Inside {
            // As OpenSim: the second wrap failed with an end inside it and the first
            // did not wrap; try them the other way round.
            order.swap(0, 1);
            nodes.retain(|nd| nd.wrap() != Some(0));
        }
    }
}

/// Wrap `w` over its best segment. False when its point range holds no active point
/// (OpenSim then stops wrapping the path altogether).
fn wrap_one<S: Scalar>(
    model: &Model,
    path: &GeometryPath,
    kin: &Kinematics<S>,
    active: &[bool],
    nodes: &mut Vec<Node<S>>,
    w: usize,
    tried: &mut Tried,
) -> bool {
    let pw = &path.wraps[w];
    let wo = &model.wrap_objects[pw.wrap_object];
    if !wo.active {
        return true;
    }
    let [first, last] = pw.range;
    let Some(jf) = (first..=last).find(|&j| active[j]) else {
        return false;
    };
    let Some(jr) = (first..=last).rev().find(|&j| active[j]) else {
        return false;
    };
    let find = |j: usize| nodes.iter().position(|nd| nd.kind == Kind::Point(j));
    let (Some(start), Some(end)) = (find(jf), find(jr)) else {
        return false;
    };
    // The reader accepts only cylinders in paths.
    let WrapShape::Cylinder { radius, length } = wo.shape else {
        return true;
    };
    let x_gw = kin.bodies[wo.body].pose.compose_f(&wo.pose);
    let x_wg = x_gw.inverse();
    let mut best: Option<(usize, Geodesic<S>)> = None;
    let mut least = f64::INFINITY;
    for a in start..end {
        let (na, nb) = (nodes[a], nodes[a + 1]);
        if na.wrap().is_some() && na.wrap() == nb.wrap() {
            continue;
        }
        let p1 = x_wg.apply(na.pos);
        let p2 = x_wg.apply(nb.pos);
        match wrap_cylinder(p1, p2, radius, length, wo.quadrant) {
            CylinderWrap::None => *tried = Tried::Nothing,
            CylinderWrap::Inside => *tried = Tried::Inside,
            CylinderWrap::Wrapped(g) => {
                *tried = Tried::Wrapped;
                if g.mandatory {
                    best = Some((a, g));
                    break;
                }
                let (ga, gb) = (na.pos.value(), nb.pos.value());
                let (t1, t2) = (x_gw.apply(g.t1).value(), x_gw.apply(g.t2).value());
                let change = (t1 - ga).norm() + g.arc.value() + (gb - t2).norm() - (gb - ga).norm();
                if change < least {
                    least = change;
                    best = Some((a, g));
                }
            }
        }
    }
    if let Some((a, g)) = best {
        let start = Node {
            pos: x_gw.apply(g.t1),
            kind: Kind::WrapStart(w),
        };
        let end = Node {
            pos: x_gw.apply(g.t2),
            kind: Kind::WrapEnd(w, g.arc),
        };
        nodes.insert(a + 1, start);
        nodes.insert(a + 2, end);
    }
    true
}

//! Joints and their coordinates.

use super::frames::{Fixed, FrameTable};
use super::functions::{find_function, parse_function};
use super::legacy;
use super::xml::{child, elements, name_of, text_of, Ctx};
use crate::coordinate::Coordinate;
use crate::error::Result;
use crate::function::{Constant, Function, Linear};
use crate::joint::{Joint, JointKind, SpatialTransform, TransformAxis, MAX_JOINT_DOFS};
use crate::math::Vec3;
use roxmltree::Node;

/// True for the joint classes the reader knows.
pub(crate) fn is_joint(tag: &str) -> bool {
    matches!(
        tag,
        "PinJoint" | "PlanarJoint" | "WeldJoint" | "CustomJoint"
    )
}

/// A joint as read, with reader body indices.
pub(crate) struct RawJoint<'a, 'input> {
    pub node: Node<'a, 'input>,
    pub name: String,
    pub kind: JointKind,
    pub parent: Fixed,
    pub child: Fixed,
    pub coordinates: Vec<Coordinate>,
}

/// The two frames a joint connects.
pub(crate) fn sockets(ctx: &Ctx, table: &FrameTable, n: Node) -> Result<(Fixed, Fixed)> {
    let p = text_of(n, "socket_parent_frame").filter(|s| !s.is_empty());
    let c = text_of(n, "socket_child_frame").filter(|s| !s.is_empty());
    let p = p.ok_or_else(|| ctx.missing(n, "socket_parent_frame"))?;
    let c = c.ok_or_else(|| ctx.missing(n, "socket_child_frame"))?;
    Ok((
        table.resolve(ctx, n, p, Some(n))?,
        table.resolve(ctx, n, c, Some(n))?,
    ))
}

/// Parse a joint element.
pub(crate) fn parse_joint<'a, 'input>(
    ctx: &Ctx,
    table: &FrameTable<'a, 'input>,
    n: Node<'a, 'input>,
) -> Result<RawJoint<'a, 'input>> {
    let nested = legacy::is_nested(n);
    let (parent, child_frame) = if nested {
        legacy::sockets(ctx, table, n)?
    } else {
        sockets(ctx, table, n)?
    };
    let coords: Vec<Node> = if nested {
        legacy::coordinates(n)
    } else {
        child(n, "coordinates")
            .map(|c| elements(c).collect())
            .unwrap_or_default()
    };
    let mut coordinates = Vec::with_capacity(coords.len());
    for c in &coords {
        if c.tag_name().name() != "Coordinate" {
            return Err(ctx.invalid(
                n,
                "coordinates",
                c.tag_name().name(),
                "expected <Coordinate> elements",
            ));
        }
        coordinates.push(parse_coordinate(ctx, *c)?);
    }
    let kind = match n.tag_name().name() {
        "WeldJoint" => JointKind::Weld,
        "PinJoint" => JointKind::Pin,
        "PlanarJoint" => JointKind::Planar,
        _ => JointKind::Custom(Box::new(parse_transform(ctx, n, &coordinates)?)),
    };
    let need = Joint::required_dofs(&kind);
    if let Some(k) = need {
        if k != coordinates.len() {
            return Err(ctx.invalid(
                n,
                "coordinates",
                &coordinates.len().to_string(),
                &format!("this joint needs {k} coordinates"),
            ));
        }
    }
    if coordinates.len() > MAX_JOINT_DOFS {
        return Err(ctx.invalid(
            n,
            "coordinates",
            &coordinates.len().to_string(),
            "at most 6 coordinates",
        ));
    }
    Ok(RawJoint {
        node: n,
        name: name_of(n).to_string(),
        kind,
        parent,
        child: child_frame,
        coordinates,
    })
}

fn parse_coordinate(ctx: &Ctx, c: Node) -> Result<Coordinate> {
    let range = ctx.fixed_or(c, "range", [-std::f64::consts::PI, std::f64::consts::PI])?;
    if range[0] > range[1] {
        return Err(ctx.invalid(
            c,
            "range",
            &format!("{} {}", range[0], range[1]),
            "minimum exceeds maximum",
        ));
    }
    Ok(Coordinate {
        name: name_of(c).to_string(),
        joint: 0,
        index_in_joint: 0,
        default_value: ctx.f64_or(c, "default_value", 0.0)?,
        default_speed: ctx.f64_or(c, "default_speed_value", 0.0)?,
        range,
        clamped: ctx.bool_or(c, "clamped", false)?,
        locked: ctx.bool_or(c, "locked", false)?,
        motion: crate::coordinate::MotionType::Rotational,
    })
}

const AXIS_TAGS: [&str; 6] = [
    "rotation1",
    "rotation2",
    "rotation3",
    "translation1",
    "translation2",
    "translation3",
];

fn parse_transform(ctx: &Ctx, n: Node, coords: &[Coordinate]) -> Result<SpatialTransform> {
    let Some(st) = child(n, "SpatialTransform") else {
        return Err(ctx.missing(n, "SpatialTransform"));
    };
    let defaults = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    let mut axes = Vec::with_capacity(6);
    for (k, tag) in AXIS_TAGS.iter().enumerate() {
        let ax =
            elements(st).find(|a| a.tag_name().name() == "TransformAxis" && name_of(*a) == *tag);
        let Some(ax) = ax else {
            axes.push(TransformAxis {
                axis: Vec3::from_array(defaults[k % 3]),
                coordinate: None,
                function: Function::Constant(Constant { value: 0.0 }),
            });
            continue;
        };
        let v = ctx.vec3_or(ax, "axis", defaults[k % 3])?;
        let norm = v.norm();
        if norm.is_nan() || norm <= 1e-12 {
            return Err(ctx.invalid(
                ax,
                "axis",
                &format!("{} {} {}", v.x, v.y, v.z),
                "axis must be non-zero",
            ));
        }
        let names: Vec<&str> = text_of(ax, "coordinates")
            .unwrap_or("")
            .split_whitespace()
            .collect();
        if names.len() > 1 {
            return Err(ctx.invalid(
                ax,
                "coordinates",
                &names.join(" "),
                "functions of several coordinates are unsupported",
            ));
        }
        let coordinate = match names.first() {
            None => None,
            Some(name) => match coords.iter().position(|c| c.name == *name) {
                Some(i) => Some(i),
                None => return Err(ctx.not_found(ax, "coordinate of this joint", name)),
            },
        };
        let function = match (find_function(ax), coordinate) {
            (Some(f), _) => parse_function(ctx, f)?,
            (None, Some(_)) => Function::Linear(Linear {
                slope: 1.0,
                intercept: 0.0,
            }),
            (None, None) => Function::Constant(Constant { value: 0.0 }),
        };
        axes.push(TransformAxis {
            axis: v.scale_f(1.0 / norm),
            coordinate,
            function,
        });
    }
    let axes: [TransformAxis; 6] = match axes.try_into() {
        Ok(a) => a,
        Err(_) => return Err(ctx.missing(st, "TransformAxis")),
    };
    Ok(SpatialTransform {
        axes,
        n_coordinates: coords.len(),
    })
}

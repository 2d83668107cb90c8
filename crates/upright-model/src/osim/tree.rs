//! Assembling the parsed parts into a model: the body tree, coordinates and forces.

use super::bodies::{parse_body, parse_wraps};
use super::constraints::{parse_coupler, simbody_constraints_before};
use super::contact::{parse_geometry, Geometry};
use super::forces::{parse_force, ParsedForce};
use super::frames::FrameTable;
use super::joints::{parse_joint, RawJoint};
use super::lookup::Lookup;
use super::markers::parse_markers;
use super::muscles::{is_muscle, parse_muscle};
use super::xml::{name_of, Ctx};
use super::Parts;
use crate::body::Body;
use crate::coordinate::MotionType;
use crate::error::{ModelError, Result};
use crate::force::FrictionModel;
use crate::joint::Joint;
use crate::math::{Mat3, Vec3};
use crate::model::Model;
use roxmltree::Node;

/// Standard gravity when a model does not set it (m/s²).
const DEFAULT_GRAVITY: [f64; 3] = [0.0, -9.80665, 0.0];

fn topology(ctx: &Ctx, message: String) -> ModelError {
    ModelError::Topology {
        file: ctx.file.to_string(),
        message,
    }
}

/// Order bodies parents-first from ground; returns reader indices in order and, for
/// each, the joint moving it.
fn order_tree(
    ctx: &Ctx,
    names: &[&str],
    joints: &[RawJoint],
) -> Result<(Vec<usize>, Vec<Option<usize>>)> {
    let nb = names.len();
    let mut joint_of: Vec<Option<usize>> = vec![None; nb];
    for (j, rj) in joints.iter().enumerate() {
        let (p, c) = (rj.parent.0, rj.child.0);
        if c == 0 {
            return Err(topology(
                ctx,
                format!(
                    "joint '{}' (line {}) has ground as its child; reversed joints are unsupported",
                    rj.name,
                    ctx.loc(rj.node).line
                ),
            ));
        }
        if p == c {
            return Err(topology(
                ctx,
                format!("joint '{}' connects body '{}' to itself", rj.name, names[c]),
            ));
        }
        if let Some(other) = joint_of[c] {
            return Err(topology(
                ctx,
                format!(
                    "body '{}' is the child of both '{}' and '{}' (closed loops are unsupported)",
                    names[c], joints[other].name, rj.name
                ),
            ));
        }
        joint_of[c] = Some(j);
    }
    let mut order = vec![0usize];
    let mut k = 0;
    while k < order.len() {
        let b = order[k];
        for rj in joints {
            if rj.parent.0 == b {
                order.push(rj.child.0);
            }
        }
        k += 1;
        if order.len() > nb {
            return Err(topology(ctx, "the joints form a loop".to_string()));
        }
    }
    if let Some(b) = (1..nb).find(|b| !order.contains(b)) {
        return Err(topology(
            ctx,
            format!("body '{}' is not connected to ground by joints", names[b]),
        ));
    }
    Ok((order, joint_of))
}

/// Build the model.
pub(crate) fn build<'a, 'input>(
    ctx: &mut Ctx<'a, 'input>,
    model: Node<'a, 'input>,
    parts: Parts<'a, 'input>,
) -> Result<Model> {
    let ground_name = parts
        .ground
        .map(name_of)
        .filter(|s| !s.is_empty())
        .unwrap_or("ground");
    let mut names = vec![ground_name];
    let mut raw_bodies = vec![Body {
        name: ground_name.to_string(),
        mass: 0.0,
        com: Vec3::zero(),
        inertia: Mat3::inertia([0.0; 6]),
        joint: None,
    }];
    for &b in &parts.bodies {
        let name = name_of(b);
        if names.contains(&name) {
            return Err(ctx.invalid(b, "name", name, "duplicate body name"));
        }
        names.push(name);
        raw_bodies.push(parse_body(ctx, b)?);
    }
    let table = FrameTable {
        bodies: names.clone(),
        joints: parts.joints.iter().map(|j| (name_of(*j), *j)).collect(),
        model_frames: parts.frames.clone(),
    };
    let mut raw_joints = Vec::with_capacity(parts.joints.len());
    for &j in &parts.joints {
        raw_joints.push(parse_joint(ctx, &table, j)?);
    }
    let (order, joint_of) = order_tree(ctx, &names, &raw_joints)?;
    let mut remap = vec![0usize; names.len()];
    for (new, &old) in order.iter().enumerate() {
        remap[old] = new;
    }
    let mut bodies = Vec::with_capacity(order.len());
    let mut joints: Vec<Joint> = Vec::with_capacity(order.len().saturating_sub(1));
    let mut coordinates = Vec::new();
    for &old in &order {
        let mut body = raw_bodies[old].clone();
        if let Some(j) = joint_of[old] {
            let rj = &raw_joints[j];
            let ji = joints.len();
            body.joint = Some(ji);
            let mut joint = Joint {
                name: rj.name.clone(),
                kind: rj.kind.clone(),
                parent: remap[rj.parent.0],
                child: remap[rj.child.0],
                x_pf: rj.parent.1,
                x_bm: rj.child.1,
                coordinates: Vec::new(),
            };
            for (k, c) in rj.coordinates.iter().enumerate() {
                let mut c = c.clone();
                if coordinates
                    .iter()
                    .any(|o: &crate::coordinate::Coordinate| o.name == c.name)
                {
                    return Err(ctx.invalid(
                        rj.node,
                        "coordinates",
                        &c.name,
                        "duplicate coordinate name",
                    ));
                }
                c.joint = ji;
                c.index_in_joint = k;
                c.motion = joint.motion_type(k);
                joint.coordinates.push(coordinates.len());
                coordinates.push(c);
            }
            joints.push(joint);
        }
        bodies.push(body);
    }
    // OpenSim's CoordinateSet order: joints as the file lists them.
    let coordinate_file_order: Vec<usize> = raw_joints
        .iter()
        .flat_map(|rj| rj.coordinates.iter())
        .filter_map(|c| coordinates.iter().position(|o| o.name == c.name))
        .collect();
    let gravity = ctx.vec3_or(model, "gravity", DEFAULT_GRAVITY)?;
    // Wrap objects on ground and bodies.
    let mut wrap_objects = Vec::new();
    if let Some(g) = parts.ground {
        wrap_objects.extend(parse_wraps(ctx, g, 0)?);
    }
    for (i, &b) in parts.bodies.iter().enumerate() {
        wrap_objects.extend(parse_wraps(ctx, b, remap[i + 1])?);
    }
    // Contact geometry.
    let (mut spheres, mut half_spaces) = (Vec::new(), Vec::new());
    for &g in &parts.geometry {
        match parse_geometry(ctx, &table, g)? {
            Geometry::Sphere(mut s) => {
                s.body = remap[s.body];
                spheres.push(s);
            }
            Geometry::HalfSpace(mut h) => {
                h.body = remap[h.body];
                half_spaces.push(h);
            }
        }
    }
    let look = Lookup {
        table: &table,
        remap,
        coordinates: coordinates
            .iter()
            .map(|c| (c.name.clone(), c.motion == MotionType::Rotational))
            .collect(),
        spheres: spheres.iter().map(|s| s.name.clone()).collect(),
        half_spaces: half_spaces.iter().map(|h| h.name.clone()).collect(),
        wraps: wrap_objects
            .iter()
            .map(|w| (w.name.clone(), w.shape.class()))
            .collect(),
    };
    let mut couplers = Vec::new();
    let first_constraint = simbody_constraints_before(&parts.joints);
    for &c in &parts.constraints {
        if let Some(cp) = parse_coupler(ctx, &look, c, first_constraint)? {
            if couplers.iter().any(|o: &crate::coupler::Coupler| {
                o.dependent == cp.dependent
                    || o.dependent == cp.independent
                    || o.independent == cp.dependent
            }) {
                return Err(ctx.invalid(
                    c,
                    "dependent_coordinate_name",
                    &coordinates[cp.dependent].name,
                    "chained or repeated couplers are unsupported",
                ));
            }
            couplers.push(cp);
        }
    }
    let (mut actuators, mut springs, mut limit_forces, mut contacts, mut muscles) =
        (vec![], vec![], vec![], vec![], vec![]);
    let mut expression_forces = vec![];
    for &f in &parts.forces {
        if is_muscle(f.tag_name().name()) {
            if let Some(m) = parse_muscle(ctx, &look, f)? {
                muscles.push(m);
            }
            continue;
        }
        match parse_force(ctx, &look, f)? {
            Some(ParsedForce::Actuator(a)) => actuators.push(a),
            Some(ParsedForce::Spring(s)) => springs.push(s),
            Some(ParsedForce::Limit(l)) => limit_forces.push(l),
            Some(ParsedForce::Expression(e)) => expression_forces.push(e),
            Some(ParsedForce::Contact(c)) => contacts.push(c),
            None => {}
        }
    }
    let markers = match parts.markers {
        Some(set) => parse_markers(ctx, &look, set)?,
        None => Vec::new(),
    };
    let mut m = Model {
        name: name_of(model).to_string(),
        file: ctx.file.to_string(),
        gravity,
        bodies,
        joints,
        coordinates,
        couplers,
        actuators,
        springs,
        limit_forces,
        expression_forces,
        spheres,
        half_spaces,
        contacts,
        muscles,
        wrap_objects,
        markers,
        coordinate_file_order,
        skipped: std::mem::take(&mut ctx.skipped),
        friction: FrictionModel::default(),
        dofs: Vec::new(),
        dof_of: Vec::new(),
        coupler_of: Vec::new(),
    };

    m.reindex();
    Ok(m)
}

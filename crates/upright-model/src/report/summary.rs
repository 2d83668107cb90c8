//! What a model holds, as a serialisable summary.

use crate::coordinate::MotionType;
use crate::force::FrictionModel;
use crate::joint::JointKind;
use crate::model::{Model, SkippedElement};
use serde::Serialize;

/// A body and its mass.
#[derive(Clone, Debug, Serialize)]
pub struct BodyInfo {
    /// Name.
    pub name: String,
    /// Mass (kg).
    pub mass: f64,
}

/// A coordinate.
#[derive(Clone, Debug, Serialize)]
pub struct CoordinateInfo {
    /// Name.
    pub name: String,
    /// Range `[min, max]` (rad or m).
    pub range: [f64; 2],
    /// Default value (rad or m).
    pub default: f64,
    /// OpenSim motion type.
    pub motion: MotionType,
    /// Locked flag of the file.
    pub locked: bool,
    /// Clamped flag of the file.
    pub clamped: bool,
    /// For a coupled (dependent) coordinate: the coordinate it follows.
    pub coupled_to: Option<String>,
}

/// A joint.
#[derive(Clone, Debug, Serialize)]
pub struct JointInfo {
    /// Name.
    pub name: String,
    /// OpenSim class (`PinJoint`, ...).
    pub kind: &'static str,
    /// Parent body.
    pub parent: String,
    /// Child body.
    pub child: String,
    /// Its coordinates.
    pub coordinates: Vec<CoordinateInfo>,
}

/// A coordinate actuator.
#[derive(Clone, Debug, Serialize)]
pub struct ActuatorInfo {
    /// Name.
    pub name: String,
    /// Coordinate driven.
    pub coordinate: String,
    /// Optimal force (N or N·m per unit control).
    pub optimal_force: f64,
    /// Control bounds.
    pub control_range: [f64; 2],
}

/// A passive force or a muscle.
#[derive(Clone, Debug, Serialize)]
pub struct ForceInfo {
    /// Name.
    pub name: String,
    /// OpenSim class.
    pub kind: String,
    /// What it acts on (coordinate, or path description).
    pub acts_on: String,
    /// Whether upright applies it (muscles: not yet).
    pub applied: bool,
    /// The formula of an `ExpressionBasedCoordinateForce` (absent for other forces).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub expression: Option<String>,
}

/// A contact pair.
#[derive(Clone, Debug, Serialize)]
pub struct ContactInfo {
    /// Pair name.
    pub name: String,
    /// Sphere name.
    pub sphere: String,
    /// Body carrying the sphere.
    pub body: String,
    /// Sphere radius (m).
    pub radius: f64,
    /// Half-space name.
    pub half_space: String,
}

/// A marker.
#[derive(Clone, Debug, Serialize)]
pub struct MarkerInfo {
    /// Name.
    pub name: String,
    /// Body it is fixed on.
    pub body: String,
    /// Position in the body's frame (m).
    pub location: [f64; 3],
    /// OpenSim's `fixed` flag (marker placement may not move it).
    pub fixed: bool,
}

/// Everything `model info` prints.
#[derive(Clone, Debug, Serialize)]
pub struct ModelSummary {
    /// Model name.
    pub name: String,
    /// Source file.
    pub file: String,
    /// Total mass (kg).
    pub total_mass: f64,
    /// Gravity (m/s²).
    pub gravity: [f64; 3],
    /// Generalised coordinates, in state order.
    pub dofs: Vec<String>,
    /// Bodies (ground excluded).
    pub bodies: Vec<BodyInfo>,
    /// Joints.
    pub joints: Vec<JointInfo>,
    /// Actuators.
    pub actuators: Vec<ActuatorInfo>,
    /// Passive forces and muscles.
    pub forces: Vec<ForceInfo>,
    /// Contact pairs.
    pub contacts: Vec<ContactInfo>,
    /// Friction model of the contact pairs.
    pub friction: FrictionModel,
    /// Markers.
    pub markers: Vec<MarkerInfo>,
    /// Elements skipped as unsupported.
    pub unsupported: Vec<SkippedElement>,
    /// Notes (e.g. that muscles apply no force yet).
    pub notes: Vec<String>,
}

fn kind_name(k: &JointKind) -> &'static str {
    match k {
        JointKind::Weld => "WeldJoint",
        JointKind::Pin => "PinJoint",
        JointKind::Planar => "PlanarJoint",
        JointKind::Custom(_) => "CustomJoint",
    }
}

/// Summarise a model.
pub fn summary(m: &Model) -> ModelSummary {
    let cname = |c: usize| m.coordinates[c].name.clone();
    let bname = |b: usize| m.bodies[b].name.clone();
    let joints = m
        .joints
        .iter()
        .map(|j| JointInfo {
            name: j.name.clone(),
            kind: kind_name(&j.kind),
            parent: bname(j.parent),
            child: bname(j.child),
            coordinates: j
                .coordinates
                .iter()
                .map(|&c| {
                    let co = &m.coordinates[c];
                    CoordinateInfo {
                        name: co.name.clone(),
                        range: co.range,
                        default: co.default_value,
                        motion: co.motion,
                        locked: co.locked,
                        clamped: co.clamped,
                        coupled_to: m.coupler_of[c].map(|k| cname(m.couplers[k].independent)),
                    }
                })
                .collect(),
        })
        .collect();
    let mut forces: Vec<ForceInfo> = Vec::new();
    for s in &m.springs {
        forces.push(ForceInfo {
            name: s.name.clone(),
            kind: "SpringGeneralizedForce".into(),
            acts_on: cname(s.coordinate),
            applied: true,
            expression: None,
        });
    }
    for l in &m.limit_forces {
        forces.push(ForceInfo {
            name: l.name.clone(),
            kind: "CoordinateLimitForce".into(),
            acts_on: cname(l.coordinate),
            applied: true,
            expression: None,
        });
    }
    for e in &m.expression_forces {
        forces.push(ForceInfo {
            name: e.name.clone(),
            kind: "ExpressionBasedCoordinateForce".into(),
            acts_on: cname(e.coordinate),
            applied: true,
            expression: Some(e.expression().text().to_string()),
        });
    }
    for mu in &m.muscles {
        forces.push(ForceInfo {
            name: mu.name.clone(),
            kind: format!("{:?}Muscle", mu.kind),
            acts_on: format!(
                "path of {} points, {} wraps",
                mu.path.points.len(),
                mu.path.wraps.len()
            ),
            applied: false,
            expression: None,
        });
    }
    let mut notes = Vec::new();
    if !m.muscles.is_empty() {
        notes.push(format!(
            "{} muscles are read but apply no force yet",
            m.muscles.len()
        ));
    }
    ModelSummary {
        name: m.name.clone(),
        file: m.file.clone(),
        total_mass: m.total_mass(),
        gravity: m.gravity.to_array(),
        dofs: m.dof_names().into_iter().map(String::from).collect(),
        bodies: m
            .bodies
            .iter()
            .skip(1)
            .map(|b| BodyInfo {
                name: b.name.clone(),
                mass: b.mass,
            })
            .collect(),
        joints,
        actuators: m
            .actuators
            .iter()
            .map(|a| ActuatorInfo {
                name: a.name.clone(),
                coordinate: cname(a.coordinate),
                optimal_force: a.optimal_force,
                control_range: a.control_range,
            })
            .collect(),
        forces,
        contacts: m
            .contacts
            .iter()
            .map(|c| {
                let s = &m.spheres[c.sphere];
                ContactInfo {
                    name: c.name.clone(),
                    sphere: s.name.clone(),
                    body: bname(s.body),
                    radius: s.radius,
                    half_space: m.half_spaces[c.half_space].name.clone(),
                }
            })
            .collect(),
        friction: m.friction,
        markers: m
            .markers
            .iter()
            .map(|k| MarkerInfo {
                name: k.name.clone(),
                body: bname(k.body),
                location: k.location.to_array(),
                fixed: k.fixed,
            })
            .collect(),
        unsupported: m.skipped.clone(),
        notes,
    }
}

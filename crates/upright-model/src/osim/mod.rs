//! Reading OpenSim `.osim` files: the 4.x layout, and the layouts before 4.0 (document
//! versions 20303 and 30000) as OpenSim 4.6 upgrades them on load (`legacy.rs`).
//!
//! The reader walks the model's sets (`BodySet`, `JointSet`, `ConstraintSet`, `ForceSet`,
//! `ContactGeometrySet`) and its `components` list. A component of a class upright does
//! not support is an error naming its class, name and line, unless
//! [`ReadOptions::skip_unsupported`] is set (then it is listed in [`Model::skipped`]).
//! Properties upright does not use (display, appearance, legacy tags) are ignored.

mod bodies;
mod constraints;
mod contact;
mod dgf;
mod forces;
mod frames;
mod functions;
mod joints;
mod legacy;
mod lookup;
mod markers;
mod muscles;
mod tree;
mod xml;

use crate::error::{ModelError, Result};
use crate::model::Model;
use roxmltree::{Document, Node};
use xml::{child, elements, set_objects, Ctx};

/// Options of the reader.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ReadOptions {
    /// Skip (and list) unsupported elements instead of failing on the first.
    pub skip_unsupported: bool,
}

/// Read a model from an `.osim` file.
pub fn read_file(path: impl AsRef<std::path::Path>, options: ReadOptions) -> Result<Model> {
    let path = path.as_ref();
    let shown = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|source| ModelError::Io {
        path: shown.clone(),
        source,
    })?;
    parse_str(&text, &shown, options)
}

/// Read a model from `.osim` text; `file` names it in messages.
pub fn parse_str(text: &str, file: &str, options: ReadOptions) -> Result<Model> {
    let doc = Document::parse(text).map_err(|e| {
        let p = e.pos();
        ModelError::Xml {
            file: file.to_string(),
            line: p.row,
            column: p.col,
            message: e.to_string(),
        }
    })?;
    let root = doc.root_element();
    let model = match root.tag_name().name() {
        "OpenSimDocument" => child(root, "Model"),
        "Model" => Some(root),
        _ => None,
    };
    let mut ctx = Ctx {
        file,
        doc: &doc,
        skip: options.skip_unsupported,
        skipped: Vec::new(),
    };
    let Some(model) = model else {
        return Err(ModelError::NotAModel {
            at: ctx.loc(root),
            message: format!("root <{}> holds no <Model>", root.tag_name().name()),
        });
    };
    let parts = collect(&mut ctx, model)?;
    tree::build(&mut ctx, model, parts)
}

/// The component nodes of a model, sorted by what they are.
#[derive(Default)]
pub(crate) struct Parts<'a, 'input> {
    pub ground: Option<Node<'a, 'input>>,
    pub bodies: Vec<Node<'a, 'input>>,
    pub joints: Vec<Node<'a, 'input>>,
    pub frames: Vec<Node<'a, 'input>>,
    pub constraints: Vec<Node<'a, 'input>>,
    pub forces: Vec<Node<'a, 'input>>,
    pub geometry: Vec<Node<'a, 'input>>,
    pub markers: Option<Node<'a, 'input>>,
}

/// Sort a component into `parts`, or report it unsupported.
fn classify<'a, 'input>(
    ctx: &mut Ctx<'a, 'input>,
    n: Node<'a, 'input>,
    parts: &mut Parts<'a, 'input>,
) -> Result<()> {
    let tag = n.tag_name().name();
    if bodies::is_body(tag) {
        parts.bodies.push(n);
    } else if joints::is_joint(tag) {
        parts.joints.push(n);
    } else if tag == "PhysicalOffsetFrame" {
        parts.frames.push(n);
    } else if constraints::is_constraint(tag) {
        parts.constraints.push(n);
    } else if forces::is_force(tag) || muscles::is_muscle(tag) {
        parts.forces.push(n);
    } else if contact::is_geometry(tag) {
        parts.geometry.push(n);
    } else {
        ctx.unsupported(n)?;
    }
    Ok(())
}

fn collect<'a, 'input>(
    ctx: &mut Ctx<'a, 'input>,
    model: Node<'a, 'input>,
) -> Result<Parts<'a, 'input>> {
    let mut parts = Parts::default();
    for n in elements(model) {
        let tag = n.tag_name().name();
        match tag {
            "Ground" => parts.ground = Some(n),
            "BodySet" => {
                // Before 4.0 the ground is a body of the set and joints sit in bodies.
                let has_ground = elements(model).any(|e| e.tag_name().name() == "Ground");
                for o in set_objects(n) {
                    let is_ground = o.tag_name().name() == "Body"
                        && xml::name_of(o) == legacy::GROUND
                        && !has_ground
                        && parts.ground.is_none();
                    if is_ground {
                        parts.ground = Some(o);
                        continue;
                    }
                    classify(ctx, o, &mut parts)?;
                    if let Some(j) = legacy::nested_joint(o) {
                        classify(ctx, j, &mut parts)?;
                    }
                }
            }
            "JointSet" | "ConstraintSet" | "ForceSet" | "ContactGeometrySet" | "ComponentSet" => {
                for o in set_objects(n) {
                    classify(ctx, o, &mut parts)?;
                }
            }
            "components" => {
                for o in elements(n) {
                    classify(ctx, o, &mut parts)?;
                }
            }
            "MarkerSet" => parts.markers = Some(n),
            // Sets that do not change the dynamics upright computes.
            "defaults" => {}
            // Sets whose members upright would have to run.
            "ControllerSet" | "ProbeSet" => {
                for o in set_objects(n) {
                    ctx.unsupported(o)?;
                }
            }
            _ if tag.starts_with(|c: char| c.is_ascii_uppercase()) => ctx.unsupported(n)?,
            _ => {}
        }
    }
    Ok(parts)
}

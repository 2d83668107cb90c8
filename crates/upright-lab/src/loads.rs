//! Measured external loads: OpenSim's `ExternalLoads` set-up (one `ExternalForce` per
//! force plate or foot: the body it acts on, the frames its force and point are expressed
//! in, and the column prefixes of force, point and torque in the data file) with its data
//! (`.mot`), bound to a model. Between samples the data are interpolated by natural cubic
//! splines, which is what OpenSim 4.6's `ExternalForce` gives (checked against
//! `getForceAtTime` off the samples).

use crate::error::{IkError, Result};
use roxmltree::{Document, Node};
use std::path::{Path, PathBuf};
use upright_analysis::process::spline::CubicSpline;
use upright_analysis::process::Table;
use upright_model::dynamics::{point_jacobian_full, Kinematics};
use upright_model::math::Vec3;
use upright_model::Model;

/// One `ExternalForce` as the set-up gives it.
#[derive(Clone, Debug, PartialEq)]
pub struct ExternalForce {
    /// Its name.
    pub name: String,
    /// Line of its element in the set-up.
    pub line: u32,
    /// Body the load acts on.
    pub applied_to_body: String,
    /// Frame (body or `ground`) the force and torque columns are expressed in.
    pub force_expressed_in_body: String,
    /// Frame the point columns are expressed in.
    pub point_expressed_in_body: String,
    /// Prefix of the force columns (`<prefix>x`, `y`, `z`).
    pub force_identifier: String,
    /// Prefix of the point columns; without one the force acts at the body's origin.
    pub point_identifier: Option<String>,
    /// Prefix of the torque columns, if any.
    pub torque_identifier: Option<String>,
}

/// An `ExternalLoads` set-up.
#[derive(Clone, Debug, PartialEq)]
pub struct ExternalLoads {
    /// The set-up file.
    pub file: PathBuf,
    /// Its enabled forces.
    pub forces: Vec<ExternalForce>,
    /// The names of its disabled forces (`appliesForce` false, `isDisabled` true).
    pub disabled: Vec<String>,
    /// The data file (`datafile`), resolved against the set-up's folder.
    pub datafile: Option<PathBuf>,
}

fn text<'a>(n: Node<'a, '_>, tag: &str) -> Option<&'a str> {
    n.children()
        .find(|c| c.is_element() && c.tag_name().name() == tag)
        .map(|c| c.text().unwrap_or("").trim())
}

/// The body a set-up names as a frame (`calcn_r`, `/bodyset/calcn_r`, `./calcn_r`,
/// `ground`, `/ground`): its index in `model.bodies` (ground is 0).
pub fn frame_index(model: &Model, name: &str) -> Option<usize> {
    let bare = name
        .trim()
        .trim_start_matches("./")
        .trim_start_matches('/')
        .trim_start_matches("bodyset/");
    model.body_index(bare)
}

/// Reads an `ExternalLoads` set-up.
pub fn read_external_loads(path: &Path) -> Result<ExternalLoads> {
    let file = path.display().to_string();
    let source = std::fs::read_to_string(path).map_err(|source| IkError::Io {
        path: file.clone(),
        source,
    })?;
    let doc = Document::parse(&source).map_err(|e| IkError::Setup {
        file: file.clone(),
        line: e.pos().row,
        message: format!("not well-formed XML: {e}"),
    })?;
    let err = |n: Node, message: String| IkError::Setup {
        file: file.clone(),
        line: doc.text_pos_at(n.range().start).row,
        message,
    };
    let loads = doc
        .descendants()
        .find(|n| n.is_element() && n.tag_name().name() == "ExternalLoads")
        .ok_or_else(|| err(doc.root_element(), "no <ExternalLoads> in this file".into()))?;
    let mut forces = Vec::new();
    let mut disabled_names = Vec::new();
    let objects = loads
        .children()
        .find(|c| c.is_element() && c.tag_name().name() == "objects");
    for f in objects
        .into_iter()
        .flat_map(|o| o.children().filter(|c| c.is_element()))
    {
        if f.tag_name().name() != "ExternalForce" {
            return Err(err(
                f,
                format!(
                    "<{}> in ExternalLoads; expected ExternalForce",
                    f.tag_name().name()
                ),
            ));
        }
        let name = f.attribute("name").unwrap_or("").to_string();
        // OpenSim 4 writes `appliesForce`; its 2.x and 3.x files `isDisabled`.
        let disabled = match (text(f, "appliesForce"), text(f, "isDisabled")) {
            (Some("false"), _) | (_, Some("true")) => true,
            (Some("true") | None, Some("false") | None) => false,
            (Some(v), _) | (_, Some(v)) => {
                return Err(err(
                    f,
                    format!("force '{name}': '{v}' is not true or false"),
                ))
            }
        };
        if disabled {
            disabled_names.push(name);
            continue;
        }
        let need = |tag: &str| -> Result<String> {
            text(f, tag)
                .filter(|s| !s.is_empty() && *s != "Unassigned")
                .map(String::from)
                .ok_or_else(|| err(f, format!("force '{name}' has no <{tag}>")))
        };
        let optional = |tag: &str| {
            text(f, tag)
                .filter(|s| !s.is_empty() && *s != "Unassigned")
                .map(String::from)
        };
        forces.push(ExternalForce {
            line: doc.text_pos_at(f.range().start).row,
            applied_to_body: need("applied_to_body")?,
            force_expressed_in_body: optional("force_expressed_in_body")
                .unwrap_or_else(|| "ground".into()),
            point_expressed_in_body: optional("point_expressed_in_body")
                .unwrap_or_else(|| "ground".into()),
            force_identifier: need("force_identifier")?,
            point_identifier: optional("point_identifier"),
            torque_identifier: optional("torque_identifier"),
            name,
        });
    }
    let dir = path.parent().unwrap_or(Path::new("."));
    Ok(ExternalLoads {
        file: path.to_path_buf(),
        forces,
        disabled: disabled_names,
        datafile: text(loads, "datafile")
            .filter(|s| !s.is_empty() && *s != "Unassigned")
            .map(|s| dir.join(s)),
    })
}

/// A vector column triple as splines.
type Splines = [CubicSpline; 3];

/// One external force bound to a model and its data.
#[derive(Clone, Debug)]
struct BoundForce {
    body: usize,
    force_frame: usize,
    point_frame: usize,
    force: Splines,
    point: Option<Splines>,
    torque: Option<Splines>,
}

/// External loads bound to a model and their data, ready to apply.
#[derive(Clone, Debug)]
pub struct AppliedLoads {
    forces: Vec<BoundForce>,
    /// The data's time span (s).
    pub span: [f64; 2],
}

impl AppliedLoads {
    /// Binds `loads` to `model` with the data `table` (read from `data_file`).
    pub fn new(
        model: &Model,
        loads: &ExternalLoads,
        table: &Table,
        data_file: &str,
    ) -> Result<Self> {
        let setup = loads.file.display().to_string();
        let body = |f: &ExternalForce, name: &str, what: &str| -> Result<usize> {
            frame_index(model, name).ok_or_else(|| IkError::Setup {
                file: setup.clone(),
                line: f.line,
                message: format!(
                    "force '{}': {what} '{name}' is no body of the model ({})",
                    f.name, model.file
                ),
            })
        };
        let splines = |f: &ExternalForce, prefix: &str| -> Result<Splines> {
            let mut out = Vec::with_capacity(3);
            for axis in ["x", "y", "z"] {
                let col = format!("{prefix}{axis}");
                let y = table.column(&col).ok_or_else(|| IkError::Setup {
                    file: setup.clone(),
                    line: f.line,
                    message: format!(
                        "force '{}': {data_file} has no column '{col}' (the set-up's identifier \
                         '{prefix}' plus x, y, z)",
                        f.name
                    ),
                })?;
                out.push(CubicSpline::new(&table.time, y).ok_or_else(|| {
                    IkError::Tasks(format!("{data_file}: too few rows to interpolate '{col}'"))
                })?);
            }
            Ok(out.try_into().expect("three axes"))
        };
        let mut forces = Vec::new();
        for f in &loads.forces {
            forces.push(BoundForce {
                body: body(f, &f.applied_to_body, "applied_to_body")?,
                force_frame: body(f, &f.force_expressed_in_body, "force_expressed_in_body")?,
                point_frame: body(f, &f.point_expressed_in_body, "point_expressed_in_body")?,
                force: splines(f, &f.force_identifier)?,
                point: f
                    .point_identifier
                    .as_deref()
                    .map(|p| splines(f, p))
                    .transpose()?,
                torque: f
                    .torque_identifier
                    .as_deref()
                    .map(|p| splines(f, p))
                    .transpose()?,
            });
        }
        let span = [table.time[0], *table.time.last().expect("rows")];
        Ok(Self { forces, span })
    }

    /// Number of forces.
    pub fn count(&self) -> usize {
        self.forces.len()
    }

    /// The generalised forces the loads apply at time `t` in the pose of `kin`, per
    /// coordinate of the model (coupled ones included).
    pub fn generalized_forces(&self, model: &Model, kin: &Kinematics<f64>, t: f64) -> Vec<f64> {
        let mut tau = vec![0.0; model.coordinates.len()];
        let (mut lin, mut ang) = (Vec::new(), Vec::new());
        let at = |s: &Splines| Vec3::new(s[0].eval(t).0, s[1].eval(t).0, s[2].eval(t).0);
        for f in &self.forces {
            let rf = kin.bodies[f.force_frame].pose;
            let force = rf.r.mul_vec(at(&f.force));
            let point = match &f.point {
                Some(p) => kin.bodies[f.point_frame].pose.apply(at(p)),
                None => kin.bodies[f.body].pose.p,
            };
            let torque = f
                .torque
                .as_ref()
                .map(|s| rf.r.mul_vec(at(s)))
                .unwrap_or_else(Vec3::zero);
            point_jacobian_full(model, kin, f.body, point, &mut lin, &mut ang);
            for c in 0..tau.len() {
                tau[c] += lin[c].dot(force) + ang[c].dot(torque);
            }
        }
        tau
    }
}

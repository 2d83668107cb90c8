//! `(1 / (m g)) ∫ Σ_j ‖proj(F_model,j - F_measured,j)‖² dt`: groups of contact spheres
//! held to measured external forces, as Moco's `MocoContactTrackingGoal` defines it.
//!
//! Each group sums the ground's forces on some of the model's contact spheres (in
//! ground) and compares them with one `ExternalForce` of an OpenSim ExternalLoads set-up
//! (its `force_identifier` columns `<id>x`, `<id>y`, `<id>z` in the set-up's data file,
//! re-expressed in ground from `force_expressed_in_body`). The error is the full vector,
//! or its projection onto `projection_vector` (`projection = "vector"`), or onto the
//! plane perpendicular to it (`"plane"`, e.g. `[0, 0, 1]` for the sagittal plane); m g is
//! the model's weight. Like Moco, the goal uses only the forces' data, not their points
//! of application or torques. The data are interpolated by natural cubic splines (Moco
//! fits GCV splines); the data file's time `t_data` stands for the motion's time
//! `t_data - time_offset`.

use super::reference_spline::spline_at;
use super::{weight_and_scale, Goal, GoalContext, GoalPoint, Span};
use serde::Deserialize;
use std::path::{Path, PathBuf};
use upright_analysis::process::read_table;
use upright_analysis::process::spline::CubicSpline;
use upright_lab::loads::read_external_loads;
use upright_model::dynamics::{contact_forces, kinematics};
use upright_model::math::Vec3;
use upright_scalar::Scalar;

/// Which part of the force error counts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Projection {
    /// The whole vector (default).
    #[default]
    None,
    /// Its component along `projection_vector`.
    Vector,
    /// Its part in the plane perpendicular to `projection_vector`.
    Plane,
}

/// One group: spheres whose forces are summed, against one measured force.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContactGroup {
    /// Contact spheres (or their pairs) of the model, by name.
    pub spheres: Vec<String>,
    /// The `ExternalForce` of the set-up they are held to, by name.
    pub force: String,
}

/// The study file's `contact-tracking` goal.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContactTracking {
    /// Weight of the goal.
    pub weight: f64,
    /// Scale factor (default 1).
    #[serde(default = "super::one")]
    pub scale: f64,
    /// The ExternalLoads set-up (relative to the study file); its `datafile` relative
    /// to the set-up.
    pub external_loads: PathBuf,
    /// The groups (at least one).
    pub groups: Vec<ContactGroup>,
    /// `none` (default), `vector` or `plane`.
    #[serde(default)]
    pub projection: Projection,
    /// The vector of the projection (ground), needed with `vector` and `plane`.
    #[serde(default)]
    pub projection_vector: Option<[f64; 3]>,
    /// The data file's time of the motion's start (s, default 0).
    #[serde(default)]
    pub time_offset: f64,
}

/// One bound group.
#[derive(Debug, Clone, PartialEq)]
pub struct BoundGroup {
    /// Indices into the model's contact pairs.
    pub pairs: Vec<usize>,
    /// The measured force's x, y, z splines, in the frame below.
    pub force: [CubicSpline; 3],
    /// The body the force is expressed in (`None`: ground).
    pub expressed_in: Option<usize>,
}

/// The bound goal: its groups, the projection and the weight that normalises.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Measured {
    /// The groups.
    pub groups: Vec<BoundGroup>,
    /// The projection and its unit vector.
    pub projection: (Projection, [f64; 3]),
    /// m g (N), or m where gravity is zero.
    pub weight: f64,
    /// The data's first and last time, in the motion's time.
    pub span: (f64, f64),
    /// The data file, for messages.
    pub file: String,
}

impl Measured {
    /// `‖proj(e)‖²` of a force error `e`.
    pub fn projected_square<S: Scalar>(&self, e: Vec3<S>) -> S {
        let (kind, n) = self.projection;
        let along = || e.x * n[0] + e.y * n[1] + e.z * n[2];
        match kind {
            Projection::None => e.norm_sqr(),
            Projection::Vector => {
                let a = along();
                a * a
            }
            Projection::Plane => {
                let a = along();
                e.norm_sqr() - a * a
            }
        }
    }
}

impl Goal for ContactTracking {
    const NAME: &'static str = "contact_tracking";
    type Bound = Measured;

    weight_and_scale!();

    fn check(&self) -> Result<(), String> {
        if self.groups.is_empty() {
            return Err(
                "`groups`: accepted at least one `{ spheres = [...], force = \"...\" }`".into(),
            );
        }
        if let Some((i, _)) = self
            .groups
            .iter()
            .enumerate()
            .find(|(_, g)| g.spheres.is_empty())
        {
            return Err(format!(
                "`groups[{i}].spheres` is empty: accepted one sphere name or more"
            ));
        }
        if !self.time_offset.is_finite() {
            return Err(format!(
                "`time_offset` = {}: accepted a finite number of seconds",
                self.time_offset
            ));
        }
        match (self.projection, self.projection_vector) {
            (Projection::None, _) => Ok(()),
            (_, None) => Err(
                "`projection` = \"vector\" or \"plane\" needs `projection_vector` = [x, y, z]"
                    .into(),
            ),
            (_, Some(v)) => {
                let n = v.iter().map(|c| c * c).sum::<f64>().sqrt();
                match n.is_finite() && n > 0.0 {
                    true => Ok(()),
                    false => Err(format!(
                        "`projection_vector` = {v:?}: accepted a finite vector of non-zero length"
                    )),
                }
            }
        }
    }

    fn resolve_paths(&mut self, resolve: &dyn Fn(&Path) -> PathBuf) {
        self.external_loads = resolve(&self.external_loads);
    }

    fn time_span(bound: &Measured) -> Option<Span> {
        Some(Span {
            from: bound.span.0,
            to: bound.span.1,
            source: bound.file.clone(),
        })
    }

    fn bind(&self, context: &GoalContext<'_>) -> Result<Measured, String> {
        let model = context.model;
        let setup = self.external_loads.display().to_string();
        let loads = read_external_loads(&self.external_loads).map_err(|e| e.to_string())?;
        let data = loads
            .datafile
            .clone()
            .ok_or_else(|| format!("{setup}: the ExternalLoads set-up names no <datafile>"))?;
        let file = data.display().to_string();
        let table = read_table(&data).map_err(|e| e.to_string())?;
        let time: Vec<f64> = table.time.iter().map(|t| t - self.time_offset).collect();
        let spheres: Vec<&str> = model.spheres.iter().map(|s| s.name.as_str()).collect();
        let mut groups = Vec::new();
        for (i, g) in self.groups.iter().enumerate() {
            let Some(f) = loads.forces.iter().find(|f| f.name == g.force) else {
                let names: Vec<&str> = loads.forces.iter().map(|f| f.name.as_str()).collect();
                return Err(format!(
                    "`groups[{i}].force` = \"{}\": {setup} has no enabled ExternalForce of that name; it has: {}",
                    g.force,
                    names.join(", ")
                ));
            };
            let mut pairs = Vec::new();
            for name in &g.spheres {
                let Some(c) = model.contact_index(name) else {
                    return Err(format!(
                        "`groups[{i}].spheres`: model `{}` has no contact sphere `{name}`; it has: {}",
                        model.name,
                        spheres.join(", ")
                    ));
                };
                pairs.push(c);
            }
            let expressed_in = match f.force_expressed_in_body.as_str() {
                "ground" | "/ground" => None,
                body => Some(model.body_index(body.trim_start_matches("/bodyset/")).ok_or_else(
                    || {
                        format!(
                            "{setup}: force '{}': force_expressed_in_body '{body}' is no body of model `{}`",
                            f.name, model.name
                        )
                    },
                )?),
            };
            let mut force = Vec::with_capacity(3);
            for axis in ["x", "y", "z"] {
                let col = format!("{}{axis}", f.force_identifier);
                let y = table.column(&col).ok_or_else(|| {
                    format!(
                        "{file}: no column `{col}` (force '{}''s force_identifier `{}` plus x, y, z)",
                        f.name, f.force_identifier
                    )
                })?;
                force.push(
                    CubicSpline::new(&time, y)
                        .ok_or_else(|| format!("{file}: times must increase"))?,
                );
            }
            groups.push(BoundGroup {
                pairs,
                force: force.try_into().expect("three axes"),
                expressed_in,
            });
        }
        let n = match self.projection_vector {
            Some(v) => {
                let l = v.iter().map(|c| c * c).sum::<f64>().sqrt();
                [v[0] / l, v[1] / l, v[2] / l]
            }
            None => [0.0; 3],
        };
        let g = model.gravity;
        let gn = (g.x * g.x + g.y * g.y + g.z * g.z).sqrt();
        let m = model.total_mass();
        Ok(Measured {
            groups,
            projection: (self.projection, n),
            weight: if gn > 0.0 { m * gn } else { m },
            span: (time[0], time[time.len() - 1]),
            file,
        })
    }

    fn integrand<S: Scalar>(&self, bound: &Measured, point: &GoalPoint<'_, S>) -> S {
        let kin = kinematics(point.model, point.q, point.speeds, point.accelerations);
        let contact = contact_forces(point.model, &kin);
        let t = point.time;
        let mut sum = S::cst(0.0);
        for g in &bound.groups {
            let mut model_force = Vec3::zero();
            for &c in &g.pairs {
                model_force += contact.pairs[c].total();
            }
            let local = Vec3::new(
                spline_at(&g.force[0], t, false),
                spline_at(&g.force[1], t, false),
                spline_at(&g.force[2], t, false),
            );
            let measured = match g.expressed_in {
                None => local,
                Some(b) => kin.bodies[b].pose.r.mul_vec(local),
            };
            sum += bound.projected_square(model_force - measured);
        }
        sum * (1.0 / bound.weight)
    }
}

#[cfg(test)]
mod tests;

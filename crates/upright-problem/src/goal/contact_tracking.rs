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
use upright_lab::loads::{frame_index, read_external_loads};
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
    /// Other bodies whose spheres count as on the force's `applied_to_body` (a toes body
    /// beside the calcaneus; Moco's `alternative_frame_paths`).
    #[serde(default)]
    pub alternative_bodies: Vec<String>,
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
    /// Indices into the model's contact pairs, each with the sign of its force: +1 for
    /// the force on the sphere (the sphere's body bears the measured force), -1 for the
    /// force on the half-space.
    pub pairs: Vec<(usize, f64)>,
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
    /// The time the data covers, in the motion's time, and its file.
    pub span: Span,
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
                (e - Vec3::new(a * n[0], a * n[1], a * n[2])).norm_sqr()
            }
        }
    }
}

/// A body named as OpenSim set-ups name frames (see [`frame_index`]): `None` for
/// ground; `Err` when the model has no such body.
fn frame(model: &upright_model::Model, name: &str) -> Result<Option<usize>, ()> {
    match frame_index(model, name) {
        Some(0) => Ok(None),
        Some(b) => Ok(Some(b)),
        None => Err(()),
    }
}

/// The contact pair a group names (by pair or sphere name, `/forceset/` paths too); an
/// error when none or more than one pair matches.
fn pair(model: &upright_model::Model, name: &str) -> Result<usize, String> {
    let bare = name.trim().trim_start_matches("/forceset/");
    let matching: Vec<usize> = (0..model.contacts.len())
        .filter(|&c| {
            let p = &model.contacts[c];
            p.name == bare || model.spheres[p.sphere].name == bare
        })
        .collect();
    match matching.as_slice() {
        [one] => Ok(*one),
        [] => {
            let known: Vec<String> = model
                .contacts
                .iter()
                .map(|p| format!("{} ({})", p.name, model.spheres[p.sphere].name))
                .collect();
            Err(format!(
                "model `{}` has no contact pair or sphere `{name}`; its pairs (spheres): {}",
                model.name,
                known.join(", ")
            ))
        }
        many => {
            let names: Vec<&str> = many
                .iter()
                .map(|&c| model.contacts[c].name.as_str())
                .collect();
            Err(format!(
                "`{name}` names {} contact pairs of model `{}` ({}): name the pair",
                many.len(),
                model.name,
                names.join(", ")
            ))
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
        Some(bound.span.clone())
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
        let mut groups = Vec::new();
        for (i, g) in self.groups.iter().enumerate() {
            let Some(f) = loads.forces.iter().find(|f| f.name == g.force) else {
                if loads.disabled.contains(&g.force) {
                    return Err(format!(
                        "`groups[{i}].force` = \"{}\": {setup} disables that ExternalForce (appliesForce false or isDisabled true): accepted an enabled one",
                        g.force
                    ));
                }
                let names: Vec<&str> = loads.forces.iter().map(|f| f.name.as_str()).collect();
                return Err(format!(
                    "`groups[{i}].force` = \"{}\": {setup} has no enabled ExternalForce of that name; it has: {}",
                    g.force,
                    names.join(", ")
                ));
            };
            let applied = frame(model, &f.applied_to_body).map_err(|()| {
                format!(
                    "{setup}: force '{}': applied_to_body '{}' is no body of model `{}`",
                    f.name, f.applied_to_body, model.name
                )
            })?;
            let mut alternatives = Vec::new();
            for b in &g.alternative_bodies {
                alternatives.push(frame(model, b).map_err(|()| {
                    format!(
                        "`groups[{i}].alternative_bodies`: model `{}` has no body `{b}`",
                        model.name
                    )
                })?);
            }
            let body_name = |b: usize| model.bodies[b].name.clone();
            let mut pairs: Vec<(usize, f64)> = Vec::new();
            for name in &g.spheres {
                let c = pair(model, name).map_err(|e| format!("`groups[{i}].spheres`: {e}"))?;
                if pairs.iter().any(|&(p, _)| p == c) {
                    return Err(format!(
                        "`groups[{i}].spheres`: `{name}` names contact pair `{}` a second time",
                        model.contacts[c].name
                    ));
                }
                let p = &model.contacts[c];
                let (sphere_body, plane_body) = (
                    model.spheres[p.sphere].body,
                    model.half_spaces[p.half_space].body,
                );
                let on = |b: usize| {
                    let b = (b != 0).then_some(b);
                    b == applied || alternatives.contains(&b)
                };
                let sign = match (on(sphere_body), on(plane_body)) {
                    (true, _) => 1.0,
                    (false, true) => -1.0,
                    (false, false) => {
                        return Err(format!(
                            "`groups[{i}].spheres`: contact pair `{}` acts between bodies `{}` and `{}`, neither of which is force '{}''s applied_to_body '{}' in {setup}: accepted spheres on that body, or `alternative_bodies` naming the other one",
                            p.name,
                            body_name(sphere_body),
                            body_name(plane_body),
                            f.name,
                            f.applied_to_body
                        ))
                    }
                };
                pairs.push((c, sign));
            }
            let expressed_in = frame(model, &f.force_expressed_in_body).map_err(|()| {
                format!(
                    "{setup}: force '{}': force_expressed_in_body '{}' is no body of model `{}`",
                    f.name, f.force_expressed_in_body, model.name
                )
            })?;
            let mut force = Vec::with_capacity(3);
            for axis in ["x", "y", "z"] {
                let col = format!("{}{axis}", f.force_identifier);
                let y = table.column(&col).ok_or_else(|| {
                    format!(
                        "{file}: no column `{col}` (force '{}''s force_identifier `{}` plus x, y, z)",
                        f.name, f.force_identifier
                    )
                })?;
                force.push(CubicSpline::new(&time, y).ok_or_else(|| {
                    format!(
                        "{file}: times must increase (after `time_offset` = {})",
                        self.time_offset
                    )
                })?);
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
            span: Span {
                from: time[0],
                to: time[time.len() - 1],
                source: file,
            },
        })
    }

    fn integrand<S: Scalar>(&self, bound: &Measured, point: &GoalPoint<'_, S>) -> S {
        // Contact depends on positions and velocities only.
        let zeros = vec![S::cst(0.0); point.q.len()];
        let kin = kinematics(point.model, point.q, point.speeds, &zeros);
        let contact = contact_forces(point.model, &kin);
        let t = point.time;
        let mut sum = S::cst(0.0);
        for g in &bound.groups {
            let mut model_force = Vec3::zero();
            for &(c, sign) in &g.pairs {
                model_force += contact.pairs[c].total().scale_f(sign);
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

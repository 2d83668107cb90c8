//! The muscle-driven formulation's quantities at one point: each muscle's outputs (for
//! the equations of motion, the goals and the result files) and the point's muscle
//! values as goals read them ([`crate::goal::MuscleValues`]).

use super::muscle::MuscleDriven;
use crate::goal::MuscleValues;
use upright_model::dynamics::{inverse_dynamics, ForceSet};
use upright_model::muscle::MuscleOutputs;
use upright_ocp::{Point, Scalar};

/// One point's muscle quantities in `f64`, for outputs.
#[derive(Debug, Clone, PartialEq)]
pub struct MusclePoint {
    /// Tendon force per muscle (N).
    pub tendon_force: Vec<f64>,
    /// Moment arms `[muscle][dof]` (m).
    pub moment_arms: Vec<Vec<f64>>,
    /// Normalised fibre length per muscle.
    pub normalized_fiber_length: Vec<f64>,
    /// Normalised fibre velocity per muscle.
    pub normalized_fiber_velocity: Vec<f64>,
    /// Active fibre force per muscle (N).
    pub active_fiber_force: Vec<f64>,
    /// Passive fibre force per muscle (N).
    pub passive_fiber_force: Vec<f64>,
    /// Inverse dynamics: generalised force each coordinate needs from muscles and
    /// actuators (N·m or N; gravity, contact and passive forces included).
    pub inverse_dynamics: Vec<f64>,
}

impl MuscleDriven {
    /// Muscle outputs and inverse dynamics at one point (state `x`, control `c` as laid
    /// out by the formulation's spec).
    pub fn point(&self, x: &[f64], c: &[f64]) -> MusclePoint {
        let n = self.model.ndof();
        let nm = self.model.muscles.len();
        let na = self.model.actuators.len();
        let (q, u) = (&x[..n], &x[n..2 * n]);
        let pv = upright_model::path::PathValues::new(&self.model, q, u);
        let udot = &c[nm + na..nm + na + n];
        let id = inverse_dynamics(&self.model, q, u, udot, None, ForceSet::default());
        let mut out = MusclePoint {
            tendon_force: Vec::with_capacity(nm),
            moment_arms: pv.moment_arms.clone(),
            normalized_fiber_length: Vec::with_capacity(nm),
            normalized_fiber_velocity: Vec::with_capacity(nm),
            active_fiber_force: Vec::with_capacity(nm),
            passive_fiber_force: Vec::with_capacity(nm),
            inverse_dynamics: id.generalized_forces,
        };
        for k in 0..nm {
            let o = self.muscle_outputs(k, pv.lengths[k], pv.speeds[k], x, c);
            out.tendon_force.push(o.tendon_force);
            out.normalized_fiber_length.push(o.normalized_fiber_length);
            out.normalized_fiber_velocity
                .push(o.normalized_fiber_velocity);
            out.active_fiber_force.push(o.active_fiber_force);
            out.passive_fiber_force.push(o.passive_fiber_force);
        }
        out
    }

    /// Muscle `k`'s outputs for path `length` and `speed` at state `x`, control `c`.
    pub(super) fn muscle_outputs<S: Scalar>(
        &self,
        k: usize,
        length: S,
        speed: S,
        x: &[S],
        c: &[S],
    ) -> MuscleOutputs<S> {
        let n = self.model.ndof();
        let nm = self.model.muscles.len();
        let na = self.model.actuators.len();
        let p = &self.muscles[k];
        let a = x[2 * n + k];
        match self.compliant.iter().position(|&i| i == k) {
            None => p.rigid_tendon(length, speed, a),
            Some(j) => p.implicit_tendon(length, speed, a, x[2 * n + nm + j], c[nm + na + n + j]),
        }
    }

    /// The point's muscle values as goals read them.
    pub(super) fn values_at<'a, S: Scalar>(&'a self, p: &'a Point<'a, S>) -> PointMuscles<'a, S> {
        PointMuscles { f: self, p }
    }
}

/// A muscle-driven point seen by the goals.
pub(super) struct PointMuscles<'a, S> {
    f: &'a MuscleDriven,
    p: &'a Point<'a, S>,
}

impl<S: Scalar> MuscleValues<S> for PointMuscles<'_, S> {
    fn activations(&self) -> &[S] {
        let n = self.f.model.ndof();
        let nm = self.f.model.muscles.len();
        &self.p.x[2 * n..2 * n + nm]
    }

    /// Compliant muscles' normalised tendon forces are states; rigid tendons carry the
    /// fibre's force along the path.
    fn normalized_tendon_forces(&self) -> Vec<S> {
        let f = self.f;
        let p = self.p;
        let n = f.model.ndof();
        let nm = f.model.muscles.len();
        let rigid = f.compliant.len() < nm;
        let paths = rigid.then(|| f.paths.paths(&f.model, &p.x[..n], &p.x[n..2 * n]));
        let mut out = Vec::with_capacity(nm);
        for k in 0..nm {
            let v = match f.compliant.iter().position(|&i| i == k) {
                Some(j) => p.x[2 * n + nm + j],
                None => {
                    let Some(paths) = &paths else { continue };
                    let o = f.muscle_outputs(k, paths.lengths[k], paths.speeds[k], p.x, p.u);
                    o.tendon_force * (1.0 / f.muscles[k].max_isometric_force)
                }
            };
            out.push(v);
        }
        out
    }

    fn tendon_force_derivatives(&self) -> &[S] {
        let f = self.f;
        let n = f.model.ndof();
        let nm = f.model.muscles.len();
        let na = f.model.actuators.len();
        let nc = f.compliant.len();
        &self.p.u[nm + na + n..nm + na + n + nc]
    }
}

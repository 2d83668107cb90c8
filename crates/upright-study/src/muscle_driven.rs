//! A muscle-driven model as an optimal control problem in implicit form.
//!
//! States: every generalised coordinate `q`, every speed `u`, every muscle's activation
//! `a`, then the normalised tendon force `F̃ᵀ` of each muscle with an implicit compliant
//! tendon. Controls: every muscle's excitation `e` (within its `[min_control,
//! max_control]`), the model's coordinate actuators' controls, one acceleration `u̇` per
//! coordinate, then `dF̃ᵀ/dt` of each compliant muscle (the last two are derivative
//! controls, free at Hermite-Simpson midpoints).
//!
//! Dynamics: `q' = u`, `u' = u̇`, `a' = da/dt(e, a)` (De Groote et al. 2016),
//! `F̃ᵀ' = dF̃ᵀ/dt`. Path constraints, to be enforced at midpoints too: per coordinate,
//! inverse dynamics (gravity, contact, passive coordinate forces and actuators included)
//! minus `Σ_m r_m F_m` (moment arm times tendon force) = 0; then per compliant muscle the
//! fibre-tendon equilibrium residual = 0. One integrand per goal ([`MuscleGoal`]): the
//! control effort `Σ_c w_c |c|^p` over the excitations and actuator controls
//! (MocoControlGoal) and the seed's eq.-5.6 terms. Optional endpoint constraints: zero
//! activation derivative (`e = a`) at the start and/or end; optional fixed normalised
//! tendon forces at either end (from the static-posture problem, set in the task).
//!
//! Muscle paths come through [`PathCache`] and, for models without coordinate actuators,
//! inverse dynamics through [`InverseDynamicsCache`]: expanded once per point and lifted
//! into the derivative scalars exactly (see [`crate::path_taylor`] and
//! [`crate::dynamics_taylor`]).

use crate::dynamics_taylor::InverseDynamicsCache;
use crate::muscle_goals::MuscleGoal;
use crate::path_taylor::PathCache;
use crate::torque_driven::Effort;
use upright_model::dynamics::{center_of_mass, inverse_dynamics, kinematics, ForceSet};
use upright_model::muscle::{DeGrooteFregly, Tendon};
use upright_model::Model;
use upright_ocp::{Bounds, Endpoints, OcpFunctions, OcpSpec, Point, Scalar, Trajectory};

/// Errors building the problem from a model.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum MuscleDrivenError {
    /// The number of muscle property sets differs from the model's muscles.
    #[error("model `{model}` has {expected} muscles but {found} muscle property sets were given")]
    MuscleCount {
        /// Model name.
        model: String,
        /// Muscles in the model.
        expected: usize,
        /// Property sets given.
        found: usize,
    },
    /// A muscle's tendon model is not supported here.
    #[error("muscle `{muscle}`: {what} is not supported by the muscle-driven problem; accepted: a rigid tendon (ignore_tendon_compliance) or an implicit compliant tendon, with activation dynamics")]
    Unsupported {
        /// Muscle name.
        muscle: String,
        /// What is not supported.
        what: &'static str,
    },
    /// The model has no muscles.
    #[error("model `{0}` has no muscles")]
    NoMuscles(String),
    /// A goal needs compliant tendons and the model has none.
    #[error("goal `{0}` needs muscles with implicit compliant tendons (muscles.tendon = \"implicit\"); every muscle here has a rigid tendon")]
    NeedsCompliantTendons(&'static str),
    /// A named control does not exist.
    #[error("model `{model}` has no muscle or actuator named `{name}`; it has: {known}")]
    UnknownControl {
        /// Model name.
        model: String,
        /// The name asked for.
        name: String,
        /// The muscles and actuators it has.
        known: String,
    },
}

/// What the problem asks for, beyond the model.
#[derive(Debug, Clone, PartialEq)]
pub struct MuscleTask {
    /// Duration `(min, max)` in seconds (equal for a fixed duration).
    pub duration: (f64, f64),
    /// Start posture (every coordinate), at rest.
    pub q_start: Vec<f64>,
    /// End posture (every coordinate), at rest.
    pub q_end: Vec<f64>,
    /// Path bounds per coordinate (model order).
    pub coordinate_bounds: Vec<Bounds>,
    /// Bound on every acceleration (rad/s² or m/s²).
    pub max_acceleration: f64,
    /// Factor (weight × scale) of each goal, in the problem's goal order.
    pub goal_factors: Vec<f64>,
    /// Normalised tendon force of every compliant muscle (state order) at the start, when
    /// fixed.
    pub tendon_forces_start: Option<Vec<f64>>,
    /// The same at the end.
    pub tendon_forces_end: Option<Vec<f64>>,
}

/// The problem's functions.
#[derive(Debug, Clone)]
pub struct MuscleDriven {
    model: Model,
    muscles: Vec<DeGrooteFregly>,
    /// Muscles (indices) with an implicit compliant tendon, in state order.
    compliant: Vec<usize>,
    goals: Vec<MuscleGoal>,
    /// Zero activation derivative at the start, at the end.
    activation_rest: (bool, bool),
    paths: PathCache,
    dynamics: InverseDynamicsCache,
}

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
    /// Binds `model` with one set of DGF properties per muscle (model order, already
    /// validated) and the objective's terms (see [`MuscleDriven::effort`] for the control
    /// effort's weights by name).
    pub fn new(
        model: Model,
        muscles: Vec<DeGrooteFregly>,
        goals: Vec<MuscleGoal>,
    ) -> Result<Self, MuscleDrivenError> {
        if model.muscles.is_empty() {
            return Err(MuscleDrivenError::NoMuscles(model.name.clone()));
        }
        if muscles.len() != model.muscles.len() {
            return Err(MuscleDrivenError::MuscleCount {
                model: model.name.clone(),
                expected: model.muscles.len(),
                found: muscles.len(),
            });
        }
        let mut compliant = Vec::new();
        for (k, (m, p)) in model.muscles.iter().zip(&muscles).enumerate() {
            if p.ignore_activation_dynamics {
                return Err(MuscleDrivenError::Unsupported {
                    muscle: m.name.clone(),
                    what: "ignore_activation_dynamics",
                });
            }
            match p.tendon() {
                Tendon::Rigid => {}
                Tendon::Implicit => compliant.push(k),
                Tendon::Explicit => {
                    return Err(MuscleDrivenError::Unsupported {
                        muscle: m.name.clone(),
                        what: "an explicit compliant tendon",
                    })
                }
            }
        }
        if compliant.is_empty() {
            if let Some(g) = goals
                .iter()
                .find(|g| matches!(g, MuscleGoal::SquaredTendonForceDerivatives))
            {
                return Err(MuscleDrivenError::NeedsCompliantTendons(g.name()));
            }
        }
        Ok(Self {
            model,
            muscles,
            compliant,
            goals,
            activation_rest: (false, false),
            paths: PathCache::default(),
            dynamics: InverseDynamicsCache::default(),
        })
    }

    /// The control-effort term for `model`: per-control weights by name (muscles and
    /// coordinate actuators; default 1) and exponent.
    pub fn effort(
        model: &Model,
        control_weights: &[(String, f64)],
        exponent: f64,
    ) -> Result<Effort, MuscleDrivenError> {
        let names = control_names(model);
        let mut weights = vec![1.0; names.len()];
        for (name, w) in control_weights {
            let Some(i) = names.iter().position(|n| n == name) else {
                return Err(MuscleDrivenError::UnknownControl {
                    model: model.name.clone(),
                    name: name.clone(),
                    known: names.join(", "),
                });
            };
            weights[i] = *w;
        }
        Ok(Effort { weights, exponent })
    }

    /// With zero activation derivatives (every excitation equal to its activation) at the
    /// start and/or the end.
    pub fn with_activation_rest(mut self, start: bool, end: bool) -> Self {
        self.activation_rest = (start, end);
        self
    }

    /// The objective's terms, in integrand order.
    pub fn goals(&self) -> &[MuscleGoal] {
        &self.goals
    }

    /// The model.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The muscles' properties as the problem uses them (model order).
    pub fn muscles(&self) -> &[DeGrooteFregly] {
        &self.muscles
    }

    /// Muscles with an implicit compliant tendon (indices, in state order).
    pub fn compliant(&self) -> &[usize] {
        &self.compliant
    }

    /// Number of controls entering the effort (excitations, then actuators).
    fn n_effort(&self) -> usize {
        self.model.muscles.len() + self.model.actuators.len()
    }

    /// The description: start and end at rest at the task's postures, coordinate path
    /// bounds, activations within the excitation bounds (free at the start), normalised
    /// tendon forces within [0, 5] (fixed at the ends the task fixes), accelerations
    /// within `±max_acceleration`, the residuals as path constraints, the activation-rest
    /// endpoint constraints and one integral per goal (`task.goal_factors` in goal order).
    pub fn spec(&self, task: &MuscleTask) -> OcpSpec {
        let m = &self.model;
        let names = m.dof_names();
        let (dmin, dmax) = task.duration;
        let mut s = OcpSpec::new(0.0, dmax);
        if dmax > dmin {
            s = s.free_final_time(Bounds::new(dmin, dmax));
        }
        for (i, n) in names.iter().enumerate() {
            s = s
                .state(&format!("{n}/value"), task.coordinate_bounds[i])
                .initial(Bounds::fixed(task.q_start[i]))
                .r#final(Bounds::fixed(task.q_end[i]));
        }
        for n in &names {
            s = s
                .state(&format!("{n}/speed"), Bounds::free())
                .initial(Bounds::fixed(0.0))
                .r#final(Bounds::fixed(0.0));
        }
        for (mu, p) in m.muscles.iter().zip(&self.muscles) {
            s = s.state(
                &format!("{}/activation", mu.name),
                Bounds::new(p.min_control, p.max_control),
            );
        }
        for (j, &k) in self.compliant.iter().enumerate() {
            s = s.state(
                &format!("{}/normalized_tendon_force", m.muscles[k].name),
                Bounds::new(0.0, 5.0),
            );
            if let Some(f) = &task.tendon_forces_start {
                s = s.initial(Bounds::fixed(f[j]));
            }
            if let Some(f) = &task.tendon_forces_end {
                s = s.r#final(Bounds::fixed(f[j]));
            }
        }
        for (mu, p) in m.muscles.iter().zip(&self.muscles) {
            s = s.control(&mu.name, Bounds::new(p.min_control, p.max_control));
        }
        for a in &m.actuators {
            s = s.control(&a.name, Bounds::new(a.control_range[0], a.control_range[1]));
        }
        for n in &names {
            s = s.derivative_control(
                &format!("{n}/accel"),
                Bounds::symmetric(task.max_acceleration),
            );
        }
        for &k in &self.compliant {
            s = s.derivative_control(
                &format!("{}/normalized_tendon_force_derivative", m.muscles[k].name),
                Bounds::symmetric(100.0),
            );
        }
        for n in &names {
            s = s.path_constraint(&format!("{n}/residual"), Bounds::fixed(0.0));
        }
        for &k in &self.compliant {
            s = s.path_constraint(
                &format!("{}/equilibrium_residual", m.muscles[k].name),
                Bounds::fixed(0.0),
            );
        }
        for (end, on) in [
            ("start", self.activation_rest.0),
            ("end", self.activation_rest.1),
        ] {
            if on {
                for mu in &m.muscles {
                    s = s.endpoint_constraint(
                        &format!("{}/activation_rate_{end}", mu.name),
                        Bounds::fixed(0.0),
                    );
                }
            }
        }
        for (g, &w) in self.goals.iter().zip(&task.goal_factors) {
            s = s.integral_cost(g.name(), w);
        }
        s
    }

    /// A guess from coordinates `q[i]` at `times[i]`: speeds and accelerations by central
    /// differences; activations and excitations `activations[i]` (one per muscle, clamped
    /// to the excitation bounds); normalised tendon forces at fibre-tendon equilibrium
    /// (0.1 where there is none).
    pub fn guess(&self, times: &[f64], q: &[Vec<f64>], activations: &[Vec<f64>]) -> Trajectory {
        let m = &self.model;
        let k = times.len();
        let u = crate::guess::central_differences(times, q);
        let udot = crate::guess::central_differences(times, &u);
        let mut states = Vec::with_capacity(k);
        let mut controls = Vec::with_capacity(k);
        for i in 0..k {
            let mut x = q[i].clone();
            x.extend_from_slice(&u[i]);
            let act: Vec<f64> = self
                .muscles
                .iter()
                .zip(&activations[i])
                .map(|(p, a)| a.clamp(p.min_control, p.max_control))
                .collect();
            x.extend_from_slice(&act);
            if !self.compliant.is_empty() {
                let pv = upright_model::path::PathValues::new(m, &q[i], &u[i]);
                for &c in &self.compliant {
                    let f = self.muscles[c]
                        .equilibrium_normalized_tendon_force(pv.lengths[c], pv.speeds[c], act[c])
                        .unwrap_or(0.1);
                    x.push(f);
                }
            }
            let mut c = act.clone();
            c.extend(m.actuators.iter().map(|_| 0.0));
            c.extend_from_slice(&udot[i]);
            c.extend(self.compliant.iter().map(|_| 0.0));
            states.push(x);
            controls.push(c);
        }
        Trajectory {
            times: times.to_vec(),
            states,
            controls,
            parameters: Vec::new(),
        }
    }

    /// Muscle outputs and inverse dynamics at one point (state `x`, control `c` as laid
    /// out by [`MuscleDriven::spec`]).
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
    fn muscle_outputs<S: Scalar>(
        &self,
        k: usize,
        length: S,
        speed: S,
        x: &[S],
        c: &[S],
    ) -> upright_model::muscle::MuscleOutputs<S> {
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
}

impl MuscleDriven {
    /// `Σ_m (F_m / F_max,m)²`: compliant muscles' normalised tendon forces are states;
    /// rigid tendons carry the fibre's force along the path.
    fn squared_tendon_forces<S: Scalar>(&self, p: &Point<'_, S>) -> S {
        let n = self.model.ndof();
        let nm = self.model.muscles.len();
        let mut sum = S::cst(0.0);
        let rigid = self.compliant.len() < nm;
        let paths = rigid.then(|| self.paths.paths(&self.model, &p.x[..n], &p.x[n..2 * n]));
        for k in 0..nm {
            let f = match self.compliant.iter().position(|&i| i == k) {
                Some(j) => p.x[2 * n + nm + j],
                None => {
                    let Some(paths) = &paths else { continue };
                    let o = self.muscle_outputs(k, paths.lengths[k], paths.speeds[k], p.x, p.u);
                    o.tendon_force * (1.0 / self.muscles[k].max_isometric_force)
                }
            };
            sum += f * f;
        }
        sum
    }
}

/// The names of the effort's controls: muscles, then actuators.
fn control_names(model: &Model) -> Vec<String> {
    model
        .muscles
        .iter()
        .map(|m| m.name.clone())
        .chain(model.actuators.iter().map(|a| a.name.clone()))
        .collect()
}

impl OcpFunctions for MuscleDriven {
    fn dynamics<S: Scalar>(&self, p: &Point<'_, S>, xdot: &mut [S]) {
        let n = self.model.ndof();
        let nm = self.model.muscles.len();
        let na = self.model.actuators.len();
        xdot[..n].copy_from_slice(&p.x[n..2 * n]);
        xdot[n..2 * n].copy_from_slice(&p.u[nm + na..nm + na + n]);
        for (k, m) in self.muscles.iter().enumerate() {
            xdot[2 * n + k] = m.activation_derivative(p.u[k], p.x[2 * n + k]);
        }
        let nc = self.compliant.len();
        xdot[2 * n + nm..2 * n + nm + nc].copy_from_slice(&p.u[nm + na + n..nm + na + n + nc]);
    }

    fn path_constraints<S: Scalar>(&self, p: &Point<'_, S>, out: &mut [S]) {
        let n = self.model.ndof();
        let nm = self.model.muscles.len();
        let na = self.model.actuators.len();
        let (q, u) = (&p.x[..n], &p.x[n..2 * n]);
        let udot = &p.u[nm + na..nm + na + n];
        if na == 0 {
            let tau = self.dynamics.generalized_forces(&self.model, q, u, udot);
            out[..n].copy_from_slice(&tau);
        } else {
            let id = inverse_dynamics(
                &self.model,
                q,
                u,
                udot,
                Some(&p.u[nm..nm + na]),
                ForceSet::default(),
            );
            out[..n].copy_from_slice(&id.generalized_forces);
        }
        let paths = self.paths.paths(&self.model, q, u);
        let mut j = 0;
        for k in 0..nm {
            let o = self.muscle_outputs(k, paths.lengths[k], paths.speeds[k], p.x, p.u);
            for (d, r) in out[..n].iter_mut().enumerate() {
                *r -= paths.moment_arms[k][d] * o.tendon_force;
            }
            if self.compliant.get(j) == Some(&k) {
                out[n + j] = o.equilibrium_residual;
                j += 1;
            }
        }
    }

    fn integrands<S: Scalar>(&self, p: &Point<'_, S>, out: &mut [S]) {
        let n = self.model.ndof();
        let nm = self.model.muscles.len();
        let na = self.model.actuators.len();
        let nc = self.compliant.len();
        let sum_sq = |v: &[S]| v.iter().fold(S::cst(0.0), |a, &c| a + c * c);
        for (o, g) in out.iter_mut().zip(&self.goals) {
            *o = match g {
                MuscleGoal::ControlEffort(e) => p.u[..self.n_effort()].iter().zip(&e.weights).fold(
                    S::cst(0.0),
                    |a, (&c, &w)| {
                        let sq = c * c;
                        a + if e.exponent == 2.0 {
                            sq * w
                        } else {
                            sq.powf(0.5 * e.exponent) * w
                        }
                    },
                ),
                MuscleGoal::SquaredActivations => sum_sq(&p.x[2 * n..2 * n + nm]),
                MuscleGoal::SquaredTendonForces => self.squared_tendon_forces(p),
                MuscleGoal::ComBaseOfSupport { target_x } => {
                    let zeros = vec![S::cst(0.0); n];
                    let kin = kinematics(&self.model, &p.x[..n], &zeros, &zeros);
                    let d = center_of_mass(&self.model, &kin).position.x - *target_x;
                    d * d
                }
                MuscleGoal::SquaredAccelerations => sum_sq(&p.u[nm + na..nm + na + n]),
                MuscleGoal::SquaredTendonForceDerivatives => {
                    sum_sq(&p.u[nm + na + n..nm + na + n + nc])
                }
            };
        }
    }

    fn endpoint_constraints<S: Scalar>(&self, e: &Endpoints<'_, S>, out: &mut [S]) {
        let n = self.model.ndof();
        let mut i = 0;
        for (on, x, u) in [
            (self.activation_rest.0, e.x0, e.u0),
            (self.activation_rest.1, e.xf, e.uf),
        ] {
            if on {
                for (k, m) in self.muscles.iter().enumerate() {
                    out[i] = m.activation_derivative(u[k], x[2 * n + k]);
                    i += 1;
                }
            }
        }
    }
}

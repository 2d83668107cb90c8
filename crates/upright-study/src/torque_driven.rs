//! A torque-driven model as an optimal control problem in implicit form.
//!
//! States are every generalised coordinate `q` then every speed `u`; controls are the
//! model's actuator controls then one acceleration `u̇` per coordinate (a derivative control,
//! free at Hermite-Simpson midpoints). The dynamics are the kinematic identities `q' = u`,
//! `u' = u̇`; the equations of motion are the path constraints
//! `ID(q, u, u̇; controls) = 0` (inverse dynamics with gravity, passive and contact forces,
//! whose actuator forces come from the controls), one per coordinate, to be enforced at
//! midpoints too. Further path constraints bound the vertical (ground y) contact force of
//! named spheres. The two integrands are the control effort `Σ w_a |u_a|^p` and the summed
//! squared accelerations.
//!
//! Two choices make the problem solvable from a rough first guess (see BENCHMARKS.md):
//! - Friction uses the smooth minimum ([`FrictionModel::SmoothMin`], ε = 0.05) instead of
//!   OpenSim's kinked `min(v/v_t, 1)`.
//! - A sphere-force bound `F ∈ [a, b]` is imposed as `asinh(F/F₀) ∈ [asinh(a/F₀),
//!   asinh(b/F₀)]` with `F₀` = [`FORCE_SCALE`]: the same set (asinh is increasing), but the
//!   constraint keeps a usable gradient when a sphere has lifted off, where the force
//!   itself is exponentially flat and a solver cannot bring the sphere back.

use upright_model::dynamics::{inverse_dynamics, ForceSet};
use upright_model::force::FrictionModel;
use upright_model::Model;
use upright_ocp::{Bounds, OcpFunctions, OcpSpec, Point, Scalar, Trajectory};

/// Force scale `F₀` (N) of the asinh transform of sphere-force bounds.
pub const FORCE_SCALE: f64 = 1e-3;

/// Width of the rounded corner of the friction law used in predictions.
pub const FRICTION_EPSILON: f64 = 0.05;

/// Errors building the problem from a model.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum TorqueDrivenError {
    /// A named contact sphere does not exist.
    #[error("model `{model}` has no contact sphere named `{name}`; it has: {known}")]
    UnknownSphere {
        /// Model name.
        model: String,
        /// The name asked for.
        name: String,
        /// The spheres it has.
        known: String,
    },
    /// A named actuator does not exist.
    #[error("model `{model}` has no actuator named `{name}`; it has: {known}")]
    UnknownActuator {
        /// Model name.
        model: String,
        /// The name asked for.
        name: String,
        /// The actuators it has.
        known: String,
    },
}

/// The control-effort goal's shape: per-actuator weights and exponent.
#[derive(Debug, Clone, PartialEq)]
pub struct Effort {
    /// Weight per actuator, in model order.
    pub weights: Vec<f64>,
    /// Exponent p ≥ 2.
    pub exponent: f64,
}

/// What the problem asks for, beyond the model.
#[derive(Debug, Clone, PartialEq)]
pub struct Task {
    /// Duration `(min, max)` in seconds (equal for a fixed duration).
    pub duration: (f64, f64),
    /// Start posture (every coordinate), at rest.
    pub q_start: Vec<f64>,
    /// End posture (every coordinate), at rest.
    pub q_end: Vec<f64>,
    /// Coordinates (indices into `q`) whose end value is free within their bounds.
    pub free_at_end: Vec<usize>,
    /// Path bounds replacing the model's range, per coordinate index.
    pub coordinate_bounds: Vec<(usize, Bounds)>,
    /// Bound on every acceleration (rad/s² or m/s²).
    pub max_acceleration: f64,
    /// Weights of the two integrals: control effort, squared accelerations.
    pub weights: (f64, f64),
}

/// The problem's functions.
#[derive(Debug, Clone)]
pub struct TorqueDriven {
    model: Model,
    /// For each bounded sphere: its index in `model.contacts`.
    bounded: Vec<usize>,
    /// Bounds of each bounded sphere's vertical force (N).
    force_bounds: Vec<Bounds>,
    /// Control-effort shape.
    effort: Effort,
}

impl TorqueDriven {
    /// Binds `model` (its friction switched to the smooth minimum), with vertical-force
    /// path constraints on the spheres named in `sphere_bounds` (N) and the effort shape
    /// (per-actuator weights by name, default 1; exponent).
    pub fn new(
        mut model: Model,
        sphere_bounds: &[(String, Bounds)],
        actuator_weights: &[(String, f64)],
        exponent: f64,
    ) -> Result<Self, TorqueDrivenError> {
        model.set_friction_model(FrictionModel::SmoothMin {
            epsilon: FRICTION_EPSILON,
        });
        let mut bounded = Vec::new();
        let mut force_bounds = Vec::new();
        for (name, b) in sphere_bounds {
            let Some(i) = model
                .contacts
                .iter()
                .position(|c| model.spheres[c.sphere].name == *name)
            else {
                let known: Vec<&str> = model
                    .contacts
                    .iter()
                    .map(|c| model.spheres[c.sphere].name.as_str())
                    .collect();
                return Err(TorqueDrivenError::UnknownSphere {
                    model: model.name.clone(),
                    name: name.clone(),
                    known: known.join(", "),
                });
            };
            bounded.push(i);
            force_bounds.push(*b);
        }
        let mut weights = vec![1.0; model.actuators.len()];
        for (name, w) in actuator_weights {
            let Some(i) = model.actuators.iter().position(|a| a.name == *name) else {
                let known: Vec<&str> = model.actuators.iter().map(|a| a.name.as_str()).collect();
                return Err(TorqueDrivenError::UnknownActuator {
                    model: model.name.clone(),
                    name: name.clone(),
                    known: known.join(", "),
                });
            };
            weights[i] = *w;
        }
        Ok(Self {
            model,
            bounded,
            force_bounds,
            effort: Effort { weights, exponent },
        })
    }

    /// The model (with the friction law the problem uses).
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The description: start and end at rest at the task's postures, coordinate path
    /// bounds from the model's ranges (or the task's overrides), control bounds from the
    /// actuators, accelerations within `±max_acceleration`, the sphere-force constraints
    /// (transformed, see the module docs) and the two weighted integrals.
    pub fn spec(&self, task: &Task) -> OcpSpec {
        let m = &self.model;
        let names = m.dof_names();
        let (dmin, dmax) = task.duration;
        let mut s = OcpSpec::new(0.0, dmax);
        if dmax > dmin {
            s = s.free_final_time(Bounds::new(dmin, dmax));
        }
        for (i, n) in names.iter().enumerate() {
            let c = &m.coordinates[m.dofs()[i]];
            let range = task
                .coordinate_bounds
                .iter()
                .rev()
                .find(|(k, _)| *k == i)
                .map_or(Bounds::new(c.range[0], c.range[1]), |(_, b)| *b);
            s = s
                .state(&format!("{n}/value"), range)
                .initial(Bounds::fixed(task.q_start[i]))
                .r#final(if task.free_at_end.contains(&i) {
                    range
                } else {
                    Bounds::fixed(task.q_end[i])
                });
        }
        for n in &names {
            s = s
                .state(&format!("{n}/speed"), Bounds::free())
                .initial(Bounds::fixed(0.0))
                .r#final(Bounds::fixed(0.0));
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
        for n in &names {
            s = s.path_constraint(&format!("{n}/residual"), Bounds::fixed(0.0));
        }
        for (k, &i) in self.bounded.iter().enumerate() {
            let sphere = &m.spheres[m.contacts[i].sphere].name;
            let b = self.force_bounds[k];
            s = s.path_constraint(
                &format!("{sphere}/vertical_force (asinh of F/{FORCE_SCALE} N)"),
                Bounds::new(
                    (b.lower / FORCE_SCALE).asinh(),
                    (b.upper / FORCE_SCALE).asinh(),
                ),
            );
        }
        s.integral_cost("control_effort", task.weights.0)
            .integral_cost("squared_accelerations", task.weights.1)
    }

    /// A guess from coordinates `q[i]` at `times[i]`: speeds and accelerations by central
    /// differences, actuator controls from inverse dynamics (the generalised force each
    /// actuated coordinate needs, within the control range); the unactuated coordinates'
    /// residuals are left for the solver.
    pub fn guess(&self, times: &[f64], q: &[Vec<f64>]) -> Trajectory {
        let m = &self.model;
        let k = times.len();
        let u = crate::guess::central_differences(times, q);
        let udot = crate::guess::central_differences(times, &u);
        let mut states = Vec::with_capacity(k);
        let mut controls = Vec::with_capacity(k);
        for i in 0..k {
            let id = inverse_dynamics(m, &q[i], &u[i], &udot[i], None, ForceSet::default());
            let mut c: Vec<f64> = m
                .actuators
                .iter()
                .map(|a| {
                    let dof = m.dofs().iter().position(|&c| c == a.coordinate);
                    let need = dof.map_or(0.0, |d| id.generalized_forces[d]);
                    (need / a.optimal_force).clamp(a.control_range[0], a.control_range[1])
                })
                .collect();
            c.extend_from_slice(&udot[i]);
            let mut x = q[i].clone();
            x.extend_from_slice(&u[i]);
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
}

impl OcpFunctions for TorqueDriven {
    fn dynamics<S: Scalar>(&self, p: &Point<'_, S>, xdot: &mut [S]) {
        let n = self.model.ndof();
        let na = self.model.actuators.len();
        xdot[..n].copy_from_slice(&p.x[n..2 * n]);
        xdot[n..2 * n].copy_from_slice(&p.u[na..na + n]);
    }

    fn path_constraints<S: Scalar>(&self, p: &Point<'_, S>, out: &mut [S]) {
        let n = self.model.ndof();
        let na = self.model.actuators.len();
        let id = inverse_dynamics(
            &self.model,
            &p.x[..n],
            &p.x[n..2 * n],
            &p.u[na..na + n],
            Some(&p.u[..na]),
            ForceSet::default(),
        );
        out[..n].copy_from_slice(&id.generalized_forces);
        for (k, &i) in self.bounded.iter().enumerate() {
            out[n + k] = (id.contact.pairs[i].total().y * (1.0 / FORCE_SCALE)).asinh();
        }
    }

    fn integrands<S: Scalar>(&self, p: &Point<'_, S>, out: &mut [S]) {
        let n = self.model.ndof();
        let na = self.model.actuators.len();
        let e = &self.effort;
        out[0] = p.u[..na]
            .iter()
            .zip(&e.weights)
            .fold(S::cst(0.0), |a, (&c, &w)| {
                let sq = c * c;
                a + if e.exponent == 2.0 {
                    sq * w
                } else {
                    sq.powf(0.5 * e.exponent) * w
                }
            });
        out[1] = p.u[na..na + n].iter().fold(S::cst(0.0), |a, &c| a + c * c);
    }
}

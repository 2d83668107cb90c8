//! A torque-driven model as an optimal control problem in implicit form.
//!
//! States are every generalised coordinate `q` then every speed `u`; controls are the
//! model's actuator controls then one acceleration `u̇` per coordinate (a derivative control,
//! free at Hermite-Simpson midpoints). The dynamics are the kinematic identities `q' = u`,
//! `u' = u̇`; the equations of motion are the path constraints
//! `ID(q, u, u̇; controls) = 0` (inverse dynamics with gravity, passive and contact forces,
//! whose actuator forces come from the controls), one per coordinate, to be enforced at
//! midpoints too. Further path constraints bound the vertical (ground y) contact force of
//! named spheres (the `contact-force` constraint) and the horizontal position of planted
//! spheres (the `planted-spheres` constraint). One integrand per goal; the effort
//! controls are the actuators' torques.
//!
//! With a `torque-rate` goal the actuators' torques become states (after the speeds) and
//! their rates of change the first controls (derivative controls, free at midpoints);
//! [`Formulation::written`] turns such a trajectory back into the usual one (torques as
//! controls) and [`Formulation::in_own_variables`] the other way.
//!
//! Two choices make the problem solvable from a rough first guess (see BENCHMARKS.md):
//! - Friction uses the smooth minimum ([`FrictionModel::SmoothMin`], ε = 0.05) instead of
//!   OpenSim's kinked `min(v/v_t, 1)`.
//! - A sphere-force bound `F ∈ [a, b]` is imposed as `asinh(F/F₀) ∈ [asinh(a/F₀),
//!   asinh(b/F₀)]` with `F₀` = [`FORCE_SCALE`]: the same set (asinh is increasing), but the
//!   constraint keeps a usable gradient when a sphere has lifted off, where the force
//!   itself is exponentially flat and a solver cannot bring the sphere back.

use super::{
    differentiate, kinematic_states, with_goals, Formulation, FormulationKind, Statics, Task,
};
use crate::constraint::Requests;
use crate::error::ProblemError;
use crate::goal::{bind_all, AnyGoal, BoundGoal, GoalContext, GoalPoint};
use crate::guess::central_differences;
use upright_model::dynamics::{inverse_dynamics, kinematics, ForceSet};
use upright_model::force::FrictionModel;
use upright_model::Model;
use upright_ocp::{
    Bounds, MidpointControls, OcpFunctions, OcpSpec, Point, Scalar, Scheme, SolverSettings,
    Trajectory, TranscriptionSettings,
};

/// Force scale `F₀` (N) of the asinh transform of sphere-force bounds.
pub const FORCE_SCALE: f64 = 1e-3;

/// Width of the rounded corner of the friction law used in predictions.
pub const FRICTION_EPSILON: f64 = 0.05;

/// The problem's functions.
#[derive(Debug, Clone)]
pub struct TorqueDriven {
    model: Model,
    /// For each bounded sphere: its index in `model.contacts`.
    bounded: Vec<usize>,
    /// Bounds of each bounded sphere's vertical force (N).
    force_bounds: Vec<Bounds>,
    /// The goals, in integrand order.
    goals: Vec<BoundGoal>,
    /// Planted spheres: index in `model.spheres` and the tolerance (m) on its centre's
    /// horizontal displacement from the start posture.
    planted: Vec<(usize, f64)>,
    /// The bound on the torque rates (N·m/s) when the torques are states (a
    /// `torque-rate` goal), else `None`.
    torque_rates: Option<f64>,
}

impl TorqueDriven {
    /// Binds `model` (its friction switched to the smooth minimum), with vertical-force
    /// path constraints on the spheres `requests` bounds (N) and `goals` (control
    /// efforts over the actuators, by name).
    pub fn new(
        mut model: Model,
        requests: &Requests,
        goals: &[AnyGoal],
    ) -> Result<Self, ProblemError> {
        model.set_friction_model(FrictionModel::SmoothMin {
            epsilon: FRICTION_EPSILON,
        });
        let mut bounded = Vec::new();
        let mut force_bounds = Vec::new();
        for (name, b) in &requests.sphere_forces {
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
                return Err(ProblemError::UnknownSphere {
                    model: model.name.clone(),
                    name: name.clone(),
                    known: known.join(", "),
                });
            };
            bounded.push(i);
            force_bounds.push(*b);
        }
        let mut planted = Vec::new();
        for (name, tolerance) in &requests.planted_spheres {
            let Some(i) = model.spheres.iter().position(|s| s.name == *name) else {
                let known: Vec<&str> = model.spheres.iter().map(|s| s.name.as_str()).collect();
                return Err(ProblemError::UnknownSphere {
                    model: model.name.clone(),
                    name: name.clone(),
                    known: known.join(", "),
                });
            };
            planted.push((i, *tolerance));
        }
        let torque_rates = goals.iter().find_map(|g| match g {
            AnyGoal::TorqueRate(r) => Some(r.max_rate),
            _ => None,
        });
        let controls: Vec<String> = model.actuators.iter().map(|a| a.name.clone()).collect();
        let context = GoalContext {
            model: &model,
            controls: &controls,
            control_kind: "actuator",
        };
        let goals = bind_all(goals, &context)?;
        Ok(Self {
            model,
            bounded,
            force_bounds,
            goals,
            planted,
            torque_rates,
        })
    }

    /// The ground x position of every planted sphere's centre in posture `q`.
    fn planted_positions(&self, q: &[f64]) -> Vec<f64> {
        let zeros = vec![0.0; q.len()];
        let kin = kinematics(&self.model, q, &zeros, &zeros);
        self.planted
            .iter()
            .map(|&(i, _)| {
                let s = &self.model.spheres[i];
                kin.bodies[s.body].point_position(s.center).x
            })
            .collect()
    }

    /// The rate of every actuator's torque by central differences of `torques` at `times`,
    /// within the rate bound.
    fn rates(&self, times: &[f64], torques: &[Vec<f64>]) -> Vec<Vec<f64>> {
        let bound = self.torque_rates.unwrap_or(f64::INFINITY);
        central_differences(times, torques)
            .into_iter()
            .map(|r| r.into_iter().map(|v| v.clamp(-bound, bound)).collect())
            .collect()
    }
}

impl Formulation for TorqueDriven {
    fn kind(&self) -> FormulationKind {
        FormulationKind::Torque
    }

    /// The model (with the friction law the problem uses).
    fn model(&self) -> &Model {
        &self.model
    }

    fn goals(&self) -> &[BoundGoal] {
        &self.goals
    }

    /// Start and end at rest at the task's postures, coordinate path bounds from the
    /// task, control bounds from the actuators, accelerations within
    /// `±max_acceleration`, the residuals and sphere-force constraints (transformed, see
    /// the module docs) and one weighted integral per goal.
    fn spec(&self, task: &Task) -> OcpSpec {
        let m = &self.model;
        let names = m.dof_names();
        let mut s = kinematic_states(m, task);
        match self.torque_rates {
            None => {
                for a in &m.actuators {
                    s = s.control(&a.name, Bounds::new(a.control_range[0], a.control_range[1]));
                }
            }
            Some(bound) => {
                for a in &m.actuators {
                    s = s.state(
                        &format!("{}/torque", a.name),
                        Bounds::new(a.control_range[0], a.control_range[1]),
                    );
                }
                for a in &m.actuators {
                    s = s.derivative_control(&format!("{}/rate", a.name), Bounds::symmetric(bound));
                }
            }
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
        let x0 = self.planted_positions(&task.q_start);
        for (&(i, tolerance), x) in self.planted.iter().zip(x0) {
            s = s.path_constraint(
                &format!("{}/horizontal_position", m.spheres[i].name),
                Bounds::new(x - tolerance, x + tolerance),
            );
        }
        with_goals(s, &self.goals)
    }

    /// Free midpoint controls, residuals enforced at midpoints too, dense point blocks.
    fn transcription_settings(&self, scheme: Scheme, intervals: usize) -> TranscriptionSettings {
        let mut ts = TranscriptionSettings::new(scheme, intervals);
        ts.midpoint_controls = MidpointControls::Free;
        ts.path_constraints_at_midpoints = true;
        ts
    }

    fn statics(
        &self,
        _q_start: &[f64],
        _q_end: &[f64],
        _at: (bool, bool),
        _settings: &SolverSettings,
    ) -> Result<Statics, String> {
        Ok(Statics::default())
    }

    /// Speeds and accelerations by central differences, actuator controls from inverse
    /// dynamics (the generalised force each actuated coordinate needs, within the control
    /// range); the unactuated coordinates' residuals are left for the solver.
    fn guess(&self, _task: &Task, times: &[f64], q: &[Vec<f64>]) -> Trajectory {
        let m = &self.model;
        let k = times.len();
        let (u, udot) = differentiate(times, q);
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
        self.in_own_variables(&Trajectory {
            times: times.to_vec(),
            states,
            controls,
            parameters: Vec::new(),
        })
    }

    /// Torques moved from the states back to the controls, rates dropped.
    fn written(&self, traj: &Trajectory) -> Trajectory {
        if self.torque_rates.is_none() {
            return traj.clone();
        }
        let n = self.model.ndof();
        let na = self.model.actuators.len();
        let mut out = traj.clone();
        for (x, c) in out.states.iter_mut().zip(out.controls.iter_mut()) {
            c[..na].copy_from_slice(&x[2 * n..2 * n + na]);
            x.truncate(2 * n);
        }
        out
    }

    /// Torques appended to the states, rates by central differences in their place.
    fn in_own_variables(&self, traj: &Trajectory) -> Trajectory {
        if self.torque_rates.is_none() {
            return traj.clone();
        }
        let n = self.model.ndof();
        let na = self.model.actuators.len();
        let torques: Vec<Vec<f64>> = traj.controls.iter().map(|c| c[..na].to_vec()).collect();
        let rates = self.rates(&traj.times, &torques);
        let mut out = traj.clone();
        for ((x, c), (t, r)) in out
            .states
            .iter_mut()
            .zip(out.controls.iter_mut())
            .zip(torques.iter().zip(&rates))
        {
            x.truncate(2 * n);
            x.extend_from_slice(t);
            c[..na].copy_from_slice(r);
        }
        out
    }

    fn describe(&self) -> String {
        "torque-driven".to_string()
    }
}

impl TorqueDriven {
    /// The actuators' torques (controls, or states with a `torque-rate` goal) at `p`.
    fn torques<'a, S: Scalar>(&self, p: &'a Point<'_, S>) -> &'a [S] {
        let n = self.model.ndof();
        let na = self.model.actuators.len();
        match self.torque_rates {
            None => &p.u[..na],
            Some(_) => &p.x[2 * n..2 * n + na],
        }
    }
}

impl OcpFunctions for TorqueDriven {
    fn dynamics<S: Scalar>(&self, p: &Point<'_, S>, xdot: &mut [S]) {
        let n = self.model.ndof();
        let na = self.model.actuators.len();
        xdot[..n].copy_from_slice(&p.x[n..2 * n]);
        xdot[n..2 * n].copy_from_slice(&p.u[na..na + n]);
        if self.torque_rates.is_some() {
            xdot[2 * n..2 * n + na].copy_from_slice(&p.u[..na]);
        }
    }

    fn path_constraints<S: Scalar>(&self, p: &Point<'_, S>, out: &mut [S]) {
        let n = self.model.ndof();
        let na = self.model.actuators.len();
        let id = inverse_dynamics(
            &self.model,
            &p.x[..n],
            &p.x[n..2 * n],
            &p.u[na..na + n],
            Some(self.torques(p)),
            ForceSet::default(),
        );
        out[..n].copy_from_slice(&id.generalized_forces);
        for (k, &i) in self.bounded.iter().enumerate() {
            out[n + k] = (id.contact.pairs[i].total().y * (1.0 / FORCE_SCALE)).asinh();
        }
        let base = n + self.bounded.len();
        for (k, &(i, _)) in self.planted.iter().enumerate() {
            let sphere = &self.model.spheres[i];
            out[base + k] = id.kinematics.bodies[sphere.body]
                .point_position(sphere.center)
                .x;
        }
    }

    fn integrands<S: Scalar>(&self, p: &Point<'_, S>, out: &mut [S]) {
        let n = self.model.ndof();
        let na = self.model.actuators.len();
        let point = GoalPoint {
            model: &self.model,
            time: p.t,
            q: &p.x[..n],
            speeds: &p.x[n..2 * n],
            accelerations: &p.u[na..na + n],
            effort_controls: self.torques(p),
            muscles: None,
            control_rates: self.torque_rates.map(|_| &p.u[..na]),
        };
        for (o, g) in out.iter_mut().zip(&self.goals) {
            *o = g.integrand(&point);
        }
    }
}

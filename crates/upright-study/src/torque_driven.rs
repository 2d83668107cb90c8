//! A torque-driven model as an optimal control problem in implicit form.
//!
//! States are every generalised coordinate `q` then every speed `u`; controls are the
//! model's actuator controls then one acceleration `u̇` per coordinate (a derivative control,
//! free at Hermite-Simpson midpoints). The dynamics are the kinematic identities `q' = u`,
//! `u' = u̇`; the equations of motion are the path constraints
//! `ID(q, u, u̇; controls) = 0` (inverse dynamics with gravity, passive and contact forces,
//! whose actuator forces come from the controls), one per coordinate, to be enforced at
//! midpoints too. Further path constraints bound the vertical (ground y) contact force of
//! named spheres. The two integrands are the summed squared controls and the summed
//! squared accelerations.

use upright_model::dynamics::{inverse_dynamics, ForceSet};
use upright_model::Model;
use upright_ocp::{Bounds, OcpFunctions, OcpSpec, Point, Scalar};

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
}

/// The problem's functions.
#[derive(Debug, Clone)]
pub struct TorqueDriven {
    model: Model,
    /// For each bounded sphere: its index in `model.contacts`.
    bounded: Vec<usize>,
}

impl TorqueDriven {
    /// Binds `model`, with vertical-force path constraints on the spheres named in
    /// `sphere_bounds`.
    pub fn new(
        model: Model,
        sphere_bounds: &[(String, Bounds)],
    ) -> Result<(Self, Vec<Bounds>), TorqueDrivenError> {
        let mut bounded = Vec::new();
        let mut bounds = Vec::new();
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
            bounds.push(*b);
        }
        Ok((Self { model, bounded }, bounds))
    }

    /// The model.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The description: fixed `duration`, start and end at rest at `q_start`, `q_end`,
    /// coordinate path bounds from the model's ranges, control bounds from the actuators,
    /// accelerations within `±max_acceleration`; weights of the two integrals.
    pub fn spec(
        &self,
        duration: f64,
        q_start: &[f64],
        q_end: &[f64],
        sphere_bounds: &[Bounds],
        max_acceleration: f64,
        weights: (f64, f64),
    ) -> OcpSpec {
        let m = &self.model;
        let names = m.dof_names();
        let mut s = OcpSpec::new(0.0, duration);
        for (i, n) in names.iter().enumerate() {
            let c = &m.coordinates[m.dofs()[i]];
            s = s
                .state(&format!("{n}/value"), Bounds::new(c.range[0], c.range[1]))
                .initial(Bounds::fixed(q_start[i]))
                .r#final(Bounds::fixed(q_end[i]));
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
            s = s.derivative_control(&format!("{n}/accel"), Bounds::symmetric(max_acceleration));
        }
        for n in &names {
            s = s.path_constraint(&format!("{n}/residual"), Bounds::fixed(0.0));
        }
        for (k, &i) in self.bounded.iter().enumerate() {
            let sphere = &m.spheres[m.contacts[i].sphere].name;
            s = s.path_constraint(&format!("{sphere}/vertical_force"), sphere_bounds[k]);
        }
        s.integral_cost("control_effort", weights.0)
            .integral_cost("squared_accelerations", weights.1)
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
            out[n + k] = id.contact.pairs[i].total().y;
        }
    }

    fn integrands<S: Scalar>(&self, p: &Point<'_, S>, out: &mut [S]) {
        let n = self.model.ndof();
        let na = self.model.actuators.len();
        out[0] = p.u[..na].iter().fold(S::cst(0.0), |a, &c| a + c * c);
        out[1] = p.u[na..na + n].iter().fold(S::cst(0.0), |a, &c| a + c * c);
    }
}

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
//! fibre-tendon equilibrium residual = 0. One integrand per goal ([`crate::goal`]; the
//! effort controls are the excitations, then the actuators' controls). Optional endpoint
//! constraints: zero activation derivative (`e = a`) at the start and/or end
//! (`activation-rest`); optional fixed normalised tendon forces at either end, from the
//! static-posture problem (`static-tendon-forces`, [`Formulation::statics`]).
//!
//! Muscle paths come through [`PathCache`] and, for models without coordinate actuators,
//! inverse dynamics through [`InverseDynamicsCache`]: expanded once per point and lifted
//! into the derivative scalars exactly (see [`crate::path_taylor`] and
//! [`crate::dynamics_taylor`]).

use super::{
    differentiate, kinematic_states, with_goals, Formulation, FormulationKind, Statics, Task,
};
use crate::constraint::Requests;
use crate::dynamics_taylor::InverseDynamicsCache;
use crate::error::ProblemError;
use crate::goal::{bind_all, AnyGoal, BoundGoal, GoalContext, GoalPoint};
use crate::path_taylor::PathCache;
use crate::static_posture::StaticPosture;
use upright_model::dynamics::{inverse_dynamics, ForceSet};
use upright_model::muscle::{DeGrooteFregly, Tendon};
use upright_model::Model;
use upright_ocp::{
    Bounds, Endpoints, MidpointControls, OcpFunctions, OcpSpec, Point, Scalar, Scheme,
    SolverSettings, Trajectory, TranscriptionSettings,
};

/// The problem's functions.
#[derive(Debug, Clone)]
pub struct MuscleDriven {
    pub(super) model: Model,
    pub(super) muscles: Vec<DeGrooteFregly>,
    /// Muscles (indices) with an implicit compliant tendon, in state order.
    pub(super) compliant: Vec<usize>,
    goals: Vec<BoundGoal>,
    /// Zero activation derivative at the start, at the end.
    activation_rest: (bool, bool),
    pub(super) paths: PathCache,
    dynamics: InverseDynamicsCache,
}

impl MuscleDriven {
    /// Binds `model` with one set of DGF properties per muscle (model order, already
    /// validated), the activation-rest ends `requests` asks for and `goals` (control
    /// efforts over the muscles' excitations and the actuators' controls, by name).
    pub fn new(
        model: Model,
        muscles: Vec<DeGrooteFregly>,
        requests: &Requests,
        goals: &[AnyGoal],
    ) -> Result<Self, ProblemError> {
        if model.muscles.is_empty() {
            return Err(ProblemError::NoMuscles(model.name.clone()));
        }
        if muscles.len() != model.muscles.len() {
            return Err(ProblemError::MuscleCount {
                model: model.name.clone(),
                expected: model.muscles.len(),
                found: muscles.len(),
            });
        }
        let mut compliant = Vec::new();
        for (k, (m, p)) in model.muscles.iter().zip(&muscles).enumerate() {
            if p.ignore_activation_dynamics {
                return Err(ProblemError::Unsupported {
                    muscle: m.name.clone(),
                    what: "ignore_activation_dynamics",
                });
            }
            match p.tendon() {
                Tendon::Rigid => {}
                Tendon::Implicit => compliant.push(k),
                Tendon::Explicit => {
                    return Err(ProblemError::Unsupported {
                        muscle: m.name.clone(),
                        what: "an explicit compliant tendon",
                    })
                }
            }
        }
        let controls: Vec<String> = model
            .muscles
            .iter()
            .map(|m| m.name.clone())
            .chain(model.actuators.iter().map(|a| a.name.clone()))
            .collect();
        let context = GoalContext {
            model: &model,
            controls: &controls,
            control_kind: "muscle or actuator",
        };
        let goals = bind_all(goals, &context)?;
        Ok(Self {
            model,
            muscles,
            compliant,
            goals,
            activation_rest: requests.activation_rest,
            paths: PathCache::default(),
            dynamics: InverseDynamicsCache::default(),
        })
    }

    /// The muscles' properties as the problem uses them (model order).
    pub fn muscles(&self) -> &[DeGrooteFregly] {
        &self.muscles
    }

    /// Muscles with an implicit compliant tendon (indices, in state order).
    pub fn compliant(&self) -> &[usize] {
        &self.compliant
    }

    /// The static posture at `q` with the study's muscles, solved with `settings`; `what`
    /// names the end in messages.
    fn static_at(
        &self,
        q: &[f64],
        what: &str,
        settings: &SolverSettings,
    ) -> Result<crate::static_posture::PostureSolution, String> {
        let sp = StaticPosture::new(self.model.clone(), self.muscles.clone(), q.to_vec())?;
        let sol = sp
            .solve(settings)
            .map_err(|e| format!("static posture at `{what}` (static-tendon-forces): {e}"))?;
        if !sol.converged {
            return Err(format!(
                "static posture at `{what}` (static-tendon-forces) did not converge: {}; the muscles may be unable to hold that posture",
                sol.status
            ));
        }
        Ok(sol)
    }
}

impl Formulation for MuscleDriven {
    fn kind(&self) -> FormulationKind {
        FormulationKind::Muscle {
            compliant: !self.compliant.is_empty(),
        }
    }

    fn model(&self) -> &Model {
        &self.model
    }

    fn goals(&self) -> &[BoundGoal] {
        &self.goals
    }

    /// Start and end at rest at the task's postures, coordinate path bounds,
    /// activations within the excitation bounds (free at the start), normalised tendon
    /// forces within [0, 5] (fixed at the ends whose static posture the task holds),
    /// accelerations within `±max_acceleration`, the residuals as path constraints, the
    /// activation-rest endpoint constraints and one weighted integral per goal.
    fn spec(&self, task: &Task) -> OcpSpec {
        let m = &self.model;
        let names = m.dof_names();
        let mut s = kinematic_states(m, task);
        for (mu, p) in m.muscles.iter().zip(&self.muscles) {
            s = s.state(
                &format!("{}/activation", mu.name),
                Bounds::new(p.min_control, p.max_control),
            );
        }
        for &k in &self.compliant {
            s = s.state(
                &format!("{}/normalized_tendon_force", m.muscles[k].name),
                Bounds::new(0.0, 5.0),
            );
            if let Some(st) = &task.statics.start {
                s = s.initial(Bounds::fixed(st.normalized_tendon_forces[k]));
            }
            if let Some(st) = &task.statics.end {
                s = s.r#final(Bounds::fixed(st.normalized_tendon_forces[k]));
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
        with_goals(s, &self.goals)
    }

    /// Interpolated midpoint controls, residuals enforced at midpoints too, and each
    /// point's Jacobian and Hessian blocks as sparse as the functions (each muscle's
    /// states couple only with its own controls and the coordinates).
    fn transcription_settings(&self, scheme: Scheme, intervals: usize) -> TranscriptionSettings {
        let mut ts = TranscriptionSettings::new(scheme, intervals);
        ts.midpoint_controls = MidpointControls::Interpolated;
        ts.path_constraints_at_midpoints = true;
        ts.sparse_local_patterns = true;
        ts
    }

    /// The least-Σa² activations holding the start and/or end posture still; their
    /// normalised tendon forces are fixed there and their activations seed the guess.
    fn statics(
        &self,
        q_start: &[f64],
        q_end: &[f64],
        at: (bool, bool),
        settings: &SolverSettings,
    ) -> Result<Statics, String> {
        let start = match at.0 {
            true => Some(self.static_at(q_start, "task.initial", settings)?),
            false => None,
        };
        let end = match at.1 {
            true => Some(self.static_at(q_end, "task.final", settings)?),
            false => None,
        };
        Ok(Statics { start, end })
    }

    /// Speeds and accelerations by central differences; activations and excitations
    /// linear between the static postures' (constant from one, or
    /// `task.guess_activation` without any), clamped to the excitation bounds; normalised
    /// tendon forces at fibre-tendon equilibrium (0.1 where there is none).
    fn guess(&self, task: &Task, times: &[f64], q: &[Vec<f64>]) -> Trajectory {
        let m = &self.model;
        let k = times.len();
        let nm = m.muscles.len();
        let (a0, a1) = match (&task.statics.start, &task.statics.end) {
            (Some(s), Some(e)) => (s.activations.clone(), e.activations.clone()),
            (Some(s), None) => (s.activations.clone(), s.activations.clone()),
            (None, Some(e)) => (e.activations.clone(), e.activations.clone()),
            (None, None) => (
                vec![task.guess_activation; nm],
                vec![task.guess_activation; nm],
            ),
        };
        let (u, udot) = differentiate(times, q);
        let mut states = Vec::with_capacity(k);
        let mut controls = Vec::with_capacity(k);
        for i in 0..k {
            let f = i as f64 / (k.max(2) - 1) as f64;
            let mut x = q[i].clone();
            x.extend_from_slice(&u[i]);
            let act: Vec<f64> = self
                .muscles
                .iter()
                .zip(a0.iter().zip(&a1))
                .map(|(p, (a, b))| (a + (b - a) * f).clamp(p.min_control, p.max_control))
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

    fn describe(&self) -> String {
        format!(
            "muscle-driven, {} muscles ({} with compliant tendons)",
            self.model.muscles.len(),
            self.compliant.len()
        )
    }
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
        let values = self.values_at(p);
        let point = GoalPoint {
            model: &self.model,
            time: p.t,
            q: &p.x[..n],
            speeds: &p.x[n..2 * n],
            accelerations: &p.u[nm + na..nm + na + n],
            effort_controls: &p.u[..nm + na],
            muscles: Some(&values),
            control_rates: None,
        };
        for (o, g) in out.iter_mut().zip(&self.goals) {
            *o = g.integrand(&point);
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

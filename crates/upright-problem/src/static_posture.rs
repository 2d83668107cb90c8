//! The static-posture problem (the seed's eq. 5.7, MocoInverse-like): the muscle
//! activations that hold the model still at a posture `q` with the least `Σ a²`, and the
//! normalised tendon forces they give (fibre-tendon equilibrium at rest for compliant
//! tendons).
//!
//! Solved with the optimal-control layer as a trivial trajectory: states are the
//! activations (and normalised tendon forces), constant (zero derivatives) over one
//! backward-Euler interval of 1 s; the path constraints are the muscle-driven problem's
//! residuals at zero speeds and accelerations; the integrand is `Σ a²`.

use crate::dynamics_taylor::InverseDynamicsCache;
use crate::path_taylor::PathCache;
use upright_model::muscle::{DeGrooteFregly, Tendon};
use upright_model::Model;
use upright_ocp::{
    Bounds, Ocp, OcpFunctions, OcpSpec, Point, Scalar, Scheme, SolveStatus, SolverSettings,
    Trajectory, Transcription, TranscriptionSettings,
};

/// The problem's functions at one posture.
#[derive(Debug, Clone)]
pub struct StaticPosture {
    model: Model,
    muscles: Vec<DeGrooteFregly>,
    compliant: Vec<usize>,
    q: Vec<f64>,
    paths: PathCache,
    dynamics: InverseDynamicsCache,
}

/// What holds the posture.
#[derive(Debug, Clone, PartialEq)]
pub struct PostureSolution {
    /// Solver status.
    pub status: SolveStatus,
    /// Whether it converged.
    pub converged: bool,
    /// Activation per muscle (model order).
    pub activations: Vec<f64>,
    /// Normalised tendon force per muscle (tendon force over max isometric force).
    pub normalized_tendon_forces: Vec<f64>,
    /// Tendon force per muscle (N).
    pub tendon_forces: Vec<f64>,
    /// Per generalised coordinate, what inverse dynamics needs at rest minus what the
    /// muscles give (N·m or N); zero when the posture is held.
    pub residuals: Vec<f64>,
    /// `Σ a²`.
    pub objective: f64,
}

impl StaticPosture {
    /// The problem for `model` with `muscles` (model order; rigid or implicit tendons)
    /// at coordinates `q` (every generalised coordinate).
    pub fn new(model: Model, muscles: Vec<DeGrooteFregly>, q: Vec<f64>) -> Result<Self, String> {
        if muscles.len() != model.muscles.len() || q.len() != model.ndof() {
            return Err(format!(
                "static posture: {} muscle property sets and {} coordinates given; model `{}` has {} and {}",
                muscles.len(),
                q.len(),
                model.name,
                model.muscles.len(),
                model.ndof()
            ));
        }
        let mut compliant = Vec::new();
        for (k, p) in muscles.iter().enumerate() {
            match p.tendon() {
                Tendon::Rigid => {}
                Tendon::Implicit => compliant.push(k),
                Tendon::Explicit => {
                    return Err(format!(
                        "static posture: muscle `{}` has an explicit compliant tendon; accepted: rigid or implicit",
                        model.muscles[k].name
                    ))
                }
            }
        }
        Ok(Self {
            model,
            muscles,
            compliant,
            q,
            paths: PathCache::default(),
            dynamics: InverseDynamicsCache::default(),
        })
    }

    fn spec(&self) -> OcpSpec {
        let m = &self.model;
        let mut s = OcpSpec::new(0.0, 1.0);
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
        }
        for n in m.dof_names() {
            s = s.path_constraint(&format!("{n}/residual"), Bounds::fixed(0.0));
        }
        for &k in &self.compliant {
            s = s.path_constraint(
                &format!("{}/equilibrium_residual", m.muscles[k].name),
                Bounds::fixed(0.0),
            );
        }
        s.integral_cost("squared_activations", 1.0)
    }

    /// Tendon forces (N) and equilibrium residuals of every muscle at state `x`.
    fn forces<S: Scalar>(&self, x: &[S], lengths: &[S]) -> (Vec<S>, Vec<S>) {
        let nm = self.muscles.len();
        let mut forces = Vec::with_capacity(nm);
        let mut residuals = Vec::new();
        let zero = S::cst(0.0);
        for (k, p) in self.muscles.iter().enumerate() {
            match self.compliant.iter().position(|&i| i == k) {
                None => forces.push(p.rigid_tendon(lengths[k], zero, x[k]).tendon_force),
                Some(j) => {
                    let o = p.implicit_tendon(lengths[k], zero, x[k], x[nm + j], zero);
                    forces.push(o.tendon_force);
                    residuals.push(o.equilibrium_residual);
                }
            }
        }
        (forces, residuals)
    }

    /// Solves with `settings`.
    pub fn solve(&self, settings: &SolverSettings) -> Result<PostureSolution, String> {
        let ts = TranscriptionSettings::new(Scheme::Euler, 1);
        let ocp = Ocp::new(self.spec(), self.clone()).map_err(|e| e.to_string())?;
        let t = Transcription::new(ocp, ts).map_err(|e| e.to_string())?;
        let nm = self.muscles.len();
        let pv =
            upright_model::path::PathValues::new(&self.model, &self.q, &vec![0.0; self.q.len()]);
        let mut x0: Vec<f64> = vec![0.1; nm];
        for &k in &self.compliant {
            x0.push(
                self.muscles[k]
                    .equilibrium_normalized_tendon_force(pv.lengths[k], 0.0, 0.1)
                    .unwrap_or(0.1),
            );
        }
        let guess = Trajectory {
            times: vec![0.0, 1.0],
            states: vec![x0.clone(), x0],
            controls: vec![Vec::new(), Vec::new()],
            parameters: Vec::new(),
        };
        let sol = t.solve(&guess, settings).map_err(|e| e.to_string())?;
        let x = sol.reached().states[0].clone();
        let zeros = vec![0.0; self.q.len()];
        let paths = self.paths.paths(&self.model, &self.q, &zeros);
        let (forces, _) = self.forces(&x, &paths.lengths);
        let tau = self
            .dynamics
            .generalized_forces(&self.model, &self.q, &zeros, &zeros);
        let residuals = tau
            .iter()
            .enumerate()
            .map(|(d, t)| {
                t - forces
                    .iter()
                    .enumerate()
                    .map(|(k, f)| paths.moment_arms[k][d] * f)
                    .sum::<f64>()
            })
            .collect();
        Ok(PostureSolution {
            status: sol.status,
            converged: sol.converged(),
            activations: x[..nm].to_vec(),
            normalized_tendon_forces: forces
                .iter()
                .zip(&self.muscles)
                .map(|(f, p)| f / p.max_isometric_force)
                .collect(),
            tendon_forces: forces,
            residuals,
            objective: x[..nm].iter().map(|a| a * a).sum(),
        })
    }
}

impl OcpFunctions for StaticPosture {
    fn dynamics<S: Scalar>(&self, _p: &Point<'_, S>, _xdot: &mut [S]) {}

    fn path_constraints<S: Scalar>(&self, p: &Point<'_, S>, out: &mut [S]) {
        let n = self.model.ndof();
        let q: Vec<S> = self.q.iter().map(|&v| S::cst(v)).collect();
        let zeros = vec![S::cst(0.0); n];
        let tau = self
            .dynamics
            .generalized_forces(&self.model, &q, &zeros, &zeros);
        let paths = self.paths.paths(&self.model, &q, &zeros);
        let (forces, residuals) = self.forces(p.x, &paths.lengths);
        for (d, o) in out[..n].iter_mut().enumerate() {
            *o = tau[d];
            for (k, f) in forces.iter().enumerate() {
                *o -= paths.moment_arms[k][d] * *f;
            }
        }
        out[n..].copy_from_slice(&residuals);
    }

    fn integrands<S: Scalar>(&self, p: &Point<'_, S>, out: &mut [S]) {
        let nm = self.muscles.len();
        out[0] = p.x[..nm].iter().fold(S::cst(0.0), |a, &v| a + v * v);
    }
}

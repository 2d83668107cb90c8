//! What an equilibrium run reports: the posture, contact forces, residual wrench and
//! timings of each method, serialised as `equilibrium.json`.

use crate::statics::Stability;
use crate::system::System;
use crate::wrench::net_wrench;
use serde::Serialize;
use std::collections::BTreeMap;
use upright_model::coordinate::MotionType;
use upright_model::dynamics::{inverse_dynamics_into, ForceSet, InverseDynamics};

/// How a method got its posture.
#[derive(Clone, Debug, Serialize)]
#[serde(untagged)]
pub enum MethodDetails {
    /// The free fall's integration.
    FreeFall {
        /// Simulated time at the stop (s).
        simulated_seconds: f64,
        /// Accepted steps.
        steps: usize,
        /// Rejected steps.
        rejected_steps: usize,
        /// Evaluations of the equations of motion.
        evaluations: usize,
        /// Jacobian evaluations.
        jacobians: usize,
    },
    /// The Newton solve.
    Static {
        /// Newton iterations.
        iterations: usize,
        /// Largest free generalised force left (N or N·m).
        residual: f64,
        /// Coordinates held at their start because any value is an equilibrium.
        neutral_coordinates: Vec<String>,
        /// Eigenvalues of the stiffness on the other free coordinates (N/m, N·m/rad).
        stiffness_eigenvalues: Vec<f64>,
        /// Stable, singular (not unique) or unstable.
        stability: Stability,
    },
}

/// The result of one method (keys as issue 4 lists them, plus details).
#[derive(Clone, Debug, Serialize)]
pub struct MethodResult {
    /// `free-fall` or `static`.
    pub method: &'static str,
    /// Every generalised coordinate (rad or m).
    pub coordinates: BTreeMap<String, f64>,
    /// Contact force on each sphere in play (N, ground).
    pub contact_forces: BTreeMap<String, [f64; 3]>,
    /// Net external force on the whole body: gravity plus contacts (N, ground).
    pub net_force_newtons: [f64; 3],
    /// Net external moment about the whole-body centre of mass (N·m, ground).
    pub net_moment_newton_metres: [f64; 3],
    /// Body weight (N).
    pub body_weight_newtons: f64,
    /// Simulated time until the speeds last exceeded the rest tolerance (free fall only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub settle_time_seconds: Option<f64>,
    /// Wall-clock time of the method (s).
    pub wall_seconds: f64,
    /// Generalised force each lock carries (N·m or N).
    pub lock_generalized_forces: BTreeMap<String, f64>,
    /// Whole-body centre of mass (m, ground).
    pub center_of_mass: [f64; 3],
    /// How the posture was found.
    pub details: MethodDetails,
    /// Every generalised coordinate in model order (for comparisons).
    #[serde(skip)]
    pub q: Vec<f64>,
}

/// The report of [`crate::equilibrium()`].
#[derive(Clone, Debug, Serialize)]
pub struct EquilibriumReport {
    /// Model file.
    pub model: String,
    /// Locked coordinates (rad or m).
    pub locks: BTreeMap<String, f64>,
    /// Free coordinates, in state order.
    pub free_coordinates: Vec<String>,
    /// Contact pairs in play.
    pub contacts: Vec<String>,
    /// One entry per method run.
    pub runs: Vec<MethodResult>,
    /// With both methods: the largest difference of any coordinate (rad or m).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_coordinate_difference: Option<f64>,
    /// Coordinates in model order, with whether each is an angle.
    #[serde(skip)]
    pub coordinate_kinds: Vec<(String, bool)>,
}

/// Evaluate a posture `q` (every generalised coordinate) with speeds `u`: contact forces,
/// residual wrench, lock forces.
pub(crate) fn evaluate(
    sys: &System,
    method: &'static str,
    q: &[f64],
    u: &[f64],
    wall_seconds: f64,
    settle: Option<f64>,
    details: MethodDetails,
) -> MethodResult {
    let m = &sys.model;
    let mut ws = InverseDynamics::workspace();
    let zeros = vec![0.0; q.len()];
    let tau = inverse_dynamics_into(m, q, u, &zeros, None, ForceSet::default(), &mut ws).to_vec();
    let w = net_wrench(m, &ws);
    let names = m.dof_names();
    MethodResult {
        method,
        coordinates: names
            .iter()
            .zip(q)
            .map(|(n, &v)| (n.to_string(), v))
            .collect(),
        contact_forces: m
            .contacts
            .iter()
            .zip(&ws.contact.pairs)
            .map(|(c, f)| (m.spheres[c.sphere].name.clone(), f.total().to_array()))
            .collect(),
        net_force_newtons: w.force,
        net_moment_newton_metres: w.moment,
        body_weight_newtons: w.body_weight,
        settle_time_seconds: settle,
        wall_seconds,
        lock_generalized_forces: sys
            .locked()
            .iter()
            .map(|&(i, _)| (names[i].to_string(), tau[i]))
            .collect(),
        center_of_mass: w.center_of_mass,
        details,
        q: q.to_vec(),
    }
}

/// Coordinates in model order with whether each is an angle.
pub(crate) fn coordinate_kinds(sys: &System) -> Vec<(String, bool)> {
    let m = &sys.model;
    m.dofs()
        .iter()
        .map(|&c| {
            let co = &m.coordinates[c];
            (co.name.clone(), co.motion != MotionType::Translational)
        })
        .collect()
}

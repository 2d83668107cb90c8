//! The plain description of an optimal control problem: names, bounds, terms and weights.
//!
//! An [`OcpSpec`] says *what* the variables, constraints and cost terms are; the
//! functions that compute them are supplied apart, through [`crate::OcpFunctions`].
//! [`crate::Ocp::new`] checks that the two agree.

use crate::bounds::Bounds;
use serde::{Deserialize, Serialize};

/// A state variable: its bounds over the whole path and at the two ends.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StateSpec {
    /// Unique name (used in reports and result files).
    pub name: String,
    /// Bounds at every point of the path.
    pub bounds: Bounds,
    /// Bounds at the initial time (intersected with `bounds`).
    pub initial: Bounds,
    /// Bounds at the final time (intersected with `bounds`).
    pub r#final: Bounds,
}

/// How a control is treated at Hermite-Simpson midpoints.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum MidpointRule {
    /// Follow the transcription setting ([`crate::MidpointControls`]).
    #[default]
    AsTranscription,
    /// Always a free variable at midpoints (for derivative variables of implicit dynamics,
    /// such as generalised accelerations, which must not be tied to their neighbours).
    AlwaysFree,
}

/// A control variable.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ControlSpec {
    /// Unique name.
    pub name: String,
    /// Bounds at every point of the path.
    pub bounds: Bounds,
    /// Bounds at the initial time (intersected with `bounds`).
    pub initial: Bounds,
    /// Bounds at the final time (intersected with `bounds`).
    pub r#final: Bounds,
    /// Treatment at Hermite-Simpson midpoints.
    pub midpoint: MidpointRule,
}

/// A static parameter (one value for the whole trajectory).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ParameterSpec {
    /// Unique name.
    pub name: String,
    /// Bounds.
    pub bounds: Bounds,
}

/// A named constraint `lower <= g <= upper` (path or endpoint).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ConstraintSpec {
    /// Unique name.
    pub name: String,
    /// Bounds on the constraint function's value.
    pub bounds: Bounds,
}

/// A named cost term with its weight.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CostSpec {
    /// Unique name (reported with its value in every solution).
    pub name: String,
    /// Weight multiplying the term in the objective.
    pub weight: f64,
}

/// The description of an optimal control problem.
///
/// ```text
/// minimise   Σ_j w_j ∫_{t0}^{tf} L_j(t, x, u, p) dt  +  Σ_m w_m M_m(t0, tf, x(t0), x(tf), u(t0), u(tf), p)
/// subject to x' = f(t, x, u, p),  path constraints g_l <= c(t, x, u, p) <= g_u,
///            endpoint constraints e_l <= e(...) <= e_u, and bounds on x, u, p, t0, tf.
/// ```
/// Implicit dynamics are written by declaring the derivative variables as controls (with
/// [`MidpointRule::AlwaysFree`]), making the kinematic part of `f` return them, and adding the
/// residual as a path constraint with bounds `[0, 0]`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct OcpSpec {
    /// States, in the order the functions see them.
    pub states: Vec<StateSpec>,
    /// Controls, in the order the functions see them.
    pub controls: Vec<ControlSpec>,
    /// Static parameters.
    pub parameters: Vec<ParameterSpec>,
    /// Initial time: fixed (`[t, t]`) or free within bounds.
    pub initial_time: Bounds,
    /// Final time: fixed or free within bounds.
    pub final_time: Bounds,
    /// Path constraints, in the order `path_constraints` writes them.
    pub path_constraints: Vec<ConstraintSpec>,
    /// Endpoint constraints, in the order `endpoint_constraints` writes them.
    pub endpoint_constraints: Vec<ConstraintSpec>,
    /// Integral (Lagrange) cost terms, in the order `integrands` writes them.
    pub integral_costs: Vec<CostSpec>,
    /// Endpoint (Mayer) cost terms, in the order `endpoint_costs` writes them.
    pub endpoint_costs: Vec<CostSpec>,
}

impl OcpSpec {
    /// An empty problem on the fixed time interval `[t0, tf]`.
    pub fn new(t0: f64, tf: f64) -> Self {
        Self {
            initial_time: Bounds::fixed(t0),
            final_time: Bounds::fixed(tf),
            ..Default::default()
        }
    }

    /// Adds a state with path bounds; its end bounds start free.
    pub fn state(mut self, name: &str, bounds: Bounds) -> Self {
        self.states.push(StateSpec {
            name: name.to_string(),
            bounds,
            initial: Bounds::free(),
            r#final: Bounds::free(),
        });
        self
    }

    /// Sets the initial bounds of the most recently added state.
    pub fn initial(mut self, bounds: Bounds) -> Self {
        if let Some(s) = self.states.last_mut() {
            s.initial = bounds;
        }
        self
    }

    /// Sets the final bounds of the most recently added state.
    pub fn r#final(mut self, bounds: Bounds) -> Self {
        if let Some(s) = self.states.last_mut() {
            s.r#final = bounds;
        }
        self
    }

    /// Adds a control with path bounds.
    pub fn control(mut self, name: &str, bounds: Bounds) -> Self {
        self.controls.push(ControlSpec {
            name: name.to_string(),
            bounds,
            initial: Bounds::free(),
            r#final: Bounds::free(),
            midpoint: MidpointRule::AsTranscription,
        });
        self
    }

    /// Adds a control that is always free at Hermite-Simpson midpoints (a derivative variable).
    pub fn derivative_control(mut self, name: &str, bounds: Bounds) -> Self {
        self = self.control(name, bounds);
        if let Some(c) = self.controls.last_mut() {
            c.midpoint = MidpointRule::AlwaysFree;
        }
        self
    }

    /// Adds a static parameter.
    pub fn parameter(mut self, name: &str, bounds: Bounds) -> Self {
        self.parameters.push(ParameterSpec {
            name: name.to_string(),
            bounds,
        });
        self
    }

    /// Makes the final time free within `bounds`.
    pub fn free_final_time(mut self, bounds: Bounds) -> Self {
        self.final_time = bounds;
        self
    }

    /// Adds a path constraint.
    pub fn path_constraint(mut self, name: &str, bounds: Bounds) -> Self {
        self.path_constraints.push(ConstraintSpec {
            name: name.to_string(),
            bounds,
        });
        self
    }

    /// Adds an endpoint constraint.
    pub fn endpoint_constraint(mut self, name: &str, bounds: Bounds) -> Self {
        self.endpoint_constraints.push(ConstraintSpec {
            name: name.to_string(),
            bounds,
        });
        self
    }

    /// Adds an integral cost term.
    pub fn integral_cost(mut self, name: &str, weight: f64) -> Self {
        self.integral_costs.push(CostSpec {
            name: name.to_string(),
            weight,
        });
        self
    }

    /// Adds an endpoint cost term.
    pub fn endpoint_cost(mut self, name: &str, weight: f64) -> Self {
        self.endpoint_costs.push(CostSpec {
            name: name.to_string(),
            weight,
        });
        self
    }

    /// Number of states.
    pub fn num_states(&self) -> usize {
        self.states.len()
    }

    /// Number of controls.
    pub fn num_controls(&self) -> usize {
        self.controls.len()
    }

    /// Number of parameters.
    pub fn num_parameters(&self) -> usize {
        self.parameters.len()
    }

    /// True when the initial time is a decision variable.
    pub fn initial_time_free(&self) -> bool {
        !self.initial_time.is_fixed()
    }

    /// True when the final time is a decision variable.
    pub fn final_time_free(&self) -> bool {
        !self.final_time.is_fixed()
    }
}

//! Optimal control by direct collocation, with exact sparse derivatives, on a pure-Rust
//! interior-point solver. This crate knows nothing of bodies or muscles.
//!
//! A problem is a plain description ([`OcpSpec`]: states, controls, parameters, times,
//! constraints, named and weighted cost terms) bound to functions written once over the
//! scalar type ([`OcpFunctions`]). A [`Transcription`] lays it onto a grid with one of the
//! [`Scheme`]s, fixes the sparsity of the constraint Jacobian and of the Hessian of the
//! Lagrangian once, and evaluates both exactly, point by point (by default from one
//! recording of each point's functions on a tape, swept forwards and in reverse; or with
//! dual numbers, see [`Derivatives`]). A backend ([`Backend::Ripopt`] by default, IPOPT
//! behind the `ipopt` feature) solves the resulting NLP and a [`Solution`] reports status, objective breakdown, worst violations and timings.
//!
//! ```text
//! min  Σ_j w_j ∫ L_j(t, x, u, p) dt + Σ_m w_m M_m(ends)
//! s.t. x' = f(t, x, u, p);  c_l <= c(t, x, u, p) <= c_u;  e_l <= e(ends) <= e_u;  bounds
//! ```
#![warn(missing_docs)]

mod backend;
mod bounds;
mod error;
mod functions;
mod grid;
mod hessian_plan;
pub mod kkt;
mod local;
mod nlp;
mod nlp_impl;
mod ocp;
mod pieces;
mod problem;
pub mod problems;
mod settings;
mod solution;
mod solve;
mod sparsity;
mod status;
pub mod stop;
mod tape;
mod trajectory;
mod transcription;

pub use backend::{solve_nlp, Progress};
pub use bounds::Bounds;
pub use error::OcpError;
pub use functions::{Endpoints, OcpFunctions, Point};
pub use nlp::{BackendStop, Iteration, Multipliers, Nlp, NlpOutcome, NlpStart};
pub use ocp::Ocp;
pub use problem::{
    ConstraintSpec, ControlSpec, CostSpec, MidpointRule, OcpSpec, ParameterSpec, StateSpec,
};
pub use settings::{
    Backend, Derivatives, HessianMode, Mesh, MidpointControls, Parallelism, Scheme, SolverSettings,
    TranscriptionSettings, PARALLEL_CHUNK, PARALLEL_MIN_SECONDS,
};
pub use solution::{Solution, TermValue, Timings, Violation};
pub use status::SolveStatus;
pub use trajectory::Trajectory;
pub use transcription::Transcription;
pub use upright_scalar::Scalar;

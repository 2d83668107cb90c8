//! upright's simulation layer: forward dynamics of a model with locked and prescribed
//! coordinates, integrated by an L-stable Rosenbrock method with the exact Jacobian from
//! dual numbers; and the two ways of finding a static posture in contact — the seed's
//! free fall (lock the chosen joints, drop the model, wait for rest) and a direct Newton
//! solve of static equilibrium.
//!
//! - [`Setup`] says what is locked, prescribed, driven and in contact; [`System`] applies
//!   it to a model.
//! - [`simulate()`] integrates with events (rest, time limit, divergence, a sphere through
//!   the floor) and records a [`Trajectory`] written as OpenSim `.sto`.
//! - [`free_fall()`] and [`solve_static`] find static postures; [`equilibrium()`] runs
//!   either or both on a model file and reports ([`EquilibriumReport`], printed by
//!   [`EquilibriumReport::table`], written as `equilibrium.json` and `.sto`).
//!
//! Units are SI throughout; angles are radians.
//!
//! Must not know: optimisation, studies.
#![warn(missing_docs)]

pub mod equilibrium;
pub mod error;
pub mod free_fall;
pub mod jacobian;
pub mod lift;
pub mod linalg;
pub mod ode;
pub mod report;
pub mod rosenbrock;
pub mod setup;
pub mod simulate;
pub mod statics;
pub mod sto;
pub mod system;
mod table;
pub mod trajectory;
pub mod wrench;

pub use equilibrium::{equilibrium, equilibrium_model, EquilibriumOptions, Method};
pub use error::{Result, SimError};
pub use free_fall::{free_fall, FreeFall, FreeFallOptions};
pub use report::{EquilibriumReport, MethodDetails, MethodResult};
pub use setup::{ContactSelection, Control, Prescribed, Setup};
pub use simulate::{simulate, Outcome, Progress, RestCriterion, SimOptions, StopReason};
pub use statics::{solve_static, Stability, StaticOptions, StaticSolution};
pub use system::System;
pub use trajectory::Trajectory;
pub use wrench::{net_wrench, NetWrench};

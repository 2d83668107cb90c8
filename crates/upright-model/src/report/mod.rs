//! Plain, serialisable views of a model and of its dynamics by name, for command lines
//! and files (`upright model info`, `upright model inverse-dynamics`).

mod named;
mod summary;

pub use named::{inverse_dynamics_named, NamedInverseDynamics, NamedState};
pub use summary::{
    summary, ActuatorInfo, BodyInfo, ContactInfo, CoordinateInfo, ForceInfo, JointInfo, MarkerInfo,
    ModelSummary,
};

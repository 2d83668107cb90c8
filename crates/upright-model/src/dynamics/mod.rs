//! Dynamics of a model, generic over the scalar: kinematics, contact, inverse dynamics by
//! recursive Newton-Euler, the mass matrix and forward dynamics.
//!
//! Inputs are in generalised coordinates ([`Model::dofs`](crate::Model::dofs)): values
//! `q`, speeds `u = q'` and accelerations `udot`. Coordinates made dependent by a coupler
//! constraint are computed from their independent coordinate, and their generalised
//! forces are carried back to it.

mod applied;
mod com;
mod contact;
mod coupled;
mod forward;
mod inverse;
mod jacobian;
mod kinematics;
mod markers;
mod mass_matrix;
mod multipliers;

pub use applied::{coordinate_forces, ForceSet};
pub use com::{center_of_mass, CenterOfMass};
pub use contact::{contact_forces, contact_forces_into, ContactForces};
pub use coupled::{expand, expand_into, reduce, reduce_into, FullState};
pub use forward::{forward_dynamics, solve_linear};
pub use inverse::{
    inverse_dynamics, inverse_dynamics_full, inverse_dynamics_into, InverseDynamics,
};
pub use jacobian::{point_jacobian_full, reduce_vectors};
pub use kinematics::{kinematics, kinematics_full, kinematics_into, BodyKinematics, Kinematics};
pub use markers::{marker_jacobian, marker_positions};
pub use mass_matrix::{mass_matrix, mass_matrix_full};
pub use multipliers::coupler_multipliers;

//! Forces the model applies: actuators, passive coordinate forces (springs, limit forces,
//! formulas) and smooth contact.

mod actuator;
mod contact_geometry;
mod expression;
mod limit;
mod smooth_contact;
mod spring;

pub use actuator::CoordinateActuator;
pub use contact_geometry::{ContactHalfSpace, ContactSphere};
pub use expression::{ExpressionBasedCoordinateForce, COORDINATE_FORCE_VARIABLES};
pub use limit::CoordinateLimitForce;
pub use smooth_contact::{ContactLaw, FrictionModel, SmoothContact, SphereContactForce};
pub use spring::SpringGeneralizedForce;

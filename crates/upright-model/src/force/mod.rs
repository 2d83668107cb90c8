//! Forces the model applies: actuators, passive coordinate forces and smooth contact.

mod actuator;
mod contact_geometry;
mod limit;
mod smooth_contact;
mod spring;

pub use actuator::CoordinateActuator;
pub use contact_geometry::{ContactHalfSpace, ContactSphere};
pub use limit::CoordinateLimitForce;
pub use smooth_contact::{ContactLaw, FrictionModel, SmoothContact, SphereContactForce};
pub use spring::SpringGeneralizedForce;

//! upright's musculoskeletal model layer: the `.osim` reader, the multibody tree, joints,
//! forces and smooth contact, with every physics function written once over
//! [`upright_scalar::Scalar`] so it runs in `f64` and in dual numbers.
//!
//! - [`osim`] reads OpenSim models (4.x, and the 3.x layouts as OpenSim 4.6 upgrades them)
//!   into a [`Model`], with their markers ([`marker`]; their positions and Jacobian in
//!   [`dynamics`]).
//! - [`dynamics`] computes kinematics, inverse dynamics (recursive Newton-Euler), the
//!   mass matrix and forward dynamics, with actuator, passive and contact forces.
//! - [`muscle`] holds muscles as read and the De Groote-Fregly 2016 muscle model
//!   (activation dynamics; rigid, explicit and implicit tendons), with `Millard2012` and
//!   `Thelen2003` muscles converted as Moco's `replaceMuscles` does.
//! - [`path`] gives muscle-tendon path lengths, lengthening speeds and moment arms
//!   (`GeometryPath` with conditional and moving points and cylinder wrapping), exact in
//!   dual numbers.
//! - [`report`] gives serialisable views by name: a model summary, and inverse dynamics
//!   of states given by coordinate name.
//!
//! Units are SI throughout; angles are radians.
//!
//! ```
//! use upright_model::dynamics::{inverse_dynamics, ForceSet};
//! use upright_model::{parse_str, ReadOptions};
//!
//! // A 1 kg point-like pendulum, 0.5 m below a pin at the ground origin.
//! let osim = r#"<OpenSimDocument Version="40000"><Model name="pendulum">
//!   <Ground name="ground"/>
//!   <BodySet><objects><Body name="bob">
//!     <mass>1</mass><mass_center>0 -0.5 0</mass_center><inertia>0 0 0 0 0 0</inertia>
//!   </Body></objects></BodySet>
//!   <JointSet><objects><PinJoint name="pin">
//!     <socket_parent_frame>/ground</socket_parent_frame>
//!     <socket_child_frame>/bodyset/bob</socket_child_frame>
//!     <coordinates><Coordinate name="theta"/></coordinates>
//!   </PinJoint></objects></JointSet>
//! </Model></OpenSimDocument>"#;
//! let model = parse_str(osim, "pendulum.osim", ReadOptions::default())?;
//! // Holding it at 90 degrees takes m g l = 4.903 N·m.
//! let q = [std::f64::consts::FRAC_PI_2];
//! let id = inverse_dynamics(&model, &q, &[0.0], &[0.0], None, ForceSet::default());
//! assert!((id.generalized_forces[0] - 0.5 * 9.80665).abs() < 1e-12);
//! # Ok::<(), upright_model::ModelError>(())
//! ```
//!
//! Must not know: optimisation, studies.
#![warn(missing_docs)]

pub mod body;
pub mod coordinate;
pub mod coupler;
pub mod dynamics;
pub mod error;
pub mod expression;
pub mod force;
pub mod function;
pub mod joint;
pub mod marker;
pub mod math;
pub mod model;
pub mod muscle;
pub mod osim;
pub mod path;
pub mod report;

pub use error::{InvalidValue, Location, ModelError, Result};
pub use model::Model;
pub use osim::{parse_str, read_file, ReadOptions};
pub use upright_scalar::Scalar;

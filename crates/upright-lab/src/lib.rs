//! Lab data in: joint angles from marker trajectories (inverse kinematics, [`ik`]) and
//! joint moments from those angles and measured ground reaction forces (inverse dynamics,
//! [`id`]), each as OpenSim's tool of the same name poses it, reading OpenSim's set-up
//! files as they are.
//!
//! Must not know: predictions, studies, solvers of optimal control.

pub mod error;
pub mod id;
pub mod ik;
pub mod loads;
pub mod lsq;

pub use error::{IkError, Result};

//! Inverse kinematics from marker trajectories: OpenSim's InverseKinematicsTool problem.
//!
//! At each frame, minimise the weighted sum of squared distances between the model's
//! markers and the measured ones plus the weighted squared coordinate-task errors, over
//! the coordinates that are not locked, clamped coordinates within their ranges. Each
//! frame is solved to its optimum by bound-constrained Levenberg-Marquardt
//! ([`crate::lsq`]) with the exact marker Jacobian, starting from the previous frame.
//!
//! - [`setup`] reads OpenSim's set-up and task-set XML files as they are.
//! - [`problem`] binds the tasks to a model and a marker file (`.trc`, read by
//!   `upright_analysis::process::trc`).
//! - [`solve`] runs a trial; [`output`] writes `ik.mot` and `marker_errors.sto`.

pub mod files;
pub mod output;
pub mod problem;
pub mod setup;
pub mod solve;

pub use files::IkFiles;
pub use problem::IkProblem;
pub use setup::{read_setup, read_tasks, IkSetup, TaskSet};
pub use solve::{frames_in, solve_trial, IkFrame, IkResult};

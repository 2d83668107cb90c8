//! Where the model meets the optimiser: tasks and goals on a musculoskeletal model become
//! optimal control problems (in progress: the torque-driven implicit formulation).
#![warn(missing_docs)]

pub mod analysis;
pub mod dynamics_taylor;
pub mod guess;
pub mod ioc_squat;
pub mod muscle_driven;
pub mod muscle_goals;
pub mod muscle_predict;
pub mod muscle_results;
pub mod output;
pub mod path_taylor;
pub mod point_cache;
pub mod predict;
mod prepare_common;
pub mod process;
pub mod report;
pub mod results;
pub mod static_posture;
pub mod static_results;
pub mod study;
pub mod sweep_run;
pub mod sweep_table;
pub mod torque_driven;

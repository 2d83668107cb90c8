//! Where the model meets the optimiser: tasks and goals on a musculoskeletal model become
//! optimal control problems (in progress: the torque-driven implicit formulation).
#![warn(missing_docs)]

pub mod analysis;
pub mod ioc_squat;
pub mod muscle_predict;
pub mod muscle_results;
pub mod output;
pub mod predict;
mod prepare_common;
pub mod process;
pub mod report;
pub mod results;
pub mod static_results;
pub mod study;
pub mod sweep_run;
pub mod sweep_table;

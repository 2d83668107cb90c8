//! Analysis of a prediction against what was measured: the motion's window in time
//! ([`window`]), experimental mean and SD over normalised time ([`experiment`]), the
//! agreement figures ([`metrics`]) and the validation tables ([`validation`]); published
//! sit-to-stand reference values ([`normative`]) and plausibility bands ([`bands`]);
//! the processing of measured joint angles ([`process`]: the `.sto`/`.mot`/CSV table
//! reader, filter, splines, onset and end, normalisation, mean ± SD); the layout of
//! OpenSim's table files, read and written in one place ([`sto`]).
//!
//! Must not know: how a prediction is made (studies, formulations, solvers); it reads
//! tables and values.
#![warn(missing_docs)]

pub mod bands;
pub mod experiment;
pub mod metrics;
pub mod normative;
pub mod process;
pub mod sto;
pub mod validation;
pub mod window;

pub use experiment::{Experiment, ExperimentVariable};
pub use validation::{validate, Validation, VariableAgreement};
pub use window::{MotionWindow, ONSET_SPEED_DEG_PER_S};

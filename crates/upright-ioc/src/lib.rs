//! Inverse optimal control: find the objective weights that explain a given motion.
//!
//! The upper level searches the weight simplex (`w ≥ 0`, `Σ w = 1`) through the cube
//! parameterisation of [`simplex`]; a Gaussian-process Bayesian optimiser ([`BayesOpt`])
//! proposes weights, the lower level (an optimal control solve, supplied by the caller)
//! predicts the motion, and the loss measures its distance to the given trajectories.
#![warn(missing_docs)]

pub mod acquisition;
mod bayes;
pub mod bilevel;
pub mod design;
pub mod general;
pub mod gp;
mod linalg;
pub mod nelder_mead;
pub mod rng;
pub mod simplex;

pub use acquisition::Acquisition;
pub use bayes::{BayesOpt, BayesSettings};

//! Inverse optimal control: find the objective weights that explain a given motion.
//!
//! The upper level searches the weight simplex (`w ≥ 0`, `Σ w = 1`) through the cube
//! parameterisation of [`simplex`]; a Gaussian-process Bayesian optimiser ([`BayesOpt`])
//! proposes weights, the lower level (an optimal control solve, supplied by the caller)
//! predicts the motion, and the loss measures its distance to the given trajectories.
//!
//! - [`BayesOpt`]: ARD Matérn-5/2 GP ([`gp`]), EI / EI-plus / LCB ([`acquisition`]),
//!   Latin-hypercube start ([`design`]), kriging-believer batches, and a local
//!   trust-region phase around the incumbent ([`trust_region`]).
//! - Baselines on the same cube: particle swarm ([`pso`]) and a genetic algorithm ([`ga`]),
//!   behind the same ask/tell interface ([`optimizer`]).
//! - [`bilevel`]: the loop with parallel batches, warm starts, a CSV history and restart.
//! - [`identifiability`]: how much a prediction sees each direction of weight space.
//! - [`general`]: the seed's general case (eq. 5.4); [`study`]: its study file.
//!
//! Every run is reproducible for a seed: all random choices come from [`rng`].
//!
//! Must not know: biomechanics (the lower-level problem is a closure the caller supplies).
#![warn(missing_docs)]

pub mod acquisition;
pub mod ask_tell;
pub mod batch;
mod bayes;
pub mod bilevel;
pub mod design;
pub mod ga;
pub mod general;
pub mod gp;
pub mod identifiability;
mod linalg;
pub mod lower;
pub mod nelder_mead;
pub mod optimizer;
pub mod parallel;
pub mod pso;
pub mod rng;
pub mod simplex;
pub mod study;
pub mod trust_region;

pub use acquisition::Acquisition;
pub use bayes::{BayesOpt, BayesSettings};
pub use ga::GaSettings;
pub use optimizer::{AskTell, OptimizerKind, OptimizerSettings};
pub use pso::PsoSettings;
pub use trust_region::TrustRegionSettings;

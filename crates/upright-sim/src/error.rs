//! Errors of the simulation layer.

use thiserror::Error;

/// Everything that can go wrong while setting up or running a simulation or an
/// equilibrium search. Messages name the model file, the element and the value.
#[derive(Debug, Error)]
pub enum SimError {
    /// The model could not be read.
    #[error(transparent)]
    Model(#[from] upright_model::ModelError),
    /// A name given by the caller (coordinate, actuator, contact) matches nothing usable.
    #[error("{file}: unknown {what} '{name}': {hint}")]
    UnknownName {
        /// Model file.
        file: String,
        /// What kind of name.
        what: &'static str,
        /// The name.
        name: String,
        /// Why, or what to give instead.
        hint: String,
    },
    /// A value given by the caller cannot be used.
    #[error("{file}: {what} '{name}' = {value}: {reason}")]
    InvalidValue {
        /// Model file.
        file: String,
        /// What kind of value.
        what: &'static str,
        /// Element it belongs to.
        name: String,
        /// The value.
        value: f64,
        /// Why it is rejected.
        reason: String,
    },
    /// The state became NaN or infinite.
    #[error("{file}: simulation diverged at t = {time:.6} s: {what} is not finite")]
    Diverged {
        /// Model file.
        file: String,
        /// Simulated time (s).
        time: f64,
        /// What became non-finite (a coordinate name, or "the mass matrix").
        what: String,
    },
    /// A sphere went deeper into its half-space than its own radius.
    #[error(
        "{file}: fell through the floor at t = {time:.6} s: sphere '{sphere}' is {depth:.4} m \
         into '{half_space}', deeper than its radius {radius} m"
    )]
    FellThrough {
        /// Model file.
        file: String,
        /// Simulated time (s).
        time: f64,
        /// Sphere name.
        sphere: String,
        /// Half-space name.
        half_space: String,
        /// Indentation (m).
        depth: f64,
        /// Sphere radius (m).
        radius: f64,
    },
    /// The integrator's step size fell below its minimum.
    #[error("{file}: step size {step:.3e} s at t = {time:.6} s is below the minimum {min:.3e} s")]
    StepTooSmall {
        /// Model file.
        file: String,
        /// Simulated time (s).
        time: f64,
        /// Step size (s).
        step: f64,
        /// Minimum step size (s).
        min: f64,
    },
    /// An equilibrium method stopped without an equilibrium.
    #[error("{file}: no equilibrium reached by {method}: {reason}")]
    NoEquilibrium {
        /// Model file.
        file: String,
        /// `free-fall` or `static`.
        method: &'static str,
        /// What happened.
        reason: String,
    },
    /// Writing an output file failed.
    #[error("cannot write {path}: {source}")]
    Io {
        /// The path.
        path: String,
        /// The cause.
        source: std::io::Error,
    },
}

/// Shorthand.
pub type Result<T> = std::result::Result<T, SimError>;

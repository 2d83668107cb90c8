//! Errors of problem definition, transcription and solving.

use thiserror::Error;

/// Everything that can go wrong before or while solving, each naming what is wrong.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum OcpError {
    /// A variable, constraint or time has unusable bounds.
    #[error("{what} `{name}` has bounds {lower} .. {upper}: the lower end must not exceed the upper end and neither may be NaN")]
    InvalidBounds {
        /// Kind of item ("state", "control", "path constraint", ...).
        what: &'static str,
        /// Its name.
        name: String,
        /// Lower end given.
        lower: f64,
        /// Upper end given.
        upper: f64,
    },
    /// Two items of one kind share a name.
    #[error("{what} name `{name}` is used twice; names must be unique")]
    DuplicateName {
        /// Kind of item.
        what: &'static str,
        /// The repeated name.
        name: String,
    },
    /// A weight is not a finite number.
    #[error("cost term `{name}` has weight {weight}; a weight must be finite")]
    InvalidWeight {
        /// Term name.
        name: String,
        /// The weight given.
        weight: f64,
    },
    /// The problem has no states.
    #[error("the problem has no states; at least one state is needed")]
    NoStates,
    /// The mesh is unusable.
    #[error("invalid mesh: {0}")]
    InvalidMesh(String),
    /// A setting is out of range.
    #[error("setting `{name}` = {value} is invalid: {accepted}")]
    InvalidSetting {
        /// Setting name.
        name: &'static str,
        /// The value given, as text.
        value: String,
        /// What would be accepted.
        accepted: &'static str,
    },
    /// A vector has the wrong length.
    #[error("{what} has length {got}, expected {expected}")]
    SizeMismatch {
        /// What vector.
        what: String,
        /// Length given.
        got: usize,
        /// Length expected.
        expected: usize,
    },
    /// A problem function produced NaN or infinity at the initial guess.
    #[error("{function} output `{name}` is {value} at t = {time} s of the initial guess; the functions must be finite there")]
    NonFiniteAtGuess {
        /// Which function (dynamics, path constraint, integrand, ...).
        function: &'static str,
        /// Output name.
        name: String,
        /// Time of the point.
        time: f64,
        /// The value produced.
        value: f64,
    },
    /// The requested backend is not compiled in.
    #[error("solver backend `{0}` is not available in this build (rebuild with `--features {0}`)")]
    BackendUnavailable(&'static str),
    /// An initial guess does not fit the problem.
    #[error("invalid initial guess: {0}")]
    InvalidGuess(String),
}

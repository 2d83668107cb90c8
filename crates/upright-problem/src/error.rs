//! Errors binding a model, its goals and constraints into a formulation.

/// What cannot be built; messages name the model, element and value, and what is
/// accepted.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum ProblemError {
    /// A named contact sphere does not exist.
    #[error("model `{model}` has no contact sphere named `{name}`; it has: {known}")]
    UnknownSphere {
        /// Model name.
        model: String,
        /// The name asked for.
        name: String,
        /// The spheres it has.
        known: String,
    },
    /// A goal cannot be bound to the formulation.
    #[error("goals[{index}]: {message}")]
    Goal {
        /// Index of the goal in the study.
        index: usize,
        /// What is wrong.
        message: String,
    },
    /// The number of muscle property sets differs from the model's muscles.
    #[error("model `{model}` has {expected} muscles but {found} muscle property sets were given")]
    MuscleCount {
        /// Model name.
        model: String,
        /// Muscles in the model.
        expected: usize,
        /// Property sets given.
        found: usize,
    },
    /// A muscle's tendon model is not supported here.
    #[error("muscle `{muscle}`: {what} is not supported by the muscle-driven problem; accepted: a rigid tendon (ignore_tendon_compliance) or an implicit compliant tendon, with activation dynamics")]
    Unsupported {
        /// Muscle name.
        muscle: String,
        /// What is not supported.
        what: &'static str,
    },
    /// The model has no muscles.
    #[error("model `{0}` has no muscles")]
    NoMuscles(String),
}

//! Errors of the model layer.

use std::sync::Arc;
use thiserror::Error;

/// Where in a source file something was found.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Location {
    /// The file (or the name the caller gave to the text).
    pub file: Arc<str>,
    /// 1-based line.
    pub line: u32,
}

impl std::fmt::Display for Location {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}:{}", self.file, self.line)
    }
}

/// Everything that can go wrong when reading or building a model.
#[derive(Debug, Error)]
pub enum ModelError {
    /// The file could not be read.
    #[error("cannot read {path}: {source}")]
    Io {
        /// The path.
        path: String,
        /// The cause.
        source: std::io::Error,
    },
    /// The text is not well-formed XML.
    #[error("{file}:{line}:{column}: malformed XML: {message}")]
    Xml {
        /// The file.
        file: String,
        /// 1-based line.
        line: u32,
        /// 1-based column.
        column: u32,
        /// What the XML parser said.
        message: String,
    },
    /// The document is XML but not an OpenSim model.
    #[error("{at}: not an OpenSim model: {message}")]
    NotAModel {
        /// Where.
        at: Location,
        /// What is wrong.
        message: String,
    },
    /// An element upright does not support (and skipping was not asked for).
    #[error(
        "{at}: unsupported element <{element}> named '{name}' (set skip_unsupported to skip it)"
    )]
    Unsupported {
        /// Where.
        at: Location,
        /// The element (OpenSim class) name.
        element: String,
        /// Its `name` attribute.
        name: String,
    },
    /// A required property is missing.
    #[error("{at}: <{element}> '{name}' lacks the property <{property}>")]
    Missing {
        /// Where.
        at: Location,
        /// The element.
        element: String,
        /// Its name.
        name: String,
        /// The missing property.
        property: String,
    },
    /// A property has a value that cannot be used.
    #[error("{0}")]
    Invalid(Box<InvalidValue>),
    /// A socket or reference names something that does not exist.
    #[error("{at}: <{element}> '{name}': {what} '{target}' not found")]
    NotFound {
        /// Where.
        at: Location,
        /// The element holding the reference.
        element: String,
        /// Its name.
        name: String,
        /// What kind of thing was looked for (frame, coordinate, sphere...).
        what: &'static str,
        /// The reference as written.
        target: String,
    },
    /// A name given by the caller (not the file) matches nothing usable.
    #[error("unknown {what} '{name}': {hint}")]
    UnknownName {
        /// What kind of name.
        what: &'static str,
        /// The name.
        name: String,
        /// Why, or what to give instead.
        hint: String,
    },
    /// A muscle of another model was used as a De Groote-Fregly muscle without asking
    /// for conversion.
    #[error(
        "muscle '{name}' is a {class}: ask for its conversion to DeGrooteFregly2016Muscle \
         (as Moco's replaceMuscles does)"
    )]
    NotConverted {
        /// The muscle.
        name: String,
        /// Its OpenSim class.
        class: &'static str,
    },
    /// The joints do not make a tree rooted at ground.
    #[error("{file}: bad topology: {message}")]
    Topology {
        /// The file.
        file: String,
        /// What is wrong.
        message: String,
    },
}

/// Details of [`ModelError::Invalid`].
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[error("{at}: <{element}> '{name}': <{property}> = '{value}': {reason}")]
pub struct InvalidValue {
    /// Where (the property's own line when it is present).
    pub at: Location,
    /// The element.
    pub element: String,
    /// Its name.
    pub name: String,
    /// The property.
    pub property: String,
    /// The offending text.
    pub value: String,
    /// Why it is rejected.
    pub reason: String,
}

/// Shorthand.
pub type Result<T> = std::result::Result<T, ModelError>;

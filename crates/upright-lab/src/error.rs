//! What can go wrong, each naming the file and where in it.

use upright_analysis::process::TableError;
use upright_model::ModelError;

/// An inverse-kinematics error.
#[derive(Debug, thiserror::Error)]
pub enum IkError {
    /// A file cannot be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// What the system said.
        source: std::io::Error,
    },
    /// A set-up or task-set file is malformed or names something that is not there.
    #[error("{file}:{line}: {message}")]
    Setup {
        /// The file.
        file: String,
        /// Line (1-based).
        line: u32,
        /// What is wrong and what would be accepted.
        message: String,
    },
    /// The tasks do not fit the model or the marker file.
    #[error("{0}")]
    Tasks(String),
    /// The model file.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// A marker or coordinate table.
    #[error(transparent)]
    Table(#[from] TableError),
    /// An output could not be written.
    #[error("{0}")]
    Output(String),
}

/// Result with [`IkError`].
pub type Result<T> = std::result::Result<T, IkError>;

//! What is wrong with an expression, and where.

use thiserror::Error;

/// An expression that cannot be read: where (a 1-based character position in the text as
/// written, whitespace included) and why, with what would have been accepted.
#[derive(Clone, Debug, PartialEq, Eq, Error)]
#[error("at character {position}: {message}")]
pub struct ExpressionError {
    /// 1-based position of the offending character in the expression as written (one past
    /// the end for an expression that stops too early).
    pub position: usize,
    /// What is wrong and what is accepted there.
    pub message: String,
}

impl ExpressionError {
    /// An error at `position` (1-based).
    pub(crate) fn at(position: usize, message: impl Into<String>) -> Self {
        Self {
            position,
            message: message.into(),
        }
    }
}

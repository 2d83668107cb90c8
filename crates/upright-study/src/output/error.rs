//! Errors of the output writers and readers.

/// What can go wrong writing or reading the files of a prediction.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// A file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The underlying error.
        source: std::io::Error,
    },
    /// A `.sto` file has no `endheader` line.
    #[error("{file}: no `endheader` line (is this an OpenSim .sto file?)")]
    NoEndHeader {
        /// The file.
        file: String,
    },
    /// A header key Moco needs is missing.
    #[error("{file}: header has no `{key}=` line (MocoTrajectory needs it)")]
    MissingHeaderKey {
        /// The file.
        file: String,
        /// The key.
        key: String,
    },
    /// A header value is not what it should be.
    #[error("{file}, line {line}: header `{key}={value}`: {expected}")]
    BadHeaderValue {
        /// The file.
        file: String,
        /// Line (1-based).
        line: usize,
        /// The key.
        key: String,
        /// The value found.
        value: String,
        /// What was expected.
        expected: String,
    },
    /// The column labels do not start with `time` or are missing.
    #[error(
        "{file}, line {line}: expected the column labels starting with `time`, found `{found}`"
    )]
    BadLabels {
        /// The file.
        file: String,
        /// Line (1-based).
        line: usize,
        /// What was found (shortened).
        found: String,
    },
    /// The header's counts do not add up to the number of columns.
    #[error(
        "{file}, line {line}: the header announces {expected} columns after `time` \
         (num_states + num_controls + ...), the labels have {found}"
    )]
    ColumnCount {
        /// The file.
        file: String,
        /// Line of the labels (1-based).
        line: usize,
        /// Columns the header announces.
        expected: usize,
        /// Columns found.
        found: usize,
    },
    /// A data row has the wrong number of fields.
    #[error("{file}, line {line}: {found} fields, expected {expected} (time and one per label)")]
    RowLength {
        /// The file.
        file: String,
        /// Line (1-based).
        line: usize,
        /// Fields expected.
        expected: usize,
        /// Fields found.
        found: usize,
    },
    /// A field is not a number.
    #[error("{file}, line {line}, column {column} (`{label}`): `{text}` is not a number")]
    BadNumber {
        /// The file.
        file: String,
        /// Line (1-based).
        line: usize,
        /// Column (1-based; 1 is `time`).
        column: usize,
        /// Its label.
        label: String,
        /// The text found.
        text: String,
    },
    /// A value that must be finite is not.
    #[error("{file}, line {line}, column `{label}`: value {value} is not finite")]
    NotFinite {
        /// The file (or what was being written).
        file: String,
        /// Line (1-based; 0 when not from a file).
        line: usize,
        /// Column label.
        label: String,
        /// The value.
        value: f64,
    },
    /// Times go backwards.
    #[error("{file}, line {line}: time {time} is before the previous time {previous}")]
    TimeDecreases {
        /// The file.
        file: String,
        /// Line (1-based; 0 when not from a file).
        line: usize,
        /// The time.
        time: f64,
        /// The time before it.
        previous: f64,
    },
    /// A column the model's trajectory needs is not in the file.
    #[error("{file}: no {block} column `{name}` (the model `{model}` needs it)")]
    MissingColumn {
        /// The file.
        file: String,
        /// Block it belongs in (states, controls, derivatives, parameters).
        block: String,
        /// The column label.
        name: String,
        /// Model name.
        model: String,
    },
    /// A header entry to write is malformed.
    #[error("header entry `{key}`: {reason}")]
    BadMetadata {
        /// The key.
        key: String,
        /// What is wrong.
        reason: String,
    },
    /// A trajectory does not have the shape the model implies.
    #[error("{what} {row} has {found} values, the model `{model}` needs {expected}")]
    Shape {
        /// Model name.
        model: String,
        /// Which part (e.g. "state row").
        what: String,
        /// Row index (0-based).
        row: usize,
        /// Values expected.
        expected: usize,
        /// Values found.
        found: usize,
    },
    /// A table's rows do not match its labels.
    #[error("table row {row} has {found} values, its labels {expected}")]
    RaggedTable {
        /// Row index (0-based; the times count as row 0 when their number is wrong).
        row: usize,
        /// Values expected.
        expected: usize,
        /// Values found.
        found: usize,
    },
    /// A trajectory has no rows.
    #[error("the trajectory has no time rows")]
    EmptyTrajectory,
    /// A coordinate a side needs does not exist.
    #[error(
        "model `{model}` has no generalised coordinate `{name}` (side `{side}`); it has: {known}"
    )]
    UnknownCoordinate {
        /// Model name.
        model: String,
        /// Side label.
        side: String,
        /// The coordinate asked for.
        name: String,
        /// The generalised coordinates it has.
        known: String,
    },
    /// Two sides share a label, or one is called `other`.
    #[error("side label `{label}` is given twice or is the reserved `other`")]
    DuplicateSide {
        /// The label.
        label: String,
    },
    /// The model weighs nothing, so forces cannot be given in body weights.
    #[error(
        "model `{model}` has body weight {weight} N (mass × |g|); forces cannot be normalised"
    )]
    NoBodyWeight {
        /// Model name.
        model: String,
        /// Its weight (N).
        weight: f64,
    },
    /// A summary could not be written or read as JSON.
    #[error("{path}: {source}")]
    Json {
        /// The file.
        path: String,
        /// The underlying error.
        source: serde_json::Error,
    },
}

/// Result of the output functions.
pub type Result<T> = std::result::Result<T, OutputError>;

/// An [`OutputError::Io`] for `path`.
pub(crate) fn io(path: &std::path::Path) -> impl FnOnce(std::io::Error) -> OutputError + '_ {
    move |source| OutputError::Io {
        path: path.display().to_string(),
        source,
    }
}

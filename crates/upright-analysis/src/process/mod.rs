//! The seed's processing of measured joint angles into a ground truth: zero-lag low-pass
//! filtering, cubic-spline resampling, differentiation, motion onset and end, time
//! normalisation to 0-100 %, and averaging over trials.

pub mod butterworth;
pub mod onset;
pub mod pipeline;
pub mod spline;
pub mod table;
pub mod trc;

pub use pipeline::{process_trials, ProcessSettings, ProcessedTrial, Summary};
pub use table::{read_table, Table, TableError};
pub use trc::{parse_trc, read_trc, MarkerTable};

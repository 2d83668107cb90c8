//! The mesh: number of intervals and transcription scheme.

use serde::Deserialize;
use upright_ocp::Scheme;

/// The mesh section.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MeshSpec {
    /// Number of mesh intervals.
    pub intervals: usize,
    /// Transcription scheme, written `transcription = "hermite-simpson"` (the default),
    /// `"trapezoidal"` or `"euler"` (explicit Euler).
    #[serde(default, rename = "transcription")]
    pub scheme: Scheme,
}

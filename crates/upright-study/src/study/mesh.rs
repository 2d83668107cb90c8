//! The mesh: number of intervals and transcription scheme.

use serde::Deserialize;

/// Transcription scheme as written in a study.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Transcription {
    /// Hermite-Simpson (separated, Moco's default).
    HermiteSimpson,
    /// Trapezoidal.
    Trapezoidal,
    /// Backward Euler.
    Euler,
}

/// The mesh section.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MeshSpec {
    /// Number of mesh intervals.
    pub intervals: usize,
    /// Transcription scheme (default Hermite-Simpson).
    #[serde(default = "default_transcription")]
    pub transcription: Transcription,
}

fn default_transcription() -> Transcription {
    Transcription::HermiteSimpson
}

impl MeshSpec {
    /// The scheme of the optimal-control layer.
    pub fn scheme(&self) -> upright_ocp::Scheme {
        match self.transcription {
            Transcription::HermiteSimpson => upright_ocp::Scheme::HermiteSimpson,
            Transcription::Trapezoidal => upright_ocp::Scheme::Trapezoidal,
            Transcription::Euler => upright_ocp::Scheme::Euler,
        }
    }
}

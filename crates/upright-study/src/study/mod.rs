//! Study files (TOML): what a person writes to describe a study.
//!
//! So far a study names its model and its two end postures, each found by the equilibrium
//! method with the locked angles listed (issue 4); the optimal-control parts (duration,
//! mesh, goals, constraints, solver, outputs) come with the sit-to-stand study (issue 5).
//! Unknown keys are errors naming the key and its line.

mod posture;
mod value;

pub use posture::{Phase, PostureSpec, Postures};
pub use value::Quantity;

use serde::Deserialize;
use std::path::{Path, PathBuf};

/// Errors reading a study file.
#[derive(Debug, thiserror::Error)]
pub enum StudyError {
    /// The file cannot be read.
    #[error("{file}: cannot read: {message}")]
    Io {
        /// File.
        file: String,
        /// The system's message.
        message: String,
    },
    /// The TOML is malformed or has unknown keys or bad values (the message has the line).
    #[error("{file}: {message}")]
    Parse {
        /// File.
        file: String,
        /// What the parser said, with line and column.
        message: String,
    },
}

/// A study file.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Study {
    /// Model file, relative to the study file.
    pub model: PathBuf,
    /// End postures.
    pub postures: Postures,
    /// Where the file was read from (set by [`Study::read`]).
    #[serde(skip)]
    pub source: PathBuf,
}

impl Study {
    /// Reads and checks a study file.
    pub fn read(path: &Path) -> Result<Self, StudyError> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| StudyError::Io {
            file: file.clone(),
            message: e.to_string(),
        })?;
        let mut s = Self::parse(&text, &file)?;
        s.source = path.to_path_buf();
        Ok(s)
    }

    /// Parses study text; `file` names it in errors.
    pub fn parse(text: &str, file: &str) -> Result<Self, StudyError> {
        toml::from_str(text).map_err(|e| StudyError::Parse {
            file: file.to_string(),
            message: e.to_string(),
        })
    }

    /// The model file, resolved against the study file's folder.
    pub fn model_path(&self) -> PathBuf {
        match self.source.parent() {
            Some(dir) if self.model.is_relative() => dir.join(&self.model),
            _ => self.model.clone(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const GOOD: &str = r#"
model = "../models/sts_amputee_left.osim"

[postures.initial]
contacts = ["seat", "ground"]
lock = { lumbar = "-35deg", hip_flexion_l = "60deg", knee_angle_l = -1.4835 }

[postures.final]
contacts = ["ground"]
lock = { lumbar = "-10deg" }
guess = { pelvis_tilt = "-3.76deg" }
method = "static"
"#;

    #[test]
    fn reads_postures_in_degrees_and_si() {
        let s = Study::parse(GOOD, "s.toml").unwrap();
        let init = s.postures.get(Phase::Initial);
        let locks = init.locks().unwrap();
        assert!(locks
            .iter()
            .any(|(k, v)| k == "lumbar" && (v + 35f64.to_radians()).abs() < 1e-15));
        assert!(locks
            .iter()
            .any(|(k, v)| k == "knee_angle_l" && *v == -1.4835));
        assert_eq!(
            s.postures.get(Phase::Final).method,
            Some(upright_sim::Method::Static)
        );
    }

    #[test]
    fn unknown_keys_and_bad_values_name_the_key_and_line() {
        let bad = GOOD.replace("contacts = [\"ground\"]", "contact = [\"ground\"]");
        let e = Study::parse(&bad, "s.toml").unwrap_err().to_string();
        assert!(e.contains("contact") && e.contains("line"), "{e}");
        let bad = GOOD.replace("\"-10deg\"", "\"-10 furlongs\"");
        let s = Study::parse(&bad, "s.toml").unwrap();
        let e = s.postures.get(Phase::Final).locks().unwrap_err();
        assert!(e.contains("lumbar") && e.contains("furlongs"), "{e}");
    }
}

//! Shared helpers of the integration tests.
#![allow(dead_code)]

use std::path::PathBuf;

/// The shared models folder (`../shared/models` beside the repository), if present.
/// With `UPRIGHT_REQUIRE_SHARED` set (as `.ci/run` does when the folder is there) a
/// missing folder fails the test instead of skipping it.
pub fn shared_models() -> Option<PathBuf> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/models");
    if dir.is_dir() {
        Some(dir)
    } else {
        assert!(
            std::env::var_os("UPRIGHT_REQUIRE_SHARED").is_none(),
            "{} not found, and UPRIGHT_REQUIRE_SHARED is set",
            dir.display()
        );
        eprintln!(
            "\n*** SKIPPED: shared models not found at {} ***\n",
            dir.display()
        );
        None
    }
}

/// The repository's own models folder.
pub fn own_models() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../models")
}

/// The fixtures folder.
pub fn fixtures() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures")
}

/// The opensim-core data folder (`../shared/data/opensim-core` beside the repository:
/// OpenSim's tutorial and test models and recordings), if present; with
/// `UPRIGHT_REQUIRE_SHARED` set a missing folder fails the test.
pub fn shared_data() -> Option<PathBuf> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data/opensim-core");
    if dir.is_dir() {
        Some(dir)
    } else {
        assert!(
            std::env::var_os("UPRIGHT_REQUIRE_SHARED").is_none(),
            "{} not found, and UPRIGHT_REQUIRE_SHARED is set",
            dir.display()
        );
        eprintln!(
            "\n*** SKIPPED: shared data not found at {} ***\n",
            dir.display()
        );
        None
    }
}

//! Helpers shared by the integration tests.
#![allow(dead_code)]

use std::path::PathBuf;

/// A path of the repository.
pub fn repo(p: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(p)
}

/// Whether the shared squat model is beside the checkout. When it is not, the test says
/// it skipped; with `UPRIGHT_REQUIRE_SHARED` set (as `.ci/run` does when the shared models
/// are there) a missing model fails the test instead, so that a wrong path cannot
/// silently skip it.
pub fn shared_squat_model() -> bool {
    let path = repo("../shared/models/squatToStand_3dof9musc.osim");
    if path.exists() {
        return true;
    }
    assert!(
        std::env::var_os("UPRIGHT_REQUIRE_SHARED").is_none(),
        "{} not found, and UPRIGHT_REQUIRE_SHARED is set",
        path.display()
    );
    eprintln!("SKIPPED: shared squat model {} not found", path.display());
    false
}

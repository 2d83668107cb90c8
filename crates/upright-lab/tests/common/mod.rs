//! Shared helpers of the lab-data tests.
#![allow(dead_code)]

use std::path::PathBuf;
use upright_analysis::process::table::parse_table;
use upright_analysis::process::Table;

/// The Gait2354 data folder beside the repository, if present; with
/// `UPRIGHT_REQUIRE_SHARED` set a missing folder fails the test.
pub fn data() -> Option<PathBuf> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/data/opensim-core/gait2354");
    if dir.is_dir() {
        return Some(dir);
    }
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

/// A committed fixture table (`tests/fixtures/<name>`).
pub fn fixture(name: &str) -> Table {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures")
        .join(name);
    parse_table(&std::fs::read_to_string(&p).unwrap(), name).unwrap()
}

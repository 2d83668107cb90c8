//! Helpers shared by the command-line tests.
#![allow(dead_code)]

use std::path::PathBuf;
use std::process::Command;

/// Runs the `upright` binary with `args`.
pub fn upright(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_upright"))
        .args(args)
        .output()
        .expect("the binary runs")
}

/// A path of the repository, as a string.
pub fn repo(path: &str) -> String {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(path)
        .to_string_lossy()
        .into_owned()
}

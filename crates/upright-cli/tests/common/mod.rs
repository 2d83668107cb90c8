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

/// Runs the `upright` binary with `args`, asserts that it succeeded (showing its stdout
/// and stderr otherwise) and returns the output with its stdout as text.
pub fn upright_ok(args: &[&str]) -> (std::process::Output, String) {
    let o = upright(args);
    let stdout = ok(&o);
    (o, stdout)
}

/// Asserts that a run succeeded (showing its stdout and stderr otherwise) and returns
/// its stdout as text.
pub fn ok(o: &std::process::Output) -> String {
    let stdout = String::from_utf8_lossy(&o.stdout).into_owned();
    assert!(
        o.status.success(),
        "{stdout}\n{}",
        String::from_utf8_lossy(&o.stderr)
    );
    stdout
}

/// The shared model `file` (`../shared/models/file` beside the checkout), if present.
/// When it is not, the test says it skipped; with `UPRIGHT_REQUIRE_SHARED` set (as
/// `.ci/run` does when the shared models are there) a missing model fails the test
/// instead, so that a wrong path cannot silently skip it.
pub fn shared_model(file: &str) -> Option<PathBuf> {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/models")
        .join(file);
    if path.exists() {
        return Some(path);
    }
    assert!(
        std::env::var_os("UPRIGHT_REQUIRE_SHARED").is_none(),
        "{} not found, and UPRIGHT_REQUIRE_SHARED is set",
        path.display()
    );
    eprintln!("SKIPPED: shared model {} not found", path.display());
    None
}

/// A path of the repository, as a string.
pub fn repo(path: &str) -> String {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(path)
        .to_string_lossy()
        .into_owned()
}

pub mod cdp;

/// A fresh temporary folder for test `name` (removed first if it exists).
pub fn temp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("upright-cli-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

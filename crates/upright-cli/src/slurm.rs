//! What the SLURM paths of `sweep` and `ioc` share: shell quoting for job scripts, the
//! check that SLURM is there, submission and waiting for a job to leave the queue.

use crate::CliError;
use std::path::Path;
use std::process::Command;
use std::time::Duration;

/// Single-quotes `s` for a POSIX shell (plain words stay as they are).
pub fn quote(s: &str) -> String {
    if !s.is_empty()
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || "-_./=,:+%@".contains(c))
    {
        return s.to_string();
    }
    format!("'{}'", s.replace('\'', "'\\''"))
}

/// The error when one of SLURM's commands is not on PATH.
pub fn require(tool: &str) -> Result<(), CliError> {
    match Command::new(tool).arg("--version").output() {
        Ok(o) if o.status.success() => Ok(()),
        _ => Err(format!(
            "--slurm: SLURM's `{tool}` is not on PATH (or does not run). Install SLURM \
             (Debian: apt-get install slurm-wlm munge), start a one-node cluster with \
             tools/slurm/local-cluster.sh start and export SLURM_CONF as it says, or run \
             without --slurm"
        )
        .into()),
    }
}

/// Submits `script` with `sbatch --parsable` and `args`; returns the job id.
pub fn sbatch(args: &[String], script: &Path) -> Result<String, String> {
    let o = Command::new("sbatch")
        .arg("--parsable")
        .args(args)
        .arg(script)
        .output()
        .map_err(|e| format!("sbatch: {e}"))?;
    if !o.status.success() {
        return Err(format!(
            "sbatch {} failed: {}",
            script.display(),
            String::from_utf8_lossy(&o.stderr).trim()
        ));
    }
    let id = String::from_utf8_lossy(&o.stdout)
        .trim()
        .split(';')
        .next()
        .unwrap_or("")
        .to_string();
    if id.is_empty() {
        return Err(format!(
            "sbatch {}: no job id in its answer",
            script.display()
        ));
    }
    Ok(id)
}

/// Waits until job `id` (all its array tasks) has left the queue.
pub fn wait(id: &str) -> Result<(), String> {
    loop {
        let o = Command::new("squeue")
            .args(["-h", "-j", id])
            .output()
            .map_err(|e| format!("squeue: {e}"))?;
        // squeue fails once it no longer knows the job: it has left the queue.
        if !o.status.success() || String::from_utf8_lossy(&o.stdout).trim().is_empty() {
            return Ok(());
        }
        std::thread::sleep(Duration::from_millis(300));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quoting_is_safe_for_the_shell() {
        assert_eq!(quote("a b"), "'a b'");
        assert_eq!(quote("it's"), "'it'\\''s'");
        assert_eq!(
            quote("prosthesis.stiffness=400,600"),
            "prosthesis.stiffness=400,600"
        );
        assert_eq!(quote("$(rm)"), "'$(rm)'");
    }
}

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

/// Whether job `id` (any of its array tasks) is still in the queue. `squeue` refuses ids it
/// no longer knows ("Invalid job id"): that is an answer (no); any other failure is
/// retried a few times and then an error, so that a job still queued is never taken for
/// one that has ended.
pub fn queued(id: &str) -> Result<bool, String> {
    let mut last = String::new();
    for attempt in 0..6 {
        if attempt > 0 {
            std::thread::sleep(Duration::from_secs(2 * attempt));
        }
        let o = match Command::new("squeue").args(["-h", "-j", id]).output() {
            Ok(o) => o,
            Err(e) => {
                last = e.to_string();
                continue;
            }
        };
        if o.status.success() {
            return Ok(!String::from_utf8_lossy(&o.stdout).trim().is_empty());
        }
        let err = String::from_utf8_lossy(&o.stderr).into_owned();
        if err.contains("Invalid job id") {
            return Ok(false);
        }
        last = err.trim().to_string();
    }
    Err(format!("squeue -j {id} failed: {last}"))
}

/// Waits until job `id` (all its array tasks) has left the queue, polling less often as
/// it runs longer (from 0.3 s up to every 5 s).
pub fn wait(id: &str) -> Result<(), String> {
    let mut pause = 0.3;
    while queued(id)? {
        std::thread::sleep(Duration::from_secs_f64(pause));
        pause = (pause * 1.5).min(5.0);
    }
    Ok(())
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

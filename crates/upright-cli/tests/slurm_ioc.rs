//! `upright ioc --slurm` on a real (local) SLURM cluster (see slurm_sweep.rs): the general
//! case with batches of 4 through job arrays writes the local run's history, and a driver
//! restarted after its arrays ran submits nothing again.

use std::path::{Path, PathBuf};
use std::process::Command;

fn exe() -> &'static str {
    env!("CARGO_BIN_EXE_upright")
}

fn cluster() -> bool {
    if std::env::var_os("UPRIGHT_SLURM").is_some() {
        return true;
    }
    eprintln!("\n*** NOT RUN: no SLURM cluster (UPRIGHT_SLURM unset; .ci/run starts one) ***\n");
    false
}

fn s(p: &Path) -> String {
    p.to_string_lossy().into_owned()
}

/// The history without its wall-time column.
fn history(dir: &Path) -> Vec<String> {
    std::fs::read_to_string(dir.join("history.csv"))
        .unwrap()
        .lines()
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            f[..f.len() - 1].join(",")
        })
        .collect()
}

fn count(dir: &Path, prefix: &str) -> usize {
    std::fs::read_dir(dir)
        .unwrap()
        .flatten()
        .filter(|e| e.file_name().to_string_lossy().starts_with(prefix))
        .count()
}

fn count_ending(dir: &Path, suffix: &str) -> usize {
    std::fs::read_dir(dir)
        .unwrap()
        .flatten()
        .filter(|e| e.file_name().to_string_lossy().ends_with(suffix))
        .count()
}

#[test]
fn the_general_case_through_job_arrays_writes_the_local_history() {
    if !cluster() {
        return;
    }
    let tmp = std::env::temp_dir().join(format!("upright-slurm-ioc-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&tmp);
    std::fs::create_dir_all(&tmp).unwrap();
    let text = std::fs::read_to_string(
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../studies/ioc_general.toml"),
    )
    .unwrap();
    assert!(text.contains("batch = 2 "));
    let study = tmp.join("ioc_batch4.toml");
    std::fs::write(&study, text.replacen("batch = 2 ", "batch = 4 ", 1)).unwrap();
    let (local, remote) = (tmp.join("local"), tmp.join("slurm"));
    let run = |out: &Path, extra: &[&str]| {
        let mut args = vec![
            "ioc".to_string(),
            s(&study),
            "--out".into(),
            s(out),
            "--seed".into(),
            "3".into(),
            "--budget".into(),
            "12".into(),
            "--quiet".into(),
        ];
        args.extend(extra.iter().map(|a| a.to_string()));
        let r = Command::new(exe()).args(&args).output().unwrap();
        assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    };
    run(&local, &[]);
    run(&remote, &["--slurm", "--command", exe()]);
    assert_eq!(history(&local).len(), 13, "a header and 12 solves");
    assert_eq!(history(&local), history(&remote), "the same history");
    let slurm = remote.join("slurm");
    assert_eq!(
        count_ending(&slurm, ".sbatch"),
        3,
        "three batches of 4 as three arrays"
    );
    // Killed after its arrays ran but before it appended the last batch: the restarted
    // driver reads the tasks' results and submits nothing.
    let full = std::fs::read_to_string(remote.join("history.csv")).unwrap();
    let kept: Vec<&str> = full.lines().take(9).collect();
    std::fs::write(remote.join("history.csv"), kept.join("\n") + "\n").unwrap();
    let tasks = count(&slurm, "task-");
    run(&remote, &["--slurm", "--command", exe()]);
    assert_eq!(count(&slurm, "task-"), tasks, "no task ran again");
    assert_eq!(history(&local), history(&remote));
    let _ = std::fs::remove_dir_all(&tmp);
}

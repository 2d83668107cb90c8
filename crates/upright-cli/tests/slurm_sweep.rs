//! `upright sweep --slurm` on a real (local) SLURM cluster: `.ci/run` installs Debian's
//! slurm-wlm and munge, starts `tools/slurm/local-cluster.sh` and sets UPRIGHT_SLURM=1;
//! without it the cluster tests say they were not run. The missing-SLURM error is tested
//! everywhere.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

fn exe() -> &'static str {
    env!("CARGO_BIN_EXE_upright")
}

fn study() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../studies/sts_stiffness_sweep.toml")
}

fn cluster() -> bool {
    if std::env::var_os("UPRIGHT_SLURM").is_some() {
        return true;
    }
    eprintln!("\n*** NOT RUN: no SLURM cluster (UPRIGHT_SLURM unset; .ci/run starts one) ***\n");
    false
}

fn run(args: &[&str]) -> std::process::Output {
    Command::new(exe()).args(args).output().unwrap()
}

fn s(p: &Path) -> String {
    p.to_string_lossy().into_owned()
}

/// Waits until none of the sweep's jobs is queued.
fn wait_for(out: &Path) {
    let jobs: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("slurm/jobs.json")).unwrap())
            .unwrap();
    let ids: Vec<String> = jobs["submissions"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|s| {
            [
                s["array_job"].as_str().unwrap().to_string(),
                s["collect_job"].as_str().unwrap().to_string(),
            ]
        })
        .collect();
    let start = Instant::now();
    loop {
        let q = Command::new("squeue")
            .args(["-h", "-j", &ids.join(",")])
            .output()
            .unwrap();
        if String::from_utf8_lossy(&q.stdout).trim().is_empty() {
            return;
        }
        assert!(
            start.elapsed() < Duration::from_secs(600),
            "jobs {ids:?} still queued"
        );
        std::thread::sleep(Duration::from_millis(300));
    }
}

/// Objectives and peaks of sweep.csv (the solve-time column left out).
fn numbers(out: &Path) -> Vec<Vec<String>> {
    let csv = std::fs::read_to_string(out.join("sweep.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let skip = header.iter().position(|h| h.contains("solve")).unwrap();
    lines
        .map(|l| {
            l.split(',')
                .enumerate()
                .filter(|(k, _)| *k != skip)
                .map(|(_, v)| v.to_string())
                .collect()
        })
        .collect()
}

#[test]
fn a_sweep_through_sbatch_gives_the_local_numbers() {
    if !cluster() {
        return;
    }
    let tmp = std::env::temp_dir().join(format!("upright-slurm-same-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&tmp);
    let (local, remote) = (tmp.join("local"), tmp.join("slurm"));
    let st = s(&study());
    let r = run(&[
        "sweep",
        &st,
        "--out",
        &s(&local),
        "--intervals",
        "10",
        "--quiet",
    ]);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let r = run(&[
        "sweep",
        &st,
        "--out",
        &s(&remote),
        "--intervals",
        "10",
        "--slurm",
        "--command",
        exe(),
        "--members-per-task",
        "2",
    ]);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    assert!(String::from_utf8_lossy(&r.stdout).contains("2 tasks for 4 members"));
    wait_for(&remote);
    assert_eq!(
        numbers(&local),
        numbers(&remote),
        "the same objectives and peaks"
    );
    let st = run(&["sweep", &s(&remote), "--status"]);
    assert!(
        String::from_utf8_lossy(&st.stdout).contains("4 finished"),
        "{st:?}"
    );
    let _ = std::fs::remove_dir_all(&tmp);
}

#[test]
fn a_cancelled_task_leaves_no_member_and_resume_completes_it() {
    if !cluster() {
        return;
    }
    let tmp = std::env::temp_dir().join(format!("upright-slurm-cancel-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&tmp);
    let out = tmp.join("sweep");
    let st = s(&study());
    let r = run(&[
        "sweep",
        &st,
        "--out",
        &s(&out),
        "--intervals",
        "25",
        "--slurm",
        "--command",
        exe(),
        "--array-max",
        "1",
    ]);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let jobs: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("slurm/jobs.json")).unwrap())
            .unwrap();
    let array = jobs["submissions"][0]["array_job"]
        .as_str()
        .unwrap()
        .to_string();
    // Cancel task 0 once it runs (mid-solve: its member takes seconds at 25 intervals).
    let start = Instant::now();
    loop {
        let q = Command::new("squeue")
            .args(["-h", "-r", "-o", "%i %T", "-j", &array])
            .output()
            .unwrap();
        if String::from_utf8_lossy(&q.stdout).contains(&format!("{array}_0 RUNNING")) {
            break;
        }
        assert!(
            start.elapsed() < Duration::from_secs(120),
            "task 0 never ran"
        );
        std::thread::sleep(Duration::from_millis(100));
    }
    std::thread::sleep(Duration::from_millis(500));
    let c = Command::new("scancel")
        .arg(format!("{array}_0"))
        .status()
        .unwrap();
    assert!(c.success());
    wait_for(&out);
    let member = out.join("prosthesis.stiffness=400");
    assert!(!member.exists(), "a cancelled member leaves no folder");
    let visible: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with("prosthesis"))
        .collect();
    assert_eq!(visible.len(), 3, "{visible:?}");
    let st = run(&["sweep", &s(&out), "--status"]);
    let text = String::from_utf8_lossy(&st.stdout);
    assert!(
        text.contains("3 finished") && text.contains("1 failed"),
        "{text}"
    );
    // --resume submits that member alone; the collection job then polishes and tabulates.
    let r = run(&[
        "sweep",
        &s(&study()),
        "--out",
        &s(&out),
        "--intervals",
        "25",
        "--slurm",
        "--command",
        exe(),
        "--resume",
    ]);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    assert!(
        String::from_utf8_lossy(&r.stdout).contains("1 tasks for 1 members"),
        "{r:?}"
    );
    wait_for(&out);
    assert!(member.join("summary.json").exists());
    assert_eq!(numbers(&out).len(), 4);
    let st = run(&["sweep", &s(&out), "--status"]);
    assert!(String::from_utf8_lossy(&st.stdout).contains("4 finished"));
    let _ = std::fs::remove_dir_all(&tmp);
}

#[test]
fn without_slurm_the_error_says_how_to_install_it() {
    let tmp = std::env::temp_dir().join(format!("upright-slurm-none-{}", std::process::id()));
    let empty = tmp.join("bin");
    std::fs::create_dir_all(&empty).unwrap();
    let r = Command::new(exe())
        .args([
            "sweep",
            &s(&study()),
            "--out",
            &s(&tmp.join("sweep")),
            "--intervals",
            "10",
            "--slurm",
        ])
        .env("PATH", &empty)
        .output()
        .unwrap();
    assert_eq!(r.status.code(), Some(2));
    let e = String::from_utf8_lossy(&r.stderr);
    assert!(
        e.contains("sbatch") && e.contains("apt-get install slurm-wlm munge"),
        "{e}"
    );
    // --dry-run needs no scheduler: it writes and prints the scripts.
    let r = Command::new(exe())
        .args([
            "sweep",
            &s(&study()),
            "--out",
            &s(&tmp.join("sweep")),
            "--slurm",
            "--dry-run",
        ])
        .env("PATH", &empty)
        .output()
        .unwrap();
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    assert!(String::from_utf8_lossy(&r.stdout).contains("#SBATCH --array=0,1,2,3"));
    let _ = std::fs::remove_dir_all(&tmp);
}

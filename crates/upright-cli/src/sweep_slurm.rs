//! `upright sweep --slurm`: a sweep as a SLURM job array (one task per member, or per
//! chunk of members), with a dependent collection job that polishes and tabulates; and
//! `upright sweep DIR --status`, which reads the scheduler's queue.
//!
//! Each task runs `upright sweep STUDY --out DIR --member I`, which solves member I from
//! its own starts alone and moves its folder into place complete. The collection job
//! runs `upright sweep STUDY --out DIR --collect`: the polishing rounds from neighbours
//! and the tables, exactly as a local sweep does after its members, so the numbers are
//! those of a local `upright sweep` of the same file. The scripts hold only what the
//! user passed (study, folder, options, the command to run), no path or host of the
//! machine that wrote them.

use crate::slurm::{quote, require, sbatch};
use crate::CliError;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;

/// What the job scripts need.
pub struct SlurmPlan<'a> {
    /// The command that runs upright on the nodes (default `upright`).
    pub command: &'a str,
    /// The study file, as the user gave it.
    pub study: &'a Path,
    /// The sweep folder, as the user gave it.
    pub out: &'a Path,
    /// Arguments that define the members and the mesh (`--set`, `--intervals`), passed on.
    pub member_args: Vec<String>,
    /// Polishing rounds of the collection job.
    pub polish_rounds: usize,
    /// `--partition`.
    pub partition: Option<&'a str>,
    /// `--time` per task.
    pub time: Option<&'a str>,
    /// Cores of the collection job (its polishing runs that many members at once); each
    /// array task takes one core, as a member's solve runs on one thread.
    pub cpus_per_task: usize,
    /// At most this many tasks at once (`%M` of the array).
    pub array_max: Option<usize>,
    /// Members per task.
    pub members_per_task: usize,
}

fn path_arg(p: &Path) -> String {
    quote(&p.to_string_lossy())
}

/// The tasks' array indices for `members` (member indices), chunked `per` to a task:
/// task k runs members `chunks[k]`.
pub fn chunks(members: &[usize], per: usize) -> Vec<Vec<usize>> {
    members.chunks(per.max(1)).map(|c| c.to_vec()).collect()
}

impl SlurmPlan<'_> {
    fn header(&self, s: &mut String, name: &str, cpus: usize) {
        s.push_str("#!/bin/sh\n");
        let _ = writeln!(s, "#SBATCH --job-name={name}");
        let _ = writeln!(s, "#SBATCH --cpus-per-task={cpus}");
        if let Some(p) = self.partition {
            let _ = writeln!(s, "#SBATCH --partition={}", quote(p));
        }
        if let Some(t) = self.time {
            let _ = writeln!(s, "#SBATCH --time={}", quote(t));
        }
    }

    fn base(&self) -> String {
        let mut c = format!(
            "{} sweep {} --out {}",
            self.command,
            path_arg(self.study),
            path_arg(self.out)
        );
        for a in &self.member_args {
            c.push(' ');
            c.push_str(&quote(a));
        }
        c
    }

    /// The array script: task k runs the members of chunk k of `tasks`.
    pub fn array_script(&self, tasks: &[Vec<usize>]) -> String {
        let mut s = String::new();
        self.header(&mut s, "upright-sweep", 1);
        let indices = (0..tasks.len())
            .map(|k| k.to_string())
            .collect::<Vec<_>>()
            .join(",");
        let limit = self.array_max.map(|m| format!("%{m}")).unwrap_or_default();
        let _ = writeln!(s, "#SBATCH --array={indices}{limit}");
        let _ = writeln!(
            s,
            "#SBATCH --output={}/slurm/task-%a.out",
            self.out.to_string_lossy()
        );
        s.push_str("# Members of each task (array index: member indices).\n");
        s.push_str("case \"$SLURM_ARRAY_TASK_ID\" in\n");
        for (k, c) in tasks.iter().enumerate() {
            let list = c
                .iter()
                .map(|i| i.to_string())
                .collect::<Vec<_>>()
                .join(" ");
            let _ = writeln!(s, "  {k}) MEMBERS=\"{list}\" ;;");
        }
        s.push_str("  *) echo \"no members for task $SLURM_ARRAY_TASK_ID\" >&2; exit 2 ;;\nesac\n");
        s.push_str("status=0\nfor i in $MEMBERS; do\n");
        let _ = writeln!(s, "  {} --member \"$i\" --quiet || status=1", self.base());
        s.push_str("done\nexit $status\n");
        s
    }

    /// The collection script: polishing and tables once the array has ended.
    pub fn collect_script(&self) -> String {
        let mut s = String::new();
        self.header(&mut s, "upright-sweep-collect", self.cpus_per_task);
        let _ = writeln!(
            s,
            "#SBATCH --output={}/slurm/collect.out",
            self.out.to_string_lossy()
        );
        let _ = writeln!(
            s,
            "{} --collect --polish-rounds {} --jobs {}",
            self.base(),
            self.polish_rounds,
            self.cpus_per_task
        );
        s
    }
}

/// The jobs a submission made, kept in `DIR/slurm/jobs.json` for `--status`.
#[derive(Debug, Clone, Default, serde::Serialize, serde::Deserialize)]
pub struct Submissions {
    /// The members' folder names, in member order.
    #[serde(default)]
    pub members: Vec<String>,
    /// One entry per submission (the first, then each `--resume`).
    pub submissions: Vec<Submission>,
}

/// One submission.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct Submission {
    /// The array job's id.
    pub array_job: String,
    /// The collection job's id.
    pub collect_job: String,
    /// Per array task, its members.
    pub tasks: Vec<Vec<usize>>,
}

fn jobs_path(out: &Path) -> PathBuf {
    out.join("slurm").join("jobs.json")
}

/// Reads the submissions recorded in `out` (none when the file is not there).
pub fn read_submissions(out: &Path) -> Result<Submissions, CliError> {
    let path = jobs_path(out);
    match std::fs::read_to_string(&path) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(Submissions::default()),
        Err(e) => Err(format!("{}: {e}", path.display()).into()),
        Ok(t) => serde_json::from_str(&t).map_err(|e| {
            format!(
                "{}: {e} (the record of this sweep's SLURM jobs; remove it to start the \
                 record again)",
                path.display()
            )
            .into()
        }),
    }
}

/// Paths SBATCH directives cannot hold: they take no quoting, and `%` is a pattern.
pub fn check_directive_path(p: &Path, what: &str) -> Result<(), CliError> {
    let text = p.to_string_lossy();
    if text.chars().any(|c| c.is_whitespace() || c == '%') {
        return Err(format!(
            "--slurm: {what} `{text}` holds a space or `%`, which a job script's #SBATCH \
             --output line cannot carry; choose a folder name without them"
        )
        .into());
    }
    Ok(())
}

/// Writes the scripts for `members` (member indices) into `DIR/slurm/` and, unless
/// `dry_run`, submits them (the collection job after the whole array, whatever its
/// tasks' outcome) and records the job ids. Returns the text to print.
pub fn submit(
    plan: &SlurmPlan,
    names: &[String],
    members: &[usize],
    dry_run: bool,
) -> Result<String, CliError> {
    let dir = plan.out.join("slurm");
    std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let tasks = chunks(members, plan.members_per_task);
    let array = dir.join("sweep.sbatch");
    let collect = dir.join("collect.sbatch");
    std::fs::write(&array, plan.array_script(&tasks))
        .map_err(|e| format!("{}: {e}", array.display()))?;
    std::fs::write(&collect, plan.collect_script())
        .map_err(|e| format!("{}: {e}", collect.display()))?;
    let mut text = format!(
        "wrote {} ({} tasks for {} members) and {}\n",
        array.display(),
        tasks.len(),
        members.len(),
        collect.display()
    );
    if dry_run {
        text.push_str("--dry-run: nothing submitted\n\n");
        text.push_str(&plan.array_script(&tasks));
        text.push('\n');
        text.push_str(&plan.collect_script());
        return Ok(text);
    }
    require("sbatch")?;
    let array_job = sbatch(&[], &array)?;
    let collect_job = sbatch(&[format!("--dependency=afterany:{array_job}")], &collect)?;
    let mut subs = read_submissions(plan.out)?;
    subs.members = names.to_vec();
    subs.submissions.push(Submission {
        array_job: array_job.clone(),
        collect_job: collect_job.clone(),
        tasks,
    });
    let path = jobs_path(plan.out);
    std::fs::write(
        &path,
        serde_json::to_string_pretty(&subs).map_err(|e| e.to_string())?,
    )
    .map_err(|e| format!("{}: {e}", path.display()))?;
    let _ = writeln!(
        text,
        "submitted: array job {array_job}, collection job {collect_job} (after the array)"
    );
    Ok(text)
}

/// A member's state as the scheduler and the folder tell it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MemberState {
    /// Its folder is complete.
    Finished,
    /// Its task runs.
    Running,
    /// Its task waits.
    Pending,
    /// Submitted, no longer queued, and no complete folder: it failed or was cancelled.
    Failed,
    /// Never submitted.
    NotSubmitted,
}

/// The queue's states of array tasks: `(job id, task index) -> state` from `squeue`.
fn queue(jobs: &[&str]) -> Result<Vec<(String, usize, String)>, CliError> {
    if jobs.is_empty() {
        return Ok(Vec::new());
    }
    require("squeue")?;
    let o = Command::new("squeue")
        .args(["-h", "-r", "-o", "%i %T", "-j", &jobs.join(",")])
        .output()
        .map_err(|e| format!("squeue: {e}"))?;
    // squeue refuses job ids it no longer knows ("Invalid job id"): then none of them
    // is queued. Any other failure (the controller not answering) is an error, so that
    // a member still queued is never taken for a failed one.
    let text = if o.status.success() {
        String::from_utf8_lossy(&o.stdout).into_owned()
    } else {
        let err = String::from_utf8_lossy(&o.stderr);
        if !err.contains("Invalid job id") {
            return Err(format!("squeue failed: {}", err.trim()).into());
        }
        String::new()
    };
    let mut out = Vec::new();
    for line in text.lines() {
        let mut it = line.split_whitespace();
        let (Some(id), Some(state)) = (it.next(), it.next()) else {
            continue;
        };
        if let Some((job, task)) = id.split_once('_') {
            if let Ok(t) = task.parse::<usize>() {
                out.push((job.to_string(), t, state.to_string()));
            }
        }
    }
    Ok(out)
}

/// The collection jobs of earlier submissions that are still queued.
pub fn queued_collect_jobs(out: &Path) -> Result<Vec<String>, CliError> {
    let subs = read_submissions(out)?;
    let ids: Vec<&str> = subs
        .submissions
        .iter()
        .map(|s| s.collect_job.as_str())
        .collect();
    if ids.is_empty() {
        return Ok(Vec::new());
    }
    require("squeue")?;
    let o = Command::new("squeue")
        .args(["-h", "-o", "%i", "-j", &ids.join(",")])
        .output()
        .map_err(|e| format!("squeue: {e}"))?;
    if !o.status.success() {
        let err = String::from_utf8_lossy(&o.stderr);
        if err.contains("Invalid job id") {
            return Ok(Vec::new());
        }
        return Err(format!("squeue failed: {}", err.trim()).into());
    }
    Ok(String::from_utf8_lossy(&o.stdout)
        .lines()
        .map(|l| l.trim().to_string())
        .filter(|l| !l.is_empty())
        .collect())
}

/// Every member's state, from the submissions recorded in `out`, the queue and the
/// members' folders.
pub fn member_states(out: &Path) -> Result<(Vec<String>, Vec<MemberState>), CliError> {
    let subs = read_submissions(out)?;
    if subs.submissions.is_empty() {
        return Err(format!(
            "{}: no SLURM submission recorded ({} is missing); submit with --slurm first",
            out.display(),
            jobs_path(out).display()
        )
        .into());
    }
    let n = subs.members.len();
    let finished: Vec<bool> = subs
        .members
        .iter()
        .map(|m| out.join(m).join("summary.json").exists())
        .collect();
    let ids: Vec<&str> = subs
        .submissions
        .iter()
        .map(|s| s.array_job.as_str())
        .collect();
    let q = queue(&ids)?;
    let mut states = vec![MemberState::NotSubmitted; n];
    for s in &subs.submissions {
        for (k, members) in s.tasks.iter().enumerate() {
            let st = q
                .iter()
                .find(|(j, t, _)| *j == s.array_job && *t == k)
                .map(|(_, _, st)| st.as_str());
            for &i in members {
                if i >= n {
                    continue;
                }
                states[i] = match st {
                    Some("RUNNING" | "COMPLETING") => MemberState::Running,
                    Some(_) => MemberState::Pending,
                    None => MemberState::Failed,
                };
            }
        }
    }
    for (i, f) in finished.iter().enumerate() {
        if *f {
            states[i] = MemberState::Finished;
        }
    }
    Ok((subs.members, states))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn plan<'a>(study: &'a Path, out: &'a Path) -> SlurmPlan<'a> {
        SlurmPlan {
            command: "upright",
            study,
            out,
            member_args: vec!["--intervals".into(), "10".into()],
            polish_rounds: 2,
            partition: Some("short"),
            time: Some("00:10:00"),
            cpus_per_task: 1,
            array_max: Some(2),
            members_per_task: 2,
        }
    }

    #[test]
    fn scripts_hold_only_what_was_passed() {
        let (study, out) = (Path::new("studies/s t.toml"), Path::new("runs/sweep"));
        let p = plan(study, out);
        let tasks = chunks(&[0, 1, 2, 3, 4], 2);
        assert_eq!(tasks, vec![vec![0, 1], vec![2, 3], vec![4]]);
        let a = p.array_script(&tasks);
        assert!(a.starts_with("#!/bin/sh\n"));
        assert!(a.contains("#SBATCH --array=0,1,2%2\n"), "{a}");
        assert!(a.contains("#SBATCH --partition=short\n#SBATCH --time=00:10:00\n"));
        assert!(a.contains("  2) MEMBERS=\"4\" ;;"));
        assert!(
            a.contains(
                "upright sweep 'studies/s t.toml' --out runs/sweep --intervals 10 --member \"$i\""
            ),
            "{a}"
        );
        let c = p.collect_script();
        assert!(c.contains("--collect --polish-rounds 2 --jobs 1"), "{c}");
        // Nothing of this machine: no absolute path, user or host.
        for text in [&a, &c] {
            assert!(!text.contains("/work") && !text.contains("/tmp") && !text.contains("/root"));
        }
    }
}

//! `upright ik`: inverse kinematics of a marker trial (OpenSim's InverseKinematicsTool
//! problem), writing `ik.mot`, `marker_errors.sto` and `ik_summary.json`.

use crate::CliError;
use clap::Args;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;
use upright_lab::ik::{frames_in, solve_trial, IkFiles};
use upright_lab::lsq::Options;

/// Arguments of `upright ik`.
#[derive(Args, Debug)]
pub struct IkArgs {
    /// The model (`.osim`, any OpenSim version); forces upright cannot build yet are
    /// listed, not fatal (inverse kinematics needs only the bodies, joints and markers).
    pub model: PathBuf,
    /// Marker trajectories (`.trc`); default: the set-up's `marker_file`.
    #[arg(long)]
    pub markers: Option<PathBuf>,
    /// OpenSim's IK set-up (`InverseKinematicsTool` XML): its task set, time range,
    /// coordinate file and, unless given here, marker file.
    #[arg(long, conflicts_with = "tasks")]
    pub setup: Option<PathBuf>,
    /// An IK task-set file (`IKTaskSet` XML). Without a set-up or task set, every marker
    /// the model and the file share is tracked with weight 1.
    #[arg(long)]
    pub tasks: Option<PathBuf>,
    /// Time range (s); default: the set-up's, or the whole trial.
    #[arg(long, num_args = 2, value_names = ["START", "END"])]
    pub time: Option<Vec<f64>>,
    /// Output folder.
    #[arg(long)]
    pub out: PathBuf,
}

/// Runs `upright ik`.
pub fn run(a: &IkArgs) -> Result<ExitCode, CliError> {
    let started = Instant::now();
    let range = match &a.time {
        Some(t) => {
            if t[0].partial_cmp(&t[1]).is_none_or(|o| o.is_gt()) {
                return Err(format!(
                    "--time {} {}: the start must not be after the end",
                    t[0], t[1]
                )
                .into());
            }
            Some([t[0], t[1]])
        }
        None => None,
    };
    let files = IkFiles::read(
        &a.model,
        a.markers.as_deref(),
        a.setup.as_deref(),
        a.tasks.as_deref(),
        range,
    )?;
    let (model, data, data_name) = (&files.model, &files.data, &files.data_name);
    let problem = files.problem()?;
    let frames = frames_in(data, data_name, files.range)?;
    for s in &model.skipped {
        eprintln!(
            "note: {}:{}: <{}> '{}' is not read (inverse kinematics does not need it)",
            model.file, s.line, s.element, s.name
        );
    }
    for n in &problem.notes {
        eprintln!("note: {n}");
    }
    eprintln!(
        "ik: {} frames, {} markers tracked, {} of {} coordinates free",
        frames.len(),
        problem.markers.len(),
        problem.free.len(),
        model.ndof()
    );
    let solve_start = Instant::now();
    let step = (frames.len() / 10).max(1);
    let result = solve_trial(
        &problem,
        data,
        &frames,
        Options::default(),
        |done, total| {
            if done % step == 0 || done == total {
                let elapsed = solve_start.elapsed().as_secs_f64();
                let left = elapsed / done as f64 * (total - done) as f64;
                eprintln!("ik: frame {done}/{total}, {elapsed:.2} s, about {left:.2} s left");
            }
        },
    );
    let solve_s = solve_start.elapsed().as_secs_f64();
    upright_lab::ik::output::write(&result, &a.out)?;
    // Frames without any tracked marker have no error to average.
    let rms: Vec<f64> = result
        .frames
        .iter()
        .map(|f| f.rms_error())
        .filter(|v| v.is_finite())
        .collect();
    let (worst_frame, worst) = result
        .frames
        .iter()
        .enumerate()
        .map(|(k, f)| (k, f.max_error()))
        .fold((0, (0.0, 0)), |a, b| if b.1 .0 > a.1 .0 { b } else { a });
    let unconverged = result.frames.iter().filter(|f| !f.converged).count();
    let missing: Vec<serde_json::Value> = result
        .markers
        .iter()
        .zip(&result.missing)
        .filter(|(_, &n)| n > 0)
        .map(|(m, &n)| serde_json::json!({ "marker": m, "frames_missing": n }))
        .collect();
    let summary = serde_json::json!({
        "model": model.file,
        "markers_file": data_name,
        "setup": a.setup.as_ref().map(|p| p.display().to_string()),
        "frames": result.frames.len(),
        "time_range": [result.frames[0].time, result.frames.last().map(|f| f.time)],
        "markers_tracked": result.markers,
        "markers_missing": missing,
        "marker_error_rms_mean_m": rms.iter().sum::<f64>() / rms.len().max(1) as f64,
        "marker_error_rms_max_m": rms.iter().copied().fold(0.0, f64::max),
        "marker_error_max_m": worst.0,
        "marker_error_max_marker": result.markers[worst.1],
        "marker_error_max_time_s": result.frames[worst_frame].time,
        "frames_not_converged": unconverged,
        "iterations": result.frames.iter().map(|f| f.iterations).sum::<usize>(),
        "solve_seconds": solve_s,
    });
    write_json(&a.out.join("ik_summary.json"), &summary)?;
    for (m, &n) in result.markers.iter().zip(&result.missing) {
        if n > 0 {
            eprintln!(
                "note: marker {m} is missing in {n} of {} frames (left out of those)",
                result.frames.len()
            );
        }
    }
    println!(
        "ik: {} frames in {:.3} s (solve {:.3} s); marker RMS error mean {:.2} mm, max {:.2} mm; \
         largest marker error {:.2} mm ({} at {:.3} s){}",
        result.frames.len(),
        started.elapsed().as_secs_f64(),
        solve_s,
        1e3 * summary["marker_error_rms_mean_m"].as_f64().unwrap_or(0.0),
        1e3 * summary["marker_error_rms_max_m"].as_f64().unwrap_or(0.0),
        1e3 * worst.0,
        result.markers[worst.1],
        result.frames[worst_frame].time,
        if unconverged > 0 {
            format!("; {unconverged} frames not converged")
        } else {
            String::new()
        }
    );
    println!("wrote {}", a.out.join("ik.mot").display());
    Ok(if unconverged > 0 {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    })
}

fn write_json(path: &Path, v: &serde_json::Value) -> Result<(), CliError> {
    let text = serde_json::to_string_pretty(v)?;
    std::fs::write(path, text + "\n").map_err(|e| format!("{}: {e}", path.display()).into())
}

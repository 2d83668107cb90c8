//! The result folder of one prediction: `solution.sto`, `timeseries.csv`,
//! `summary.json`, written whether or not the solve converged.

use crate::output::{motion_figures, write_sto, ContactGroups, RunInfo, Side, Summary, TimeSeries};
use crate::predict::Prepared;
use std::path::Path;
use upright_ocp::Solution;

/// The sides of `prepared`'s study (left/right when it names none).
pub fn sides(prepared: &Prepared) -> Vec<Side> {
    if prepared.study.sides.is_empty() {
        Side::left_right()
    } else {
        prepared
            .study
            .sides
            .iter()
            .map(|(label, suffix)| Side::new(label, suffix))
            .collect()
    }
}

/// Writes the three files of `solution` into `dir` (created) and returns the summary.
pub fn write_results(
    dir: &Path,
    prepared: &Prepared,
    solution: &Solution,
) -> Result<Summary, String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: cannot create: {e}", dir.display()))?;
    let model = &prepared.model;
    let traj = solution.reached();
    let meta = vec![
        ("status".to_string(), solution.status.to_string()),
        ("objective".to_string(), format!("{:e}", solution.objective)),
    ];
    write_sto(&dir.join("solution.sto"), model, traj, &meta).map_err(|e| e.to_string())?;
    let sides = sides(prepared);
    let groups = ContactGroups::new(model, &sides).map_err(|e| e.to_string())?;
    let series = TimeSeries::compute(model, traj, &groups).map_err(|e| e.to_string())?;
    series
        .write_csv(&dir.join("timeseries.csv"))
        .map_err(|e| e.to_string())?;
    let figures = motion_figures(&series, &sides).map_err(|e| e.to_string())?;
    let mut summary = Summary::new(solution, &[], &figures);
    summary.parameters = prepared.parameters.iter().cloned().collect();
    summary.run = Some(run_info(prepared, solution, &sides));
    summary
        .write(&dir.join("summary.json"))
        .map_err(|e| e.to_string())?;
    Ok(summary)
}

/// How `solution` was made from `prepared`.
fn run_info(prepared: &Prepared, solution: &Solution, sides: &[Side]) -> RunInfo {
    let model = prepared.study.model_path();
    let model = std::fs::canonicalize(&model).unwrap_or(model);
    RunInfo {
        study_file: prepared.study.source.display().to_string(),
        model_file: model.display().to_string(),
        sides: sides
            .iter()
            .map(|s| (s.label.clone(), s.suffix.clone()))
            .collect(),
        backend: solution.backend.clone(),
        backend_status: solution.backend_status.clone(),
        transcription: solution.scheme.name().to_string(),
        intervals: solution.intervals,
        tolerance: prepared.settings.tolerance,
        max_violation: solution.max_violation,
        setup_seconds: solution.timings.setup_seconds,
        evaluation_seconds: solution.timings.evaluation_seconds,
        solver_seconds: solution.timings.solver_seconds,
    }
}

//! The result folder of one prediction: `solution.sto`, `timeseries.csv`,
//! `summary.json`, written whether or not the solve converged.

use crate::output::{motion_figures, write_sto, ContactGroups, Side, Summary, TimeSeries};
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
    summary
        .write(&dir.join("summary.json"))
        .map_err(|e| e.to_string())?;
    Ok(summary)
}

//! The result folder of one prediction, whatever its formulation: `solution.sto`,
//! `timeseries.csv`, `summary.json`, written whether or not the solve converged.
//!
//! The formulation decides what the trajectory file and the time series hold (the
//! torque-driven layout of [`crate::output::layout`] with reaction forces and peaks per
//! side, or the muscle-driven one of [`crate::output::muscle_files`] with each muscle's
//! states and forces); the summary and its run information are made here, once.

use crate::output::muscle_files::{sto_table, timeseries_csv};
use crate::output::plausibility;
use crate::output::{
    motion_figures, ContactGroups, MocoLayout, MocoTable, MotionFigures, MuscleSettings,
    Plausibility, RunInfo, Summary, TimeSeries,
};
use crate::prepare::Prepared;
use std::collections::BTreeMap;
use std::path::Path;
use upright_ocp::{Solution, Trajectory};
use upright_problem::{AnyFormulation, Formulation};

/// What a result folder holds besides `summary.json`, and what the summary takes from
/// the motion.
struct ResultFiles {
    sto: MocoTable,
    timeseries: String,
    figures: MotionFigures,
    /// The sides the figures are per (label, coordinate suffix).
    sides: Vec<(String, String)>,
    muscles: Option<MuscleSettings>,
    plausibility: Option<Plausibility>,
}

/// The files of `traj` as `prepared`'s formulation lays them out; `metadata` goes into
/// the `.sto` header.
fn result_files(
    prepared: &Prepared,
    traj: &Trajectory,
    metadata: &[(String, String)],
) -> Result<ResultFiles, String> {
    let text = |e: crate::output::OutputError| e.to_string();
    match prepared.formulation() {
        AnyFormulation::Torque(f) => {
            let model = f.model();
            let sto = MocoLayout::torque_driven(model, &[])
                .table(model, traj, metadata)
                .map_err(text)?;
            let sides = prepared.sides();
            let groups = ContactGroups::new(model, &sides).map_err(text)?;
            let series = TimeSeries::compute(model, traj, &groups).map_err(text)?;
            let figures = motion_figures(&series, &sides).map_err(text)?;
            let prosthesis = prepared.study.prosthesis.as_ref().and_then(|p| {
                let spring = match &p.force {
                    Some(n) => model.springs.iter().find(|s| &s.name == n),
                    None => model.springs.first(),
                }?;
                Some(model.coordinates[spring.coordinate].name.clone())
            });
            let plausibility = plausibility::assess(
                &series,
                &plausibility::Context {
                    bounds: &prepared.task.coordinate_bounds,
                    prosthesis: prosthesis.as_deref(),
                    seat_off_time: figures.seat_off_time,
                    mass: model.total_mass(),
                },
            );
            Ok(ResultFiles {
                sto,
                timeseries: series.to_csv(),
                figures,
                sides: sides
                    .iter()
                    .map(|s| (s.label.clone(), s.suffix.clone()))
                    .collect(),
                muscles: None,
                plausibility: Some(plausibility),
            })
        }
        AnyFormulation::Muscle(f) => {
            let m = f.model();
            Ok(ResultFiles {
                sto: sto_table(f, traj, metadata),
                timeseries: timeseries_csv(f, traj),
                figures: MotionFigures {
                    body_weight_newtons: m.total_mass() * m.gravity.norm(),
                    seat_off_time: None,
                    peaks: BTreeMap::new(),
                },
                sides: Vec::new(),
                muscles: Some(MuscleSettings::new(
                    m.muscles.iter().map(|mu| mu.name.as_str()),
                    f.muscles(),
                )),
                plausibility: None,
            })
        }
    }
}

/// [`write_results`] of a prediction, with its search's record in `summary.json` when it
/// came from one.
pub fn write_prediction(
    dir: &Path,
    prepared: &Prepared,
    solution: &Solution,
    search: Option<crate::output::SearchSummary>,
) -> Result<Summary, String> {
    let mut summary = write_results(dir, prepared, solution)?;
    if let Some(search) = search {
        summary.search = Some(search);
        summary
            .write(&dir.join("summary.json"))
            .map_err(|e| e.to_string())?;
    }
    Ok(summary)
}

/// Writes the three files of `solution` into `dir` (created) and returns the summary.
pub fn write_results(
    dir: &Path,
    prepared: &Prepared,
    solution: &Solution,
) -> Result<Summary, String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: cannot create: {e}", dir.display()))?;
    let traj = solution.reached();
    let meta = vec![
        ("status".to_string(), solution.status.to_string()),
        ("objective".to_string(), format!("{:e}", solution.objective)),
    ];
    let files = result_files(prepared, traj, &meta)?;
    files
        .sto
        .write(&dir.join("solution.sto"))
        .map_err(|e| e.to_string())?;
    let path = dir.join("timeseries.csv");
    std::fs::write(&path, &files.timeseries)
        .map_err(|e| format!("{}: cannot write: {e}", path.display()))?;
    let mut summary = Summary::new(solution, &[], &files.figures);
    summary.parameters = prepared.parameters.iter().cloned().collect();
    summary.run = Some(run_info(prepared, solution, files.sides));
    summary.muscles = files.muscles;
    summary.plausibility = files.plausibility;
    summary
        .write(&dir.join("summary.json"))
        .map_err(|e| e.to_string())?;
    Ok(summary)
}

/// How `solution` was made from `prepared`.
fn run_info(prepared: &Prepared, solution: &Solution, sides: Vec<(String, String)>) -> RunInfo {
    let model = prepared.study.model_path();
    let model = std::fs::canonicalize(&model).unwrap_or(model);
    RunInfo {
        study_file: prepared.study.source.display().to_string(),
        model_file: model.display().to_string(),
        sides,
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

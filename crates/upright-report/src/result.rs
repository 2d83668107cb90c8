//! A result folder as the report reads it: `summary.json`, `timeseries.csv`, and
//! `solution.sto` drawn as a figure on the model the summary names.

use super::figure::StickFigure;
use std::path::{Path, PathBuf};
use upright_analysis::process::{read_table, Table};
use upright_analysis::MotionWindow;
use upright_model::coordinate::MotionType;
use upright_model::{read_file, Model, ReadOptions};
use upright_ocp::Trajectory;
use upright_study::output::{Block, ContactGroups, MocoTable, Side, Summary};

/// One result folder, loaded.
#[derive(Debug, Clone)]
pub struct ReportResult {
    /// The folder.
    pub dir: PathBuf,
    /// Its label in legends: its swept parameters, else the folder's name.
    pub label: String,
    /// `summary.json`.
    pub summary: Summary,
    /// `timeseries.csv`.
    pub series: Table,
    /// Onset and end of its motion (0 and 100 %).
    pub window: MotionWindow,
    /// Sides of the body.
    pub sides: Vec<Side>,
    /// The model file drawn.
    pub model_file: PathBuf,
    /// The figure.
    pub figure: StickFigure,
}

fn need(dir: &Path, name: &str) -> Result<PathBuf, String> {
    let p = dir.join(name);
    if p.is_file() {
        Ok(p)
    } else {
        Err(format!(
            "{}: not a result folder: it has no {name} (a folder written by `upright predict` \
             or `upright sweep` has solution.sto, timeseries.csv and summary.json)",
            dir.display()
        ))
    }
}

impl ReportResult {
    /// Loads `dir`; the model is `model` when given, else the one its summary names.
    pub fn load(dir: &Path, model: Option<&Path>) -> Result<Self, String> {
        let summary_path = need(dir, "summary.json")?;
        let series_path = need(dir, "timeseries.csv")?;
        let sto_path = need(dir, "solution.sto")?;
        let summary = Summary::read(&summary_path).map_err(|e| e.to_string())?;
        let series = read_table(&series_path).map_err(|e| e.to_string())?;
        let model_file = match (model, &summary.run) {
            (Some(m), _) => m.to_path_buf(),
            (None, Some(run)) => PathBuf::from(&run.model_file),
            (None, None) => {
                return Err(format!(
                "{}: names no model file (written by an older upright); give it with --model FILE",
                summary_path.display()
            ))
            }
        };
        if !model_file.is_file() {
            return Err(format!(
                "{}: the model file {} does not exist; give it with --model FILE",
                summary_path.display(),
                model_file.display()
            ));
        }
        let model = read_file(&model_file, ReadOptions::default()).map_err(|e| e.to_string())?;
        let sides: Vec<Side> = match &summary.run {
            Some(run) if !run.sides.is_empty() => {
                run.sides.iter().map(|(l, s)| Side::new(l, s)).collect()
            }
            // Left and right, as far as the model has them (one-legged models have one).
            _ => Side::left_right()
                .into_iter()
                .filter(|s| model.dof_index(&s.hip()).is_some())
                .collect(),
        };
        let traj = coordinates_of(&sto_path, &model)?;
        let groups = ContactGroups::new(&model, &sides)
            .map_err(|e| format!("{}: {e}", model_file.display()))?;
        let figure =
            StickFigure::compute(&model, &traj, &groups, &sides, summary.body_weight_newtons);
        let label = if summary.parameters.is_empty() {
            dir.file_name()
                .map_or_else(|| dir.display().to_string(), |n| n.to_string_lossy().into())
        } else {
            summary
                .parameters
                .iter()
                .map(|(k, v)| parameter_label(&model, k, *v))
                .collect::<Vec<_>>()
                .join(", ")
        };
        Ok(Self {
            dir: dir.to_path_buf(),
            label,
            window: MotionWindow::of_series(&series),
            summary,
            series,
            sides,
            model_file,
            figure,
        })
    }

    /// The series column `name`, with its normalised times (%) and times (s).
    pub fn curve(&self, name: &str) -> Option<(Vec<f64>, Vec<f64>, Vec<f64>)> {
        let y = self.series.column(name)?;
        let p = self
            .series
            .time
            .iter()
            .map(|&t| self.window.percent(t))
            .collect();
        Some((p, self.series.time.clone(), y.to_vec()))
    }
}

/// `name = value` for a legend, in the study's units: SI, but degrees for the bounds of
/// a rotational coordinate (`bounds.ankle_angle_l.max = 15°`).
pub fn parameter_label(model: &Model, name: &str, value: f64) -> String {
    let rotational = name
        .strip_prefix("bounds.")
        .and_then(|rest| rest.rsplit_once('.'))
        .and_then(|(coord, _)| model.coordinate_index(coord))
        .is_some_and(|c| model.coordinates[c].motion == MotionType::Rotational);
    if rotational {
        format!("{name} = {}°", (value.to_degrees() * 1e4).round() / 1e4)
    } else {
        format!("{name} = {}", upright_study::sweep_run::short_value(value))
    }
}

/// The coordinate values and speeds of a MocoTrajectory file (any layout: states are
/// found by their `/jointset/<joint>/<coordinate>/value|speed` names; a missing speed is
/// taken as zero), as a trajectory with states `q`, `u` and no controls.
pub fn coordinates_of(path: &Path, model: &Model) -> Result<Trajectory, String> {
    let table = MocoTable::read(path).map_err(|e| e.to_string())?;
    let mut value = Vec::new();
    let mut speed = Vec::new();
    for &c in model.dofs() {
        let name = model.coordinate_path(c);
        let Some(v) = table.column(Block::States, &format!("{name}/value")) else {
            return Err(format!(
                "{}: no state `{name}/value` of model {}; its states are: {}",
                path.display(),
                model.file,
                table.block(Block::States).join(", ")
            ));
        };
        value.push(v);
        speed.push(table.column(Block::States, &format!("{name}/speed")));
    }
    let states = table
        .rows
        .iter()
        .map(|row| {
            let mut x: Vec<f64> = value.iter().map(|&j| row[j]).collect();
            x.extend(speed.iter().map(|j| j.map_or(0.0, |j| row[j])));
            x
        })
        .collect();
    Ok(Trajectory {
        times: table.times.clone(),
        states,
        controls: vec![Vec::new(); table.times.len()],
        parameters: Vec::new(),
    })
}

/// Makes `labels` unique by appending the folder name to repeated ones.
pub fn unique_labels(results: &mut [ReportResult]) {
    for i in 0..results.len() {
        let repeated = results
            .iter()
            .enumerate()
            .any(|(j, r)| j != i && r.label == results[i].label);
        if repeated {
            let name = results[i].dir.display().to_string();
            results[i].label = format!("{} ({name})", results[i].label);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bounds_of_rotations_are_labelled_in_degrees() {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../models/sts_healthy_planar.osim"
        );
        let m = read_file(path, ReadOptions::default()).unwrap();
        let l = parameter_label(&m, "bounds.ankle_angle_l.max", 15f64.to_radians());
        assert_eq!(l, "bounds.ankle_angle_l.max = 15°");
        let l = parameter_label(&m, "bounds.pelvis_ty.min", 0.5);
        assert_eq!(l, "bounds.pelvis_ty.min = 0.5");
        assert_eq!(
            parameter_label(&m, "prosthesis.stiffness", 400.0),
            "prosthesis.stiffness = 400"
        );
    }
}

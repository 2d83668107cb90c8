//! The inputs of an inverse-kinematics run read from their files, as `upright ik` and the
//! Python package take them: the model, the marker file, the set-up or task set (or every
//! marker the model and the file share, weight 1), its coordinate file and time range.

use super::problem::IkProblem;
use super::setup::{read_setup, read_tasks, MarkerTask, TaskSet};
use crate::error::{IkError, Result};
use std::path::Path;
use upright_analysis::process::{read_table, read_trc, MarkerTable, Table};
use upright_model::{read_file, Model, ReadOptions};

/// Everything an IK run reads.
pub struct IkFiles {
    /// The model (forces it cannot build are listed in `model.skipped`, not refused).
    pub model: Model,
    /// The marker trajectories.
    pub data: MarkerTable,
    /// The marker file's name, for messages.
    pub data_name: String,
    /// The tasks.
    pub tasks: TaskSet,
    /// The set-up's coordinate file and its name, if it names one.
    pub coordinates: Option<(Table, String)>,
    /// The time range: the one given, else the set-up's.
    pub range: Option<[f64; 2]>,
}

impl IkFiles {
    /// Reads the files: `markers` defaults to the set-up's marker file.
    pub fn read(
        model: &Path,
        markers: Option<&Path>,
        setup: Option<&Path>,
        tasks: Option<&Path>,
        range: Option<[f64; 2]>,
    ) -> Result<Self> {
        let model = read_file(
            model,
            ReadOptions {
                skip_unsupported: true,
            },
        )?;
        let setup = setup.map(read_setup).transpose()?;
        let marker_file = match (markers, setup.as_ref().and_then(|s| s.marker_file.clone())) {
            (Some(m), _) => m.to_path_buf(),
            (None, Some(m)) => m,
            (None, None) => {
                return Err(IkError::Tasks(
                    "no marker file: give one (--markers TRIAL.trc) or a set-up naming one".into(),
                ))
            }
        };
        let data = read_trc(&marker_file)?;
        let tasks = match (&setup, tasks) {
            (Some(s), _) => s.tasks.clone(),
            (None, Some(t)) => read_tasks(t)?,
            (None, None) => TaskSet {
                markers: data
                    .names
                    .iter()
                    .filter(|n| model.marker_index(n).is_some())
                    .map(|n| MarkerTask {
                        name: n.clone(),
                        apply: true,
                        weight: 1.0,
                    })
                    .collect(),
                coordinates: Vec::new(),
            },
        };
        let coordinates = match setup.as_ref().and_then(|s| s.coordinate_file.clone()) {
            None => None,
            Some(p) => Some((read_table(&p)?, p.display().to_string())),
        };
        Ok(Self {
            model,
            data,
            data_name: marker_file.display().to_string(),
            tasks,
            coordinates,
            range: range.or_else(|| setup.as_ref().and_then(|s| s.time_range)),
        })
    }

    /// The problem of these files.
    pub fn problem(&self) -> Result<IkProblem<'_>> {
        IkProblem::new(
            &self.model,
            &self.tasks,
            &self.data,
            &self.data_name,
            self.coordinates.as_ref().map(|(t, n)| (t, n.as_str())),
        )
    }
}

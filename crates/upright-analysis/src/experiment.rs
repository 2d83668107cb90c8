//! Experimental data over normalised time: per variable, the mean and standard deviation
//! across trials or subjects.
//!
//! The file is a CSV, or an OpenSim `.sto`/`.mot` (header ending in `endheader`), whose
//! first column is `percent` (normalised time 0-100 %, from motion onset to end; `time`
//! is accepted as a synonym), followed by pairs of columns `<variable>_mean` and
//! `<variable>_sd`. `<variable>` is a column name of the prediction's `timeseries.csv`,
//! in its units: `hip_flexion_r_deg`, `knee_angle_l_deg`, `grf_intact_bw`, `seat_bw`,
//! `com_y_m`, ... For example:
//!
//! ```text
//! percent,hip_flexion_r_deg_mean,hip_flexion_r_deg_sd,grf_intact_bw_mean,grf_intact_bw_sd
//! 0,95.1,6.2,0.21,0.05
//! 10,96.0,6.0,0.30,0.06
//! ...
//! ```

use crate::process::table::{names_line, parse_keyed_table, TableError};
use std::path::Path;

/// One measured variable.
#[derive(Debug, Clone, PartialEq)]
pub struct ExperimentVariable {
    /// Its name, a `timeseries.csv` column.
    pub name: String,
    /// Mean over trials or subjects, at each normalised time.
    pub mean: Vec<f64>,
    /// Standard deviation, at each normalised time.
    pub sd: Vec<f64>,
}

/// The contents of an experiment file.
#[derive(Debug, Clone, PartialEq)]
pub struct Experiment {
    /// Where it was read from.
    pub file: String,
    /// Normalised times (%).
    pub percent: Vec<f64>,
    /// The variables, in file order.
    pub variables: Vec<ExperimentVariable>,
}

impl Experiment {
    /// Reads an experiment file.
    pub fn read(path: &Path) -> Result<Self, TableError> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| TableError::Io {
            file: file.clone(),
            message: e.to_string(),
        })?;
        Self::parse(&text, &file)
    }

    /// Parses the text of an experiment file; `file` names it in errors.
    pub fn parse(text: &str, file: &str) -> Result<Self, TableError> {
        let table = parse_keyed_table(text, file, &["percent", "time"])?;
        let err = |message: String| TableError::Format {
            file: file.to_string(),
            line: names_line(text),
            message,
        };
        let (lo, hi) = (table.time[0], table.time[table.time.len() - 1]);
        if lo < 0.0 || hi > 100.0 {
            return Err(err(format!(
                "normalised time runs from {lo} to {hi}; it must lie within 0-100 (%)"
            )));
        }
        let mut variables: Vec<ExperimentVariable> = Vec::new();
        for (name, column) in table.names.iter().zip(&table.columns) {
            let (base, is_mean) = if let Some(b) = name.strip_suffix("_mean") {
                (b, true)
            } else if let Some(b) = name.strip_suffix("_sd") {
                (b, false)
            } else {
                return Err(err(format!(
                    "column `{name}` ends in neither `_mean` nor `_sd`; columns come in pairs \
                     `<variable>_mean`, `<variable>_sd`"
                )));
            };
            if !is_mean {
                if let Some(v) = column.iter().find(|v| **v < 0.0) {
                    return Err(err(format!(
                        "column `{name}` has a negative standard deviation {v}"
                    )));
                }
            }
            let k = match variables.iter().position(|v| v.name == base) {
                Some(k) => k,
                None => {
                    variables.push(ExperimentVariable {
                        name: base.to_string(),
                        mean: Vec::new(),
                        sd: Vec::new(),
                    });
                    variables.len() - 1
                }
            };
            let slot = if is_mean {
                &mut variables[k].mean
            } else {
                &mut variables[k].sd
            };
            if !slot.is_empty() {
                return Err(err(format!("column `{name}` appears twice")));
            }
            *slot = column.clone();
        }
        for v in &variables {
            if v.mean.is_empty() || v.sd.is_empty() {
                let missing = if v.mean.is_empty() { "mean" } else { "sd" };
                return Err(err(format!(
                    "variable `{}` has no `{}_{missing}` column; each needs both `_mean` and `_sd`",
                    v.name, v.name
                )));
            }
        }
        Ok(Self {
            file: file.to_string(),
            percent: table.time,
            variables,
        })
    }

    /// The variable named `name`.
    pub fn variable(&self, name: &str) -> Option<&ExperimentVariable> {
        self.variables.iter().find(|v| v.name == name)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_pairs_of_columns() {
        let csv = "percent,knee_deg_mean,knee_deg_sd,seat_bw_sd,seat_bw_mean\n\
                   0,90,5,0.1,0.6\n50,45,6,0.0,0.0\n75,20,4,0,0\n100,0,3,0,0\n";
        let e = Experiment::parse(csv, "e.csv").unwrap();
        assert_eq!(e.percent, vec![0.0, 50.0, 75.0, 100.0]);
        assert_eq!(e.variables.len(), 2);
        let seat = e.variable("seat_bw").unwrap();
        assert_eq!(seat.mean, vec![0.6, 0.0, 0.0, 0.0]);
        assert_eq!(seat.sd, vec![0.1, 0.0, 0.0, 0.0]);
    }

    #[test]
    fn reads_an_opensim_sto_with_time_as_percent() {
        let sto = "experiment\nversion=1\nendheader\ntime\tknee_deg_mean\tknee_deg_sd\n\
                   0\t90\t5\n40\t60\t5\n80\t10\t4\n100\t0\t3\n";
        let e = Experiment::parse(sto, "e.sto").unwrap();
        assert_eq!(e.percent, vec![0.0, 40.0, 80.0, 100.0]);
        assert_eq!(e.variable("knee_deg").unwrap().sd, vec![5.0, 5.0, 4.0, 3.0]);
        let bad = sto.replace("knee_deg_sd", "knee_sd");
        let msg = Experiment::parse(&bad, "e.sto").unwrap_err().to_string();
        assert!(msg.starts_with("e.sto:4:"), "{msg}");
    }

    #[test]
    fn errors_name_the_file_column_and_what_is_accepted() {
        let bad = |text: &str| Experiment::parse(text, "x.csv").unwrap_err().to_string();
        let e = bad("percent,knee_deg_mean\n0,1\n1,2\n2,3\n3,4\n");
        assert!(e.contains("x.csv:1") && e.contains("knee_deg_sd"), "{e}");
        let e = bad("percent,knee_deg\n0,1\n1,2\n2,3\n3,4\n");
        assert!(e.contains("`knee_deg`") && e.contains("_mean"), "{e}");
        let e = bad("percent,k_mean,k_sd\n0,1,1\n1,2,-1\n2,3,1\n3,4,1\n");
        assert!(e.contains("negative") && e.contains("-1"), "{e}");
        let e = bad("percent,k_mean,k_sd\n0,1,1\n50,2,1\n100,3,1\n120,4,1\n");
        assert!(e.contains("0-100") && e.contains("120"), "{e}");
        let e = bad("seconds,k_mean,k_sd\n0,1,1\n50,2,1\n100,3,1\n120,4,1\n");
        assert!(e.contains("`percent`"), "{e}");
    }
}

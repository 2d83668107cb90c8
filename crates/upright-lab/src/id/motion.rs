//! A recorded motion for inverse dynamics: the coordinates of a motion file, filtered if
//! asked and differentiated; or read back exactly from the kinematics an earlier run wrote.

use crate::error::{IkError, Result};
use upright_analysis::process::butterworth::filtfilt;
use upright_analysis::process::spline::CubicSpline;
use upright_analysis::process::Table;
use upright_model::coordinate::MotionType;
use upright_model::dynamics::FullState;
use upright_model::Model;

/// Coordinates over time: values, speeds and accelerations of every coordinate of the
/// model (coupled ones from their couplers), rad or m.
#[derive(Clone, Debug)]
pub struct Motion {
    /// Times (s).
    pub time: Vec<f64>,
    /// Per time, every coordinate's value, speed and acceleration.
    pub states: Vec<FullState<f64>>,
}

/// The generalised coordinates of `model` from the motion `table` (read from `file`),
/// filtered at `cutoff` Hz if given and differentiated, at the table's times inside
/// `range`. A locked coordinate the file lacks keeps its default value.
pub fn motion_from_table(
    model: &Model,
    table: &Table,
    file: &str,
    cutoff: Option<f64>,
    range: Option<[f64; 2]>,
) -> Result<Motion> {
    let t = &table.time;
    if t.len() < 4 {
        return Err(IkError::Tasks(format!(
            "{file}: {} rows; differentiating needs at least 4",
            t.len()
        )));
    }
    let degrees = table.in_degrees.unwrap_or(false);
    let dofs = model.dofs();
    let mut missing = Vec::new();
    let mut splines = Vec::with_capacity(dofs.len());
    let n = t.len();
    let dt = (t[n - 1] - t[0]) / (n - 1) as f64;
    let grid: Vec<f64> = (0..n).map(|i| t[0] + i as f64 * dt).collect();
    for &c in dofs {
        let co = &model.coordinates[c];
        let Some(col) = table.column(&co.name) else {
            if co.locked {
                splines.push(None);
            } else {
                missing.push(co.name.clone());
            }
            continue;
        };
        let scale = if degrees && co.motion == MotionType::Rotational {
            std::f64::consts::PI / 180.0
        } else {
            1.0
        };
        let y: Vec<f64> = col.iter().map(|v| v * scale).collect();
        let raw = CubicSpline::new(t, &y)
            .ok_or_else(|| IkError::Tasks(format!("{file}: times must increase")))?;
        let spline = match cutoff {
            None => raw,
            Some(fc) => {
                let uniform: Vec<f64> = grid.iter().map(|&x| raw.eval(x).0).collect();
                let fs = 1.0 / dt;
                let filtered = filtfilt(&uniform, fc, fs).ok_or_else(|| {
                    IkError::Tasks(format!(
                        "{file}: cut-off {fc} Hz is not usable at {fs:.1} Hz sampling; it must \
                         be positive and below {:.1} Hz",
                        0.5 * fs * (2f64.sqrt() - 1.0).powf(0.25)
                    ))
                })?;
                CubicSpline::new(&grid, &filtered)
                    .ok_or_else(|| IkError::Tasks(format!("{file}: too few rows")))?
            }
        };
        splines.push(Some(spline));
    }
    if !missing.is_empty() {
        return Err(IkError::Tasks(format!(
            "{file} has no column for {} of the model's coordinates: {} (its columns: {})",
            missing.len(),
            missing.join(", "),
            table.names.join(", ")
        )));
    }
    let keep: Vec<usize> = match range {
        None => (0..n).collect(),
        Some([a, b]) => {
            let k: Vec<usize> = (0..n)
                .filter(|&i| t[i] >= a - 5e-7 && t[i] <= b + 5e-7)
                .collect();
            if k.is_empty() {
                return Err(IkError::Tasks(format!(
                    "time range {a} to {b} s holds no row of {file} (its rows run from {} to {} s)",
                    t[0],
                    t[n - 1]
                )));
            }
            k
        }
    };
    let mut states = Vec::with_capacity(keep.len());
    for &i in &keep {
        let x = t[i];
        let (mut q, mut u, mut a) = (Vec::new(), Vec::new(), Vec::new());
        for (k, s) in splines.iter().enumerate() {
            match s {
                Some(s) => {
                    let (v, d) = s.eval(x);
                    q.push(v);
                    u.push(d);
                    a.push(s.second(x));
                }
                None => {
                    q.push(model.coordinates[dofs[k]].default_value);
                    u.push(0.0);
                    a.push(0.0);
                }
            }
        }
        states.push(upright_model::dynamics::expand(model, &q, &u, &a));
    }
    Ok(Motion {
        time: keep.iter().map(|&i| t[i]).collect(),
        states,
    })
}

/// Reads back a [`super::output::motion_table`] (so a check can use exactly the same kinematics).
pub fn motion_from_kinematics_table(model: &Model, table: &Table, file: &str) -> Result<Motion> {
    let col = |name: String| -> Result<&[f64]> {
        table
            .column(&name)
            .ok_or_else(|| IkError::Tasks(format!("{file} has no column '{name}'")))
    };
    let mut states = Vec::with_capacity(table.time.len());
    for i in 0..table.time.len() {
        let (mut q, mut qd, mut qdd) = (Vec::new(), Vec::new(), Vec::new());
        for c in &model.coordinates {
            q.push(col(c.name.clone())?[i]);
            qd.push(col(format!("{}_speed", c.name))?[i]);
            qdd.push(col(format!("{}_acceleration", c.name))?[i]);
        }
        states.push(FullState { q, qd, qdd });
    }
    Ok(Motion {
        time: table.time.clone(),
        states,
    })
}

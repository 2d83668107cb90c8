//! Inverse dynamics of a recorded motion with measured external loads, as OpenSim's
//! InverseDynamicsTool poses it: the generalised forces that, with gravity, the model's
//! passive forces and the external loads, give the recorded accelerations (muscles
//! excluded, constraints ignored, as OpenSim's solver does).
//!
//! The coordinates come from a motion file (`ik.mot`); with a cut-off they are filtered
//! by the zero-lag fourth-order Butterworth low-pass of `upright process` (after
//! resampling onto a uniform grid of the same span and number of samples), and
//! differentiated through natural cubic splines.

use crate::error::{IkError, Result};
use crate::loads::AppliedLoads;
use upright_analysis::process::butterworth::filtfilt;
use upright_analysis::process::spline::CubicSpline;
use upright_analysis::process::Table;
use upright_model::coordinate::MotionType;
use upright_model::dynamics::{inverse_dynamics, kinematics_full, ForceSet, FullState};
use upright_model::Model;
use upright_sim::sto::StoTable;

/// Coordinates over time: values, speeds and accelerations of every coordinate of the
/// model (coupled ones from their couplers), rad or m.
#[derive(Clone, Debug)]
pub struct Motion {
    /// Times (s).
    pub time: Vec<f64>,
    /// Per time, every coordinate's value, speed and acceleration.
    pub states: Vec<FullState<f64>>,
}

/// The generalised forces over time.
#[derive(Clone, Debug)]
pub struct IdResult {
    /// Per coordinate (model order): `<coordinate>_moment` (rotational) or `_force` (the
    /// others).
    pub names: Vec<String>,
    /// Times (s).
    pub time: Vec<f64>,
    /// Per time, per coordinate (N·m or N), in the model's coordinate order (parents
    /// first: the mobility order OpenSim's ID tool writes its columns in).
    pub values: Vec<Vec<f64>>,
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

/// Inverse dynamics at every time of `motion`, with `loads` applied if given.
pub fn inverse_dynamics_of(
    model: &Model,
    motion: &Motion,
    loads: Option<&AppliedLoads>,
) -> Result<IdResult> {
    if let (Some(l), Some(&t0), Some(&t1)) = (loads, motion.time.first(), motion.time.last()) {
        if t0 < l.span[0] - 1e-9 || t1 > l.span[1] + 1e-9 {
            return Err(IkError::Tasks(format!(
                "the motion runs from {t0} to {t1} s but the external loads' data only from {} \
                 to {} s",
                l.span[0], l.span[1]
            )));
        }
    }
    let names = model
        .coordinates
        .iter()
        .map(|c| match c.motion {
            // OpenSim's names: a moment for angles, a force for the rest (its coupled
            // pelvis translations included).
            MotionType::Rotational => format!("{}_moment", c.name),
            _ => format!("{}_force", c.name),
        })
        .collect();
    let set = ForceSet::default();
    let mut values = Vec::with_capacity(motion.time.len());
    for (&t, s) in motion.time.iter().zip(&motion.states) {
        let dofs = model.dofs();
        let q: Vec<f64> = dofs.iter().map(|&c| s.q[c]).collect();
        let u: Vec<f64> = dofs.iter().map(|&c| s.qd[c]).collect();
        let a: Vec<f64> = dofs.iter().map(|&c| s.qdd[c]).collect();
        let mut tau = inverse_dynamics(model, &q, &u, &a, None, set).full;
        if let Some(l) = loads {
            let kin = kinematics_full(model, s.clone());
            for (v, e) in tau.iter_mut().zip(l.generalized_forces(model, &kin, t)) {
                *v -= e;
            }
        }
        values.push(tau);
    }
    Ok(IdResult {
        names,
        time: motion.time.clone(),
        values,
    })
}

/// The generalised forces as OpenSim's ID tool writes them (`inverse_dynamics.sto`).
pub fn id_table(r: &IdResult) -> StoTable<'static> {
    StoTable {
        name: "Inverse Dynamics Generalized Forces",
        header: Vec::new(),
        labels: r.names.clone(),
        rows: r
            .time
            .iter()
            .copied()
            .zip(r.values.iter().cloned())
            .collect(),
        in_degrees: false,
    }
}

/// The kinematics the forces were computed from (`kinematics.sto`: per coordinate its
/// value, `_speed` and `_acceleration`, rad or m).
pub fn motion_table(model: &Model, m: &Motion) -> StoTable<'static> {
    let order: Vec<usize> = (0..model.coordinates.len()).collect();
    let mut labels = Vec::new();
    for suffix in ["", "_speed", "_acceleration"] {
        labels.extend(
            order
                .iter()
                .map(|&c| format!("{}{suffix}", model.coordinates[c].name)),
        );
    }
    let rows = m
        .time
        .iter()
        .zip(&m.states)
        .map(|(&t, s)| {
            let mut row: Vec<f64> = order.iter().map(|&c| s.q[c]).collect();
            row.extend(order.iter().map(|&c| s.qd[c]));
            row.extend(order.iter().map(|&c| s.qdd[c]));
            (t, row)
        })
        .collect();
    StoTable {
        name: "Kinematics used by inverse dynamics",
        header: Vec::new(),
        labels,
        rows,
        in_degrees: false,
    }
}

/// Reads back a [`motion_table`] (so a check can use exactly the same kinematics).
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

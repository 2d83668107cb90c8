//! `∫ Σ_i w_i (q_i(t) - r_i(t))² dt` (and, when asked, the same over the speeds): the
//! coordinates held to a reference table, as Moco's `MocoStateTrackingGoal` does.
//!
//! The reference is a `.sto`, `.mot` or CSV table (an `upright ik` result, a
//! MocoTrajectory, a processed trial). A column names a coordinate either by its name
//! (`hip_flexion_r`, as OpenSim's motion files do) or by its state path
//! (`/jointset/hip_r/hip_flexion_r/value`, and `.../speed` for its speed). Angles of a
//! table whose header says `inDegrees=yes` are converted to radians. Each column is
//! interpolated by a natural cubic spline through its samples, after an optional
//! zero-lag low-pass filter; a speed without a column of its own is the spline's
//! derivative. Every coordinate of the model that the table holds is tracked with the
//! default weight unless `weights` names it (weight 0 leaves it out); a weight naming a
//! coordinate the model or the table does not have is an error.

use super::{weight_and_scale, Goal, GoalContext, GoalPoint};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use upright_analysis::process::butterworth::filtfilt;
use upright_analysis::process::spline::{CubicSpline, Segment};
use upright_analysis::process::{read_table, Table};
use upright_model::coordinate::MotionType;
use upright_model::Model;
use upright_scalar::Scalar;

/// The study file's `state-tracking` goal.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StateTracking {
    /// Weight of the goal.
    pub weight: f64,
    /// Scale factor (default 1).
    #[serde(default = "super::one")]
    pub scale: f64,
    /// The reference table (relative to the study file).
    pub reference: PathBuf,
    /// Weights of single coordinates (default: `default_weight` for every coordinate
    /// the table holds).
    #[serde(default)]
    pub weights: BTreeMap<String, f64>,
    /// The weight of a tracked coordinate that `weights` does not name (default 1).
    #[serde(default = "super::one")]
    pub default_weight: f64,
    /// Also track the speeds, with the same weights (default false).
    #[serde(default)]
    pub speeds: bool,
    /// Low-pass the reference on load: cut-off (Hz) of a zero-lag fourth-order
    /// Butterworth filter (default: no filter; needs evenly spaced samples).
    #[serde(default)]
    pub lowpass_hz: Option<f64>,
}

/// What a tracked signal compares.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Signal {
    /// A coordinate's value against its column.
    Value,
    /// Its speed against a speed column.
    Speed,
    /// Its speed against the derivative of its value's spline.
    SpeedFromValue,
}

/// One tracked signal: a coordinate's value or speed against its spline.
#[derive(Debug, Clone, PartialEq)]
pub struct Tracked {
    /// Index into the point's coordinates (and speeds).
    pub dof: usize,
    /// What it compares.
    pub signal: Signal,
    /// Its weight.
    pub weight: f64,
    /// The reference spline.
    pub reference: CubicSpline,
}

impl Tracked {
    /// The reference at `t` (f64).
    pub fn at(&self, t: f64) -> f64 {
        let (v, d) = self.reference.eval(t);
        match self.signal {
            Signal::SpeedFromValue => d,
            _ => v,
        }
    }
}

/// The tracked signals of a bound `state-tracking` goal.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct References {
    /// Every tracked value and speed.
    pub tracked: Vec<Tracked>,
    /// The first and last time of the reference.
    pub span: (f64, f64),
}

/// Value (`derivative` false) or first derivative of a spline segment at `t`.
fn segment_at<S: Scalar>(s: &Segment, t: S, derivative: bool) -> S {
    let h = s.t1 - s.t0;
    let a = (S::cst(s.t1) - t) * (1.0 / h);
    let b = (t - S::cst(s.t0)) * (1.0 / h);
    match derivative {
        false => {
            a * s.y0 + b * s.y1 + ((a * a * a - a) * s.m0 + (b * b * b - b) * s.m1) * (h * h / 6.0)
        }
        true => {
            S::cst((s.y1 - s.y0) / h) - (a * a * 3.0 - 1.0) * (h * s.m0 / 6.0)
                + (b * b * 3.0 - 1.0) * (h * s.m1 / 6.0)
        }
    }
}

/// Whether column `label` holds coordinate `name`'s value (`speed` false) or speed.
fn names(label: &str, name: &str, speed: bool) -> bool {
    let parts: Vec<&str> = label.trim().split('/').collect();
    match parts.as_slice() {
        [only] => !speed && *only == name,
        [.., coordinate, kind] => {
            *coordinate == name && *kind == if speed { "speed" } else { "value" }
        }
        [] => false,
    }
}

/// The time column, made evenly spaced-checked, and the filter applied to `y`.
fn filtered(table: &Table, y: &[f64], fc: f64, file: &str) -> Result<Vec<f64>, String> {
    let t = &table.time;
    let n = t.len();
    let dt = (t[n - 1] - t[0]) / (n - 1) as f64;
    if let Some(w) = t
        .windows(2)
        .find(|w| ((w[1] - w[0]) - dt).abs() > 0.01 * dt)
    {
        return Err(format!(
            "{file}: `lowpass_hz` needs evenly spaced samples; the step from t = {} to {} is {} s against the mean {dt} s",
            w[0],
            w[1],
            w[1] - w[0]
        ));
    }
    filtfilt(y, fc, 1.0 / dt).ok_or_else(|| {
        format!(
            "{file}: `lowpass_hz` = {fc}: accepted a cut-off above 0 and below half the sampling rate ({} Hz), with at least 4 samples",
            0.5 / dt
        )
    })
}

impl StateTracking {
    /// The reference read and splined for `model`.
    fn references(&self, model: &Model) -> Result<References, String> {
        let file = self.reference.display().to_string();
        let table = read_table(&self.reference).map_err(|e| e.to_string())?;
        if table.time.len() < 2 {
            return Err(format!(
                "{file}: a reference needs at least 2 rows, it has {}",
                table.time.len()
            ));
        }
        let dofs = model.dof_names();
        for name in self.weights.keys() {
            if model.dof_index(name).is_none() {
                return Err(format!(
                    "`weights.{name}`: model `{}` has no free coordinate `{name}`; it has: {}",
                    model.name,
                    dofs.join(", ")
                ));
            }
        }
        let degrees = table.in_degrees == Some(true);
        let mut tracked = Vec::new();
        for (dof, name) in dofs.iter().enumerate() {
            let weight = self
                .weights
                .get(*name)
                .copied()
                .unwrap_or(self.default_weight);
            let value = table.names.iter().position(|l| names(l, name, false));
            let Some(value) = value else {
                if self.weights.get(*name).is_some_and(|&w| w > 0.0) {
                    return Err(format!(
                        "{file}: `weights.{name}` = {weight} but the table has no column for `{name}` (a column `{name}` or `.../{name}/value`); its columns: {}",
                        table.names.join(", ")
                    ));
                }
                continue;
            };
            if weight == 0.0 {
                continue;
            }
            let c = model.coordinate_index(name).expect("a dof is a coordinate");
            let factor = match degrees && model.coordinates[c].motion == MotionType::Rotational {
                true => std::f64::consts::PI / 180.0,
                false => 1.0,
            };
            let spline = |column: usize| -> Result<CubicSpline, String> {
                let y: Vec<f64> = table.columns[column].iter().map(|v| v * factor).collect();
                let y = match self.lowpass_hz {
                    Some(fc) => filtered(&table, &y, fc, &file)?,
                    None => y,
                };
                CubicSpline::new(&table.time, &y)
                    .ok_or_else(|| format!("{file}: times must increase"))
            };
            let reference = spline(value)?;
            if self.speeds {
                let (signal, reference) =
                    match table.names.iter().position(|l| names(l, name, true)) {
                        Some(column) => (Signal::Speed, spline(column)?),
                        None => (Signal::SpeedFromValue, reference.clone()),
                    };
                tracked.push(Tracked {
                    dof,
                    signal,
                    weight,
                    reference,
                });
            }
            tracked.push(Tracked {
                dof,
                signal: Signal::Value,
                weight,
                reference,
            });
        }
        if tracked.is_empty() {
            return Err(format!(
                "{file}: no column names a coordinate of model `{}` with a weight above 0 (columns: {}; coordinates: {})",
                model.name,
                table.names.join(", "),
                dofs.join(", ")
            ));
        }
        tracked.sort_by_key(|s| (s.dof, s.signal));
        let span = (table.time[0], table.time[table.time.len() - 1]);
        Ok(References { tracked, span })
    }
}

impl Goal for StateTracking {
    const NAME: &'static str = "state_tracking";
    type Bound = References;

    weight_and_scale!();

    fn check(&self) -> Result<(), String> {
        let bad = self
            .weights
            .iter()
            .map(|(k, &w)| (format!("weights.{k}"), w))
            .chain([("default_weight".to_string(), self.default_weight)])
            .find(|(_, w)| !(w.is_finite() && *w >= 0.0));
        if let Some((key, w)) = bad {
            return Err(format!("`{key}` = {w}: accepted a finite number >= 0"));
        }
        if let Some(fc) = self.lowpass_hz {
            if !(fc.is_finite() && fc > 0.0) {
                return Err(format!("`lowpass_hz` = {fc}: accepted a number above 0"));
            }
        }
        Ok(())
    }

    fn resolve_paths(&mut self, resolve: &dyn Fn(&Path) -> PathBuf) {
        self.reference = resolve(&self.reference);
    }

    fn time_span(bound: &References) -> Option<(f64, f64)> {
        Some(bound.span)
    }

    fn bind(&self, context: &GoalContext<'_>) -> Result<References, String> {
        self.references(context.model)
    }

    fn integrand<S: Scalar>(&self, bound: &References, point: &GoalPoint<'_, S>) -> S {
        let t = point.time.value();
        bound.tracked.iter().fold(S::cst(0.0), |sum, s| {
            let segment = s.reference.segment(t);
            let e = match s.signal {
                Signal::Value => point.q[s.dof] - segment_at(&segment, point.time, false),
                Signal::Speed => point.speeds[s.dof] - segment_at(&segment, point.time, false),
                Signal::SpeedFromValue => {
                    point.speeds[s.dof] - segment_at(&segment, point.time, true)
                }
            };
            sum + e * e * s.weight
        })
    }
}

#[cfg(test)]
mod tests;

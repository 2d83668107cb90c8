//! `∫ Σ_i w_i (x_i(t) - r_i(t))² dt` over coordinates and speeds held to a reference
//! table, as Moco's `MocoStateTrackingGoal` does.
//!
//! The reference is a `.sto`, `.mot` or CSV table with a `time` column (an `upright ik`
//! result, a MocoTrajectory such as a prediction's `solution.sto`). A column names a
//! coordinate's value either by the coordinate's name (`hip_flexion_r`, as OpenSim's
//! motion files do) or by its state path (`/jointset/hip_r/hip_flexion_r/value`), and a
//! speed by its state path (`.../speed`). Angles (and angular speeds) of a table whose
//! header says `inDegrees=yes` are converted to radians; a CSV has no such header, so
//! it must say its unit with `in_degrees`. Each column is interpolated by a natural cubic
//! spline through its samples (Moco fits GCV splines instead; without `lowpass_hz` a
//! noisy table's spline passes through the noise), after an optional zero-lag low-pass
//! filter. The table's time `t_ref` stands for the motion's time `t_ref - time_offset`.
//!
//! Tracked: every coordinate of the model whose value the table holds, with the default
//! weight unless `weights` names it; with `speeds` unset, also every speed column (as
//! Moco tracks every state of its reference); with `speeds = true` every tracked
//! coordinate's speed, from its speed column or else the value spline's derivative;
//! with `speeds = false` none. A weight is keyed by the coordinate's name (its value
//! and its speed) or by a state path (`.../<coordinate>/value`, `.../<coordinate>/speed`),
//! which wins over the name; weight 0 leaves a signal out. A weight naming nothing the
//! model and the table have is an error, and so is a column that is not tracked (other
//! states, a misspelt name) unless `allow_unused_columns` is set (Moco's
//! `allow_unused_references`).

use super::reference_spline::spline_at;
use super::{weight_and_scale, Goal, GoalContext, GoalPoint, Span};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use upright_analysis::process::butterworth::filtfilt;
use upright_analysis::process::spline::CubicSpline;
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
    /// Weights of single signals, by coordinate name or state path (default:
    /// `default_weight`).
    #[serde(default)]
    pub weights: BTreeMap<String, f64>,
    /// The weight of a tracked signal that `weights` does not name (default 1).
    #[serde(default = "super::one")]
    pub default_weight: f64,
    /// Speeds: unset, the table's speed columns; `true`, every tracked coordinate's
    /// speed; `false`, none.
    #[serde(default)]
    pub speeds: Option<bool>,
    /// Whether the table's angles are in degrees: needed for a CSV, which has no
    /// `inDegrees` header; for a `.sto`/`.mot` it must agree with the header.
    #[serde(default)]
    pub in_degrees: Option<bool>,
    /// The table's time of the motion's start (s, default 0).
    #[serde(default)]
    pub time_offset: f64,
    /// Low-pass the reference on load: cut-off (Hz) of a zero-lag fourth-order
    /// Butterworth filter (default: no filter; needs evenly spaced samples).
    #[serde(default)]
    pub lowpass_hz: Option<f64>,
    /// Accept columns that are not tracked (default false: they are an error).
    #[serde(default)]
    pub allow_unused_columns: bool,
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
    /// The time the reference covers, in the motion's time, and its file.
    pub span: Span,
}

/// Whether column (or weight key) `label` names coordinate `name`'s value (`speed`
/// false) or speed; a bare name names the value.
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

/// `y` filtered by the low-pass at `fc` Hz, once the table's samples are checked to be
/// evenly spaced.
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
    /// The weight of coordinate `name`'s value or speed: a state-path key, else the
    /// name's, else the default.
    fn weight_of(&self, name: &str, speed: bool) -> f64 {
        let path = self
            .weights
            .iter()
            .find(|(k, _)| k.contains('/') && names(k, name, speed));
        match path {
            Some((_, &w)) => w,
            None => self
                .weights
                .get(name)
                .copied()
                .unwrap_or(self.default_weight),
        }
    }

    /// Whether the table's angles are in degrees, from its header and `in_degrees`.
    fn degrees(&self, table: &Table, file: &str, angles: bool) -> Result<bool, String> {
        match (table.in_degrees, self.in_degrees) {
            (Some(h), Some(k)) if h != k => Err(format!(
                "{file}: the header says inDegrees={} but `in_degrees` = {k}: accepted the header's value or no `in_degrees`",
                if h { "yes" } else { "no" }
            )),
            (Some(h), _) | (None, Some(h)) => Ok(h),
            (None, None) if angles => Err(format!(
                "{file}: the table says nothing about its angles' unit (a CSV, or no `inDegrees` header line): set `in_degrees = true` (degrees) or `false` (radians)"
            )),
            (None, None) => Ok(false),
        }
    }

    /// The reference read and splined for `model`.
    fn references(&self, model: &Model) -> Result<References, String> {
        let file = self.reference.display().to_string();
        let table = read_table(&self.reference).map_err(|e| e.to_string())?;
        let dofs = model.dof_names();
        for key in self.weights.keys() {
            let known = dofs.iter().any(|n| {
                key == n || (key.contains('/') && (names(key, n, false) || names(key, n, true)))
            });
            if !known {
                return Err(format!(
                    "`weights.\"{key}\"`: model `{}` has no free coordinate of that name or state path (`/jointset/<joint>/<coordinate>/value` or `/speed`); its coordinates: {}",
                    model.name,
                    dofs.join(", ")
                ));
            }
        }
        let rotational = |name: &str| {
            model
                .coordinate_index(name)
                .is_some_and(|c| model.coordinates[c].motion == MotionType::Rotational)
        };
        let angles = dofs.iter().any(|n| {
            rotational(n)
                && table
                    .names
                    .iter()
                    .any(|l| names(l, n, false) || names(l, n, true))
        });
        let degrees = self.degrees(&table, &file, angles)?;
        let time: Vec<f64> = table.time.iter().map(|t| t - self.time_offset).collect();
        let mut used = vec![false; table.names.len()];
        let mut tracked = Vec::new();
        for (dof, name) in dofs.iter().enumerate() {
            let factor = match degrees && rotational(name) {
                true => std::f64::consts::PI / 180.0,
                false => 1.0,
            };
            let spline = |column: usize| -> Result<CubicSpline, String> {
                let y: Vec<f64> = table.columns[column].iter().map(|v| v * factor).collect();
                let y = match self.lowpass_hz {
                    Some(fc) => filtered(&table, &y, fc, &file)?,
                    None => y,
                };
                CubicSpline::new(&time, &y).ok_or_else(|| format!("{file}: times must increase"))
            };
            let value = table.names.iter().position(|l| names(l, name, false));
            let speed = table.names.iter().position(|l| names(l, name, true));
            for (column, is_speed) in [(value, false), (speed, true)] {
                let w = self.weight_of(name, is_speed);
                let named = self.weights.keys().any(|k| {
                    (k == name && !is_speed) || (k.contains('/') && names(k, name, is_speed))
                });
                if column.is_none() && named && w > 0.0 && !(is_speed && self.speeds == Some(true))
                {
                    return Err(format!(
                        "{file}: a weight {w} is set for `{name}`'s {} but the table has no column for it (`{name}`, `.../{name}/value` or `.../{name}/speed`); its columns: {}",
                        if is_speed { "speed" } else { "value" },
                        table.names.join(", ")
                    ));
                }
                if let Some(c) = column {
                    // Tracked, or left out on purpose (weight 0, `speeds = false`).
                    used[c] = true;
                }
            }
            let Some(value_column) = value else {
                continue;
            };
            let value_weight = self.weight_of(name, false);
            if value_weight > 0.0 {
                tracked.push(Tracked {
                    dof,
                    signal: Signal::Value,
                    weight: value_weight,
                    reference: spline(value_column)?,
                });
            }
            let speed_weight = self.weight_of(name, true);
            let signal = match (self.speeds, speed) {
                (Some(false), _) => None,
                (_, Some(column)) => Some((Signal::Speed, spline(column)?)),
                (Some(true), None) => Some((Signal::SpeedFromValue, spline(value_column)?)),
                (None, None) => None,
            };
            if let Some((signal, reference)) = signal.filter(|_| speed_weight > 0.0) {
                tracked.push(Tracked {
                    dof,
                    signal,
                    weight: speed_weight,
                    reference,
                });
            }
        }
        let unused: Vec<&str> = table
            .names
            .iter()
            .zip(&used)
            .filter(|(_, u)| !**u)
            .map(|(n, _)| n.as_str())
            .collect();
        if !unused.is_empty() && !self.allow_unused_columns {
            return Err(format!(
                "{file}: columns that name no tracked coordinate or speed of model `{}`: {}; accepted: its coordinates ({}) by name or state path, or `allow_unused_columns = true`",
                model.name,
                unused.join(", "),
                dofs.join(", ")
            ));
        }
        if tracked.is_empty() {
            return Err(format!(
                "{file}: no column names a coordinate of model `{}` with a weight above 0 (columns: {}; coordinates: {})",
                model.name,
                table.names.join(", "),
                dofs.join(", ")
            ));
        }
        let span = Span {
            from: time[0],
            to: time[time.len() - 1],
            source: file,
        };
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
        if !self.time_offset.is_finite() {
            return Err(format!(
                "`time_offset` = {}: accepted a finite number of seconds",
                self.time_offset
            ));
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

    fn time_span(bound: &References) -> Option<Span> {
        Some(bound.span.clone())
    }

    fn bind(&self, context: &GoalContext<'_>) -> Result<References, String> {
        self.references(context.model)
    }

    fn integrand<S: Scalar>(&self, bound: &References, point: &GoalPoint<'_, S>) -> S {
        bound.tracked.iter().fold(S::cst(0.0), |sum, s| {
            let r = &s.reference;
            let e = match s.signal {
                Signal::Value => point.q[s.dof] - spline_at(r, point.time, false),
                Signal::Speed => point.speeds[s.dof] - spline_at(r, point.time, false),
                Signal::SpeedFromValue => point.speeds[s.dof] - spline_at(r, point.time, true),
            };
            sum + e * e * s.weight
        })
    }
}

#[cfg(test)]
mod tests;

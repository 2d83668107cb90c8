//! One frame's inverse-kinematics problem, as OpenSim's InverseKinematicsTool poses it:
//! minimise Σ wᵢ ‖markerᵢ(q) − measuredᵢ‖² + Σ wⱼ (qⱼ − targetⱼ)² over the coordinates
//! that are not locked (locked ones stay at their default value), clamped coordinates
//! within their ranges. Only markers with an applied task of positive weight are
//! tracked (OpenSim 4.6 leaves a marker without a task out, as its error count shows); a
//! marker missing from a frame is left out of that frame.

use crate::error::{IkError, Result};
use crate::ik::setup::{CoordinateValue, TaskSet};
use crate::lsq::Residuals;
use upright_analysis::process::spline::CubicSpline;
use upright_analysis::process::{MarkerTable, Table};
use upright_model::coordinate::MotionType;
use upright_model::dynamics::kinematics;
use upright_model::dynamics::{marker_jacobian, marker_positions};
use upright_model::Model;

/// A tracked marker.
#[derive(Clone, Debug)]
pub struct TrackedMarker {
    /// Its name.
    pub name: String,
    /// Index in the model's markers.
    pub model: usize,
    /// Index in the marker file.
    pub data: usize,
    /// Task weight.
    pub weight: f64,
}

/// A coordinate task's target.
#[derive(Clone, Debug)]
enum Target {
    Fixed(f64),
    Series(CubicSpline),
}

/// A coordinate task bound to the model.
#[derive(Clone, Debug)]
struct TrackedCoordinate {
    dof: usize,
    weight: f64,
    target: Target,
}

/// The tasks bound to a model and a marker file.
#[derive(Clone, Debug)]
pub struct IkProblem<'m> {
    /// The model.
    pub model: &'m Model,
    /// Tracked markers.
    pub markers: Vec<TrackedMarker>,
    coordinates: Vec<TrackedCoordinate>,
    /// Generalised coordinates the solve moves (indices into the model's dofs).
    pub free: Vec<usize>,
    /// Lower bounds of the free coordinates (−∞ unless clamped).
    pub lo: Vec<f64>,
    /// Upper bounds of the free coordinates (+∞ unless clamped).
    pub hi: Vec<f64>,
    /// Every generalised coordinate's value where the solve starts: the model's defaults
    /// (locked coordinates keep theirs).
    pub start: Vec<f64>,
    /// Things the user should know (tasks naming what only one side has).
    pub notes: Vec<String>,
}

impl<'m> IkProblem<'m> {
    /// Binds `tasks` to `model` and the marker file `data`; `coordinates` is the
    /// set-up's coordinate file, needed by `from_file` tasks.
    pub fn new(
        model: &'m Model,
        tasks: &TaskSet,
        data: &MarkerTable,
        data_file: &str,
        coordinates: Option<(&Table, &str)>,
    ) -> Result<Self> {
        let mut notes = Vec::new();
        let mut markers = Vec::new();
        for t in tasks.markers.iter().filter(|t| t.apply && t.weight > 0.0) {
            match (model.marker_index(&t.name), data.index(&t.name)) {
                (Some(m), Some(d)) => markers.push(TrackedMarker {
                    name: t.name.clone(),
                    model: m,
                    data: d,
                    weight: t.weight,
                }),
                (None, None) => {
                    return Err(IkError::Tasks(format!(
                    "marker task '{}': neither the model ({}) nor the marker file ({data_file}) \
                         has a marker of that name",
                    t.name, model.file
                )))
                }
                (Some(_), None) => notes.push(format!(
                    "marker task '{}': {data_file} has no such marker; left out",
                    t.name
                )),
                (None, Some(_)) => notes.push(format!(
                    "marker task '{}': the model has no such marker; left out",
                    t.name
                )),
            }
        }
        if markers.is_empty() {
            return Err(IkError::Tasks(format!(
                "no marker to track: no applied marker task of positive weight names a marker \
                 that both the model ({}) and {data_file} have",
                model.file
            )));
        }
        let dofs = model.dofs();
        let mut tracked = Vec::new();
        for t in tasks
            .coordinates
            .iter()
            .filter(|t| t.apply && t.weight > 0.0)
        {
            let Some(c) = model.coordinate_index(&t.name) else {
                return Err(IkError::Tasks(format!(
                    "coordinate task '{}': the model ({}) has no coordinate of that name",
                    t.name, model.file
                )));
            };
            let Some(dof) = dofs.iter().position(|&d| d == c) else {
                notes.push(format!(
                    "coordinate task '{}': a coupled coordinate follows its coupler; left out",
                    t.name
                ));
                continue;
            };
            let co = &model.coordinates[c];
            if co.locked {
                continue;
            }
            let target = match &t.value {
                CoordinateValue::Default => Target::Fixed(co.default_value),
                CoordinateValue::Manual(v) => Target::Fixed(*v),
                CoordinateValue::FromFile => {
                    let Some((table, file)) = coordinates else {
                        return Err(IkError::Tasks(format!(
                            "coordinate task '{}' takes its value from_file, but the set-up \
                             names no coordinate_file",
                            t.name
                        )));
                    };
                    let col = table.column(&t.name).ok_or_else(|| {
                        IkError::Tasks(format!(
                            "coordinate task '{}': {file} has no column of that name",
                            t.name
                        ))
                    })?;
                    let scale =
                        if table.in_degrees == Some(true) && co.motion == MotionType::Rotational {
                            std::f64::consts::PI / 180.0
                        } else {
                            1.0
                        };
                    let y: Vec<f64> = col.iter().map(|v| v * scale).collect();
                    let spline = CubicSpline::new(&table.time, &y).ok_or_else(|| {
                        IkError::Tasks(format!(
                            "coordinate task '{}': {file} has too few rows to interpolate",
                            t.name
                        ))
                    })?;
                    Target::Series(spline)
                }
            };
            tracked.push(TrackedCoordinate {
                dof,
                weight: t.weight,
                target,
            });
        }
        let mut free = Vec::new();
        let (mut lo, mut hi) = (Vec::new(), Vec::new());
        let mut start = Vec::with_capacity(dofs.len());
        for (i, &c) in dofs.iter().enumerate() {
            let co = &model.coordinates[c];
            start.push(co.default_value);
            if co.locked {
                continue;
            }
            free.push(i);
            if co.clamped {
                lo.push(co.range[0]);
                hi.push(co.range[1]);
            } else {
                lo.push(f64::NEG_INFINITY);
                hi.push(f64::INFINITY);
            }
        }
        Ok(Self {
            model,
            markers,
            coordinates: tracked,
            free,
            lo,
            hi,
            start,
            notes,
        })
    }

    /// The residuals of frame `frame` of `data` at time `t`, seen from the solver.
    pub fn frame<'p>(
        &'p self,
        data: &'p MarkerTable,
        frame: usize,
        base: &'p [f64],
    ) -> FrameResiduals<'p, 'm> {
        let t = data.time[frame];
        let present: Vec<usize> = (0..self.markers.len())
            .filter(|&k| data.frames[frame][self.markers[k].data].is_some())
            .collect();
        let targets = self
            .coordinates
            .iter()
            .map(|c| match &c.target {
                Target::Fixed(v) => *v,
                Target::Series(s) => s.eval(t).0,
            })
            .collect();
        FrameResiduals {
            problem: self,
            data: &data.frames[frame],
            present,
            targets,
            q: base.to_vec(),
            zeros: vec![0.0; base.len()],
        }
    }

    /// Per tracked marker, its distance from the measured one at `q` (m), `None` where
    /// the frame lacks it.
    pub fn marker_errors(&self, data: &MarkerTable, frame: usize, q: &[f64]) -> Vec<Option<f64>> {
        let zeros = vec![0.0; q.len()];
        let kin = kinematics(self.model, q, &zeros, &zeros);
        let p = marker_positions(self.model, &kin);
        self.markers
            .iter()
            .map(|m| {
                data.frames[frame][m.data].map(|x| {
                    let d = p[m.model].to_array();
                    ((d[0] - x[0]).powi(2) + (d[1] - x[1]).powi(2) + (d[2] - x[2]).powi(2)).sqrt()
                })
            })
            .collect()
    }
}

/// One frame's residuals: √w (marker − measured) for each present marker, √w (q − target)
/// for each coordinate task.
pub struct FrameResiduals<'p, 'm> {
    problem: &'p IkProblem<'m>,
    data: &'p [Option<[f64; 3]>],
    present: Vec<usize>,
    targets: Vec<f64>,
    /// Every generalised coordinate (the free ones are overwritten from the solver's x).
    q: Vec<f64>,
    zeros: Vec<f64>,
}

impl FrameResiduals<'_, '_> {
    /// Every generalised coordinate at the solver's `x`.
    pub fn full(&self, x: &[f64]) -> Vec<f64> {
        let mut q = self.q.clone();
        for (k, &i) in self.problem.free.iter().enumerate() {
            q[i] = x[k];
        }
        q
    }
}

impl Residuals for FrameResiduals<'_, '_> {
    fn n_vars(&self) -> usize {
        self.problem.free.len()
    }

    fn n_residuals(&self) -> usize {
        3 * self.present.len() + self.problem.coordinates.len()
    }

    fn eval(&mut self, x: &[f64], r: &mut [f64], jac: Option<&mut [f64]>) {
        let p = self.problem;
        for (k, &i) in p.free.iter().enumerate() {
            self.q[i] = x[k];
        }
        let kin = kinematics(p.model, &self.q, &self.zeros, &self.zeros);
        let pos = marker_positions(p.model, &kin);
        let mut row = 0;
        for &k in &self.present {
            let m = &p.markers[k];
            let s = m.weight.sqrt();
            let meas = self.data[m.data].expect("present");
            let at = pos[m.model].to_array();
            for a in 0..3 {
                r[row + a] = s * (at[a] - meas[a]);
            }
            row += 3;
        }
        for (c, target) in p.coordinates.iter().zip(&self.targets) {
            r[row] = c.weight.sqrt() * (self.q[c.dof] - target);
            row += 1;
        }
        let Some(jac) = jac else {
            return;
        };
        let n = p.free.len();
        jac.iter_mut().for_each(|v| *v = 0.0);
        let jm = marker_jacobian(p.model, &kin);
        let mut row = 0;
        for &k in &self.present {
            let m = &p.markers[k];
            let s = m.weight.sqrt();
            for (col, &i) in p.free.iter().enumerate() {
                let d = jm[m.model][i].to_array();
                for a in 0..3 {
                    jac[(row + a) * n + col] = s * d[a];
                }
            }
            row += 3;
        }
        for c in &p.coordinates {
            if let Some(col) = p.free.iter().position(|&i| i == c.dof) {
                jac[row * n + col] = c.weight.sqrt();
            }
            row += 1;
        }
    }
}
